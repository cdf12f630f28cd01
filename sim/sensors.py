"""DIABLO's sensors in simulation: encoders, joint torques, the head IMU.

Each reading is the simulator's true value plus a constant bias (gyro and
accelerometer), white Gaussian noise (seeded), and a delay of whole control
periods. The orientation's noise is a small random rotation. Defaults are
small and realistic; all zero gives ideal sensors for debugging.
"""

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from wbr_dyn.diablo_controller import RobotObservation
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.validation import require_finite, require_nonnegative


@dataclass(frozen=True)
class SensorParameters:
    """Noise (standard deviations), biases and delay of the robot's sensors."""

    encoder_noise: float = 1e-4  # [rad]
    joint_velocity_noise: float = 5e-3  # [rad/s]
    joint_torque_noise: float = 0.05  # [N m]
    gyro_noise: float = 2e-3  # [rad/s]
    gyro_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [rad/s]
    accelerometer_noise: float = 0.05  # [m/s^2]
    accelerometer_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m/s^2]
    orientation_noise: float = 1e-3  # [rad]
    delay_steps: int = 1  # control periods between measurement and controller

    def __post_init__(self) -> None:
        for name in (
            "encoder_noise",
            "joint_velocity_noise",
            "joint_torque_noise",
            "gyro_noise",
            "accelerometer_noise",
            "orientation_noise",
        ):
            require_nonnegative(name, getattr(self, name))
        for name in ("gyro_bias", "accelerometer_bias"):
            values = getattr(self, name)
            if len(values) != 3:
                raise ParameterError(f"{name} needs three values, got {values!r}")
            for value in values:
                require_finite(name, value)
        if not isinstance(self.delay_steps, int) or self.delay_steps < 0:
            raise ParameterError(f"delay_steps must be an integer >= 0, got {self.delay_steps!r}")

    @classmethod
    def ideal(cls) -> "SensorParameters":
        """No noise, no bias, no delay."""
        return cls(0.0, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), 0.0, (0.0, 0.0, 0.0), 0.0, 0)


class Sensors:
    """Turns true states into what the controller reads."""

    def __init__(self, params: SensorParameters, seed: int) -> None:
        self.parameters = params
        self._rng = np.random.default_rng(seed)
        self._queue: deque[RobotObservation] = deque()

    def read(
        self,
        joint_positions: np.ndarray,
        joint_velocities: np.ndarray,
        joint_torques: np.ndarray,
        orientation: tuple[float, float, float, float],
        angular_velocity: np.ndarray,
        linear_acceleration: np.ndarray,
    ) -> RobotObservation:
        """The observation the controller gets now (``delay_steps`` periods old)."""
        params = self.parameters
        normal = self._rng.standard_normal(24)
        n = len(joint_positions)
        positions = joint_positions + params.encoder_noise * normal[:n]
        velocities = joint_velocities + params.joint_velocity_noise * normal[6 : 6 + n]
        torques = joint_torques + params.joint_torque_noise * normal[12 : 12 + n]
        gyro = angular_velocity + np.asarray(params.gyro_bias) + params.gyro_noise * normal[18:21]
        accel = linear_acceleration + np.asarray(params.accelerometer_bias)
        accel = accel + params.accelerometer_noise * normal[21:24]
        noisy_orientation = _perturb(
            orientation, params.orientation_noise * self._rng.standard_normal(3)
        )
        self._queue.append(
            RobotObservation(
                tuple(positions.tolist()),
                tuple(velocities.tolist()),
                tuple(torques.tolist()),
                noisy_orientation,
                tuple(gyro.tolist()),
                tuple(accel.tolist()),
            )
        )
        while len(self._queue) > params.delay_steps + 1:
            self._queue.popleft()
        return self._queue[0]


def _perturb(
    quaternion: tuple[float, float, float, float], rotation: np.ndarray
) -> tuple[float, ...]:
    """``quaternion`` turned by the small rotation vector ``rotation`` [rad] (body frame)."""
    angle = float(np.linalg.norm(rotation))
    if angle == 0.0:
        return tuple(quaternion)
    axis = rotation / angle
    s = math.sin(0.5 * angle)
    dx, dy, dz, dw = axis[0] * s, axis[1] * s, axis[2] * s, math.cos(0.5 * angle)
    x, y, z, w = quaternion
    return (
        w * dx + x * dw + y * dz - z * dy,
        w * dy - x * dz + y * dw + z * dx,
        w * dz + x * dy - y * dx + z * dw,
        w * dw - x * dx - y * dy - z * dz,
    )
