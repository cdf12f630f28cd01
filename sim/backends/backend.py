"""One interface to every physics engine: what the runner asks of a simulator.

A backend holds one world: the robot (its URDF, a free base, torque-driven
joints, only the wheels touching the ground) on the ground of one terrain
(``ground``). The runner places the robot in a stance, then each control
period reads the true state, steps with joint torques, and reads the wheel
contacts of that step; disturbances (a push on the body, a hand that holds
it) act during the coming step. Everything is in the world frame, SI units,
quaternions (x, y, z, w), joints in the robot model's order and signs. The
sensor model, the controller and the log never see which engine runs.
"""

from abc import ABC, abstractmethod
from typing import NamedTuple

Vector3 = tuple[float, float, float]
Quaternion = tuple[float, float, float, float]  # x, y, z, w


class TrueState(NamedTuple):
    """The simulator's state at the start of a step."""

    joint_positions: tuple[float, ...]  # [rad]
    joint_velocities: tuple[float, ...]  # [rad/s]
    base_position: Vector3  # [m] the base link frame's origin
    base_orientation: Quaternion  # the base link frame's
    base_velocity: Vector3  # [m/s] of the base link frame's origin
    base_angular_velocity: Vector3  # [rad/s]


class WheelContacts(NamedTuple):
    """The ground's contact with each wheel over the last step (left, right)."""

    normal: list[float]  # [N] per wheel, summed over its contact points
    touch: list[float]  # 1.0 where the wheel touched the ground
    force: list[float]  # [N] ground on wheel, normal and friction (left xyz, right xyz)
    point: list[float]  # [m] force-weighted contact point (left xyz, right xyz), 0 if none


class SimulatorBackend(ABC):
    """A physics engine's world, as the runner uses it."""

    engine: str  # "pybullet", "mujoco"
    version: str  # the engine's own version
    ground_kind: str  # what the ground was built of: "plane", "boxes", "heightfield"
    physics_seconds: float  # wall time [s] spent inside the engine's step

    @abstractmethod
    def place(
        self, base_position: Vector3, base_orientation: Quaternion, joint_positions: list[float]
    ) -> None:
        """Put the base link frame and the joints there, every velocity zero."""

    @abstractmethod
    def state(self) -> TrueState:
        """The true state now."""

    @abstractmethod
    def step(self, joint_torques: tuple[float, ...]) -> None:
        """Apply ``joint_torques`` [N m] and the disturbances set, for one time step."""

    @abstractmethod
    def contacts(self) -> WheelContacts:
        """The wheels' contacts with the ground during the last :meth:`step`."""

    @abstractmethod
    def wheel_centres(self) -> tuple[Vector3, Vector3]:
        """[m] the wheel axles' world positions (left, right), after the last step."""

    @abstractmethod
    def push(self, force: Vector3) -> None:
        """A force [N] on the base's centre of mass during the next step."""

    @abstractmethod
    def hold(self, forward: float, up: float) -> None:
        """A hand holds the base, moved (``forward``, ``up``) [m] from where it took hold.

        The first call takes hold where the base is, keeping its orientation.
        """

    @abstractmethod
    def release(self) -> None:
        """The hand lets go (nothing if it holds nothing)."""

    @abstractmethod
    def close(self) -> None:
        """Free the engine's resources."""
