"""The one interface every controller implements, and what crosses it.

A controller is a class with

- ``log_channels``: the names and widths of the values it reports each step,
  in order (the runner logs them beside the simulator's truth);
- ``reset()``: back to its initial state;
- ``step(observation, dt) -> Command``: one control period.

The :class:`Observation` holds only what the robot's sensors and its
operator give: encoders, joint torque sensors, the head IMU, and the
operator's commands. Simulator truth (contact forces, the base's true
velocity) never enters it, so a controller that runs in simulation runs on
the robot. The :class:`Command` holds the joint torques and the values of the
declared log channels. Joints are in the order and signs of the robot
model's actuated joints (:meth:`~wbr_dyn.model.robot_model.RobotModel.joint_names`).

Controllers are made by name through :mod:`~wbr_dyn.control.registry`.
"""

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable


@dataclass(slots=True)
class Observation:
    """The robot's sensors and its operator's command at one step."""

    joint_positions: tuple[float, ...]  # [rad] actuated joints, model order and signs
    joint_velocities: tuple[float, ...]  # [rad/s]
    joint_torques: tuple[float, ...]  # [N m] measured
    orientation: tuple[float, float, float, float]  # IMU: body in world, (x, y, z, w)
    angular_velocity: tuple[float, float, float]  # [rad/s] gyro, body frame
    linear_acceleration: tuple[float, float, float]  # [m/s^2] accelerometer, body, +g up at rest
    speed_command: float = 0.0  # [m/s] operator: forward speed
    yaw_rate_command: float = 0.0  # [rad/s] operator: turn rate
    leg_length_command: float = 0.2  # [m] operator: nominal leg length


@dataclass(slots=True)
class Command:
    """Joint torques [N m] (model order and signs) and this step's log values."""

    joint_torques: tuple[float, ...]
    log: tuple[float, ...] = ()  # the values of ``log_channels``, flattened in their order


@runtime_checkable
class Controller(Protocol):
    """reset() and step(observation, dt) -> Command; see the module doc."""

    @property
    def log_channels(self) -> Mapping[str, int]:
        """Name -> width (1 for a plain series), in log order."""

    def reset(self) -> None:
        """Back to the initial state."""

    def step(self, observation: Observation, dt: float) -> Command:
        """One control period of ``dt`` [s]."""
