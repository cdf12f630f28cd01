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

from wbr_dyn.control.controller import Observation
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
    """Turns true states into what the controller reads.

    Noise is drawn from a seeded generator in blocks of ``_BLOCK`` steps, the
    same sequence whatever the block size divides.
    """

    _BLOCK = 1024

    def __init__(self, params: SensorParameters, seed: int, joints: int = 6) -> None:
        """``joints``: how many actuated joints the robot has."""
        self.parameters = params
        self._rng = np.random.default_rng(seed)
        self._queue: deque[Observation] = deque()
        self._rows: list[list[float]] | None = None  # the block's rows, as Python floats
        self._next = 0
        self._joints = joints
        # Per step: encoders, joint velocities and torques, gyro, accelerometer,
        # and a small rotation of the orientation. Each row of standard normals
        # becomes bias + sigma * n, per channel.
        self._scale = np.array(
            [params.encoder_noise] * joints
            + [params.joint_velocity_noise] * joints
            + [params.joint_torque_noise] * joints
            + [params.gyro_noise] * 3
            + [params.accelerometer_noise] * 3
            + [params.orientation_noise] * 3
        )
        self._bias = np.array(
            [0.0] * (3 * joints)
            + list(params.gyro_bias)
            + list(params.accelerometer_bias)
            + [0.0] * 3
        )
        self._width = len(self._scale)
        self.block = np.empty((0, self._width))  # rows of noise, drawn by advance()

    def advance(self) -> int:
        """The index in :attr:`block` of this step's row of noise, drawing a block when spent.

        Each row is bias + sigma * n per channel: joint positions, velocities and torques, the
        gyro, the accelerometer, then the orientation's small rotation.
        """
        if self._next == len(self.block):
            self._draw()
        index = self._next
        self._next += 1
        return index

    def _draw(self) -> None:
        """The next block of noise rows."""
        normals = self._rng.standard_normal((self._BLOCK, self._width))
        self.block = self._bias + self._scale * normals
        self._rows = None
        self._next = 0

    def _noise(self) -> list[float]:
        index = self.advance()
        if self._rows is None:
            self._rows = self.block.tolist()
        return self._rows[index]

    def rows(self, count: int) -> np.ndarray:
        """The next ``count`` steps' noise rows, as ``count`` calls of :meth:`advance` give."""
        out = np.empty((count, self._width))
        filled = 0
        while filled < count:
            if self._next == len(self.block):
                self._draw()
            take = min(count - filled, len(self.block) - self._next)
            out[filled : filled + take] = self.block[self._next : self._next + take]
            self._next += take
            filled += take
        return out

    def read(
        self,
        joint_positions: tuple[float, ...],
        joint_velocities: tuple[float, ...],
        joint_torques: tuple[float, ...],
        orientation: tuple[float, float, float, float],
        angular_velocity: tuple[float, float, float],
        linear_acceleration: tuple[float, float, float],
        speed_command: float = 0.0,
        leg_length_command: float = 0.2,
    ) -> Observation:
        """The observation the controller gets now.

        The sensors ``delay_steps`` periods old, the operator's commands (speed [m/s], leg length
        [m]) current.
        """
        noise = self._noise()
        n = self._joints
        sensed = 3 * n + 6
        # One list comprehension over the noisy channels: the hot path of every step.
        noisy = [
            value + e
            for value, e in zip(
                (
                    *joint_positions,
                    *joint_velocities,
                    *joint_torques,
                    *angular_velocity,
                    *linear_acceleration,
                ),
                noise[:sensed],
                strict=True,
            )
        ]
        queue = self._queue
        queue.append(
            Observation(
                tuple(noisy[0:n]),
                tuple(noisy[n : 2 * n]),
                tuple(noisy[2 * n : 3 * n]),
                _perturb(orientation, (noise[sensed], noise[sensed + 1], noise[sensed + 2])),
                tuple(noisy[3 * n : 3 * n + 3]),  # type: ignore[arg-type]  # 3 values
                tuple(noisy[3 * n + 3 : sensed]),  # type: ignore[arg-type]  # 3 values
            )
        )
        while len(queue) > self.parameters.delay_steps + 1:
            queue.popleft()
        observation = queue[0]
        observation.speed_command = speed_command
        observation.leg_length_command = leg_length_command
        return observation


def _perturb(
    quaternion: tuple[float, float, float, float], rotation: tuple[float, float, float]
) -> tuple[float, float, float, float]:
    """``quaternion`` turned by the small rotation vector ``rotation`` [rad] (body frame)."""
    angle = math.sqrt(rotation[0] ** 2 + rotation[1] ** 2 + rotation[2] ** 2)
    if angle == 0.0:
        return (quaternion[0], quaternion[1], quaternion[2], quaternion[3])
    scale = math.sin(0.5 * angle) / angle
    dx, dy, dz = rotation[0] * scale, rotation[1] * scale, rotation[2] * scale
    dw = math.cos(0.5 * angle)
    x, y, z, w = quaternion
    return (
        w * dx + x * dw + y * dz - z * dy,
        w * dy - x * dz + y * dw + z * dx,
        w * dz + x * dy - y * dx + z * dw,
        w * dw - x * dx - y * dy - z * dz,
    )
