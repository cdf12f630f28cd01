"""A shipped controller's step as one compiled call: ``CompiledController(controller)``.

:class:`CompiledController` takes a built
:class:`~wbr_dyn.control.diablo_controller.DiabloController` and runs its step in the
kernel of :mod:`.controller_kernel`, with the controller's own numbers: every
parameter and every constant its classes derive at construction (the LQR schedule,
the gains, the carried CoM's fit, the motors' bounds) is copied from the built
objects into the kernel's arrays, so both paths compute from the same values. It
keeps the :class:`~wbr_dyn.control.controller.Controller` protocol (``log_channels``,
``reset()``, ``step(observation, dt) -> Command``), so the runner uses it as it uses
the Python controller. The height channels compiled so far are the paper's (the
``baseline`` and ``admittance`` controllers), the suspensions' (``skyhook``,
``lqr-suspension``, ``hybrid-suspension``) and the target stabilizer's
(``wiener-target``, ``wiener-hold``): every shipped controller. :func:`unsupported`
says why another controller (a plugin) runs on the Python path.
"""

import math

import numpy as np

from wbr_dyn.control.controller import Command, Controller, Observation
from wbr_dyn.control.diablo_controller import LOG_CHANNELS, DiabloController
from wbr_dyn.control.head_stabilizer import SAMPLING_TIME_TOLERANCE, HeadStabilizer
from wbr_dyn.control.target_stabilizer import TargetStabilizer
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.validation import require_positive

from ..sensors import Sensors
from . import layout
from .controller_kernel import BAD_COMMAND, controller_reset, controller_step, sensed_step
from .packing import COMPILED_CHANNELS, kernel_arrays


def bad_command(leg_length_command: float) -> ParameterError:
    """The Python classes' error for a leg length command [m] that is not finite."""
    return ParameterError(
        f"leg length command must be finite, got {leg_length_command!r} m, 0.0 m/s, 0.0 m/s^2"
    )


def unsupported(controller: object) -> str:
    """Why ``controller`` has no compiled step ("" when it has one)."""
    if type(controller) is not DiabloController:
        return f"{type(controller).__name__} is not a shipped controller"
    channel = controller.parameters.height_channel
    if channel not in COMPILED_CHANNELS:
        return f"the {channel!r} height channel is not compiled yet"
    return ""


class CompiledController:
    """A :class:`DiabloController`'s step in one compiled call; the same protocol."""

    log_channels = LOG_CHANNELS

    def __init__(self, controller: Controller) -> None:
        """``controller``: a built one that :func:`unsupported` accepts."""
        reason = unsupported(controller)
        if reason:
            raise ParameterError(f"no compiled step: {reason}")
        assert isinstance(controller, DiabloController)  # unsupported() said so
        self._parameters, self._indices = kernel_arrays(controller)
        n = len(controller._motors.motors)
        self._joints = n
        self._state = np.zeros(layout.S_WIDTH + 2 * self._indices[layout.I_TAP_COUNT])
        self._observation = np.empty(3 * n + 13)
        self._torques = np.empty(n)
        self._true = np.empty(3 * n + 10)  # sense_and_step's readings
        self._sensors: Sensors | None = None  # whose delay the ring keeps
        self._ring: np.ndarray | None = None
        self._ring_state = np.zeros(2, dtype=np.int64)
        self._log = np.empty(layout.LOG_WIDTH)
        # the paper's admittance runs at its sampling time T, the target's filter at its
        # design's (the same); a suspension at any period
        stabilizer = controller.stabilizer
        self._period, self._periodic = 0.0, ""
        if isinstance(stabilizer, HeadStabilizer):
            self._period = controller.parameters.stabilizer.admittance.sampling_time
            self._periodic = "the admittance sampling time T = {period} s"
        elif isinstance(stabilizer, TargetStabilizer):
            self._period = stabilizer._sampling_time
            self._periodic = "the target design's sampling time {period} s"
        self._checked_dt = math.nan  # the last dt found valid
        self.reset()

    def reset(self) -> None:
        """Back to the initial state."""
        controller_reset(self._state)

    def _check(self, dt: float) -> None:
        """The Python classes' checks of ``dt`` [s], once per new value."""
        require_positive("dt", dt)
        period = self._period
        if period and not abs(dt - period) <= SAMPLING_TIME_TOLERANCE * period:
            raise ParameterError(
                f"dt = {dt!r} s differs from {self._periodic.format(period=period)}; "
                f"allowed within {SAMPLING_TIME_TOLERANCE:.0%}"
            )
        self._checked_dt = dt

    def step(self, observation: Observation, dt: float) -> Command:
        """One control period of ``dt`` [s]."""
        if dt != self._checked_dt:
            self._check(dt)
        self._observation[:] = (
            *observation.joint_positions,
            *observation.joint_velocities,
            *observation.joint_torques,
            *observation.orientation,
            *observation.angular_velocity,
            *observation.linear_acceleration,
            observation.speed_command,
            observation.yaw_rate_command,
            observation.leg_length_command,
        )
        code = controller_step(
            self._parameters,
            self._indices,
            self._state,
            self._observation,
            dt,
            self._torques,
            self._log,
        )
        if code == BAD_COMMAND:
            raise bad_command(observation.leg_length_command)
        return Command(tuple(self._torques.tolist()), tuple(self._log.tolist()))

    def _ring_of(self, sensors: Sensors, dt: float) -> np.ndarray:
        """The delay's ring of ``sensors`` (a new one for new sensors), ``dt`` [s] checked."""
        if dt != self._checked_dt:
            self._check(dt)
        if self._ring is None or self._sensors is not sensors:
            self._sensors = sensors
            self._ring = np.zeros((sensors.parameters.delay_steps + 1, 3 * self._joints + 10))
            self._ring_state = np.zeros(2, dtype=np.int64)
        return self._ring

    def loop_arrays(self, sensors: Sensors, dt: float) -> tuple[np.ndarray, ...]:
        """What a compiled loop passes to ``sensed_step``, ``dt`` [s] checked.

        Returns:
            (params, indices, state, the delay's ring and its state, the true readings',
            the observation's, the torques' and the log's buffers).
        """
        ring = self._ring_of(sensors, dt)
        return (
            self._parameters, self._indices, self._state, ring, self._ring_state, self._true,
            self._observation, self._torques, self._log,
        )  # fmt: skip

    def sense_and_step(
        self,
        sensors: Sensors,
        true: tuple[float, ...],
        speed_command: float,
        leg_length_command: float,
        dt: float,
    ) -> Command:
        """``sensors.read`` and :meth:`step` in one compiled call.

        ``true``: the joints' positions, velocities and applied torques, the IMU's orientation
        (x, y, z, w), gyro and accelerometer, as the simulator gives them; ``sensors``' generator
        draws the noise, the kernel keeps the delay.
        """
        ring = self._ring_of(sensors, dt)
        index = sensors.advance()
        self._true[:] = true
        code = sensed_step(
            self._parameters,
            self._indices,
            self._state,
            ring,
            self._ring_state,
            sensors.block[index],
            self._true,
            speed_command,
            leg_length_command,
            dt,
            self._observation,
            self._torques,
            self._log,
        )
        if code == BAD_COMMAND:
            raise bad_command(leg_length_command)
        return Command(tuple(self._torques.tolist()), tuple(self._log.tolist()))
