"""A shipped controller's step as one compiled call: ``compiled(controller)``.

:class:`CompiledController` takes a built
:class:`~wbr_dyn.control.diablo_controller.DiabloController` and runs its step in the
kernel of :mod:`.controller_kernel`, with the controller's own numbers: every
parameter and every constant its classes derive at construction (the LQR schedule,
the gains, the carried CoM's fit, the motors' bounds) is copied from the built
objects into the kernel's arrays, so both paths compute from the same values. It
keeps the :class:`~wbr_dyn.control.controller.Controller` protocol (``log_channels``,
``reset()``, ``step(observation, dt) -> Command``), so the runner uses it as it uses
the Python controller. The height channels compiled so far are the paper's (the
``baseline`` and ``admittance`` controllers); :func:`unsupported` says why another
one runs on the Python path.
"""

import math

import numpy as np

from wbr_dyn.control.controller import Command, Controller, Observation
from wbr_dyn.control.diablo_controller import LOG_CHANNELS, DiabloController
from wbr_dyn.control.head_stabilizer import SAMPLING_TIME_TOLERANCE, HeadStabilizer
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.validation import require_positive

from . import layout
from .controller_kernel import BAD_COMMAND, controller_reset, controller_step


def unsupported(controller: object) -> str:
    """Why ``controller`` has no compiled step ("" when it has one)."""
    if type(controller) is not DiabloController:
        return f"{type(controller).__name__} is not a shipped controller"
    channel = controller.parameters.height_channel
    if channel != "paper":
        return f"the {channel!r} height channel is not compiled yet"
    return ""


def _parameters(controller: DiabloController) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's ``params`` and ``indices`` (:mod:`.layout`) from the built ``controller``."""
    balance, stabilizer = controller.balance, controller.stabilizer
    assert isinstance(stabilizer, HeadStabilizer)  # unsupported() said so
    motors = controller._motors
    n = len(motors.motors)
    rows = balance.schedule._rows
    values: list[float] = [0.0] * layout.P_FIXED
    indices = [0] * layout.I_WIDTH
    indices[layout.I_JOINTS] = n
    for side, (first, signs) in enumerate(((layout.I_LEFT, 0), (layout.I_RIGHT, 5))):
        hip, knee, wheel, hip_sign, knee_sign, hip_offset, knee_offset, wheel_sign = (
            controller._slots[side]
        )
        indices[first : first + 3] = [hip, knee, wheel]
        at = layout.P_LEG_SIGNS + signs
        values[at : at + 5] = [hip_sign, knee_sign, hip_offset, knee_offset, wheel_sign]
    leg = balance.leg
    values[layout.P_THIGH], values[layout.P_SHANK] = leg.thigh_length, leg.shank_length
    schedule = balance.schedule
    values[layout.P_SCHEDULE_FIRST], values[layout.P_SCHEDULE_STEP] = (
        schedule._first,
        schedule._step,
    )
    indices[layout.I_SCHEDULE_LAST] = schedule._last_index
    values[layout.P_COM_X : layout.P_COM_X + 9] = balance.carried_com._x
    values[layout.P_COM_Z : layout.P_COM_Z + 9] = balance.carried_com._z
    values[layout.P_BODY_MASS] = balance._body_mass
    values[layout.P_BODY_COM : layout.P_BODY_COM + 2] = balance._body_com
    values[layout.P_IMU : layout.P_IMU + 2] = balance._imu
    values[layout.P_GRAVITY], values[layout.P_WHEEL_RADIUS] = (
        balance._gravity,
        balance._wheel_radius,
    )
    values[layout.P_HALF_TRACK], values[layout.P_BLOCKED_INERTIA] = (
        balance._half_track,
        balance._blocked_inertia,
    )
    values[layout.P_PITCH_GAINS : layout.P_PITCH_GAINS + 2] = balance.pitch_gains
    values[layout.P_SPLIT_GAINS : layout.P_SPLIT_GAINS + 2] = balance.split_gains
    values[layout.P_YAW_GAINS : layout.P_YAW_GAINS + 2] = balance.yaw_gains
    written = balance.parameters
    values[layout.P_POSITION_ERROR_LIMIT] = written.position_error_limit
    values[layout.P_MAX_LEAN], values[layout.P_ROLL_GAIN] = written.max_lean, written.roll_gain
    ground = balance.ground_speed.parameters
    values[layout.P_GS_TIME_CONSTANT], values[layout.P_GS_SLIP_SPEED] = (
        ground.time_constant,
        ground.slip_speed,
    )
    values[layout.P_GS_MAX_SLIP_TIME] = ground.max_slip_time
    push = balance.push.parameters
    for at, value in (
        (layout.P_PUSH_ENABLED, float(push.enabled)),
        (layout.P_PUSH_THRESHOLD, push.threshold),
        (layout.P_PUSH_STOPPED_SPEED, push.stopped_speed),
        (layout.P_PUSH_LAG_THRESHOLD, push.lag_threshold),
        (layout.P_PUSH_RATE, push.rate),
        (layout.P_PUSH_DECAY_TIME, push.decay_time),
        (layout.P_PUSH_MAX_TORQUE, push.max_torque),
        (layout.P_PUSH_MAX_LEAN, push.max_lean),
        (layout.P_PUSH_FRICTION_TORQUE, balance.push._friction_torque),
        (layout.P_PUSH_SIN_LEAN, balance.push._sin_lean),
        (layout.P_PUSH_GIVE_UP_TIME, push.give_up_time),
        (layout.P_PUSH_SLIP_SPEED, push.slip_speed),
        (layout.P_PUSH_SLIP_TIME, push.slip_time),
        (layout.P_PUSH_STOP_DECELERATION, push.stop_deceleration),
        (layout.P_PUSH_BLOCKED_FREQUENCY, push.blocked_frequency),
        (layout.P_PUSH_BLOCKED_DAMPING, push.blocked_damping_ratio),
        (layout.P_GR_TIME_CONSTANT, balance.resistance.parameters.time_constant),
        (layout.P_GR_ROLLING_MASS, balance.resistance._rolling_mass),
        (layout.P_AIR_ENABLED, float(controller.airborne.enabled)),
        (layout.P_AIR_LIFT_OFF_TIME, controller.airborne.lift_off_time),
        (layout.P_AIR_WHEEL_DAMPING, controller.parameters.airborne.wheel_damping),
    ):
        values[at] = value
    head = stabilizer.parameters
    admittance = stabilizer.admittance
    height = head.height
    sensing = stabilizer._sensing[0]
    detector, force_detector, estimator = (
        sensing.detector,
        sensing.force_detector,
        sensing.estimator,
    )
    contact, force_contact = detector.parameters, force_detector.parameters
    for at, value in (
        (layout.P_HS_PERIOD, head.admittance.sampling_time),
        (layout.P_HS_START_DELAY, head.start_delay),
        (layout.P_HS_TOUCHDOWN_HOLD, head.touchdown_hold),
        (layout.P_HS_ADMITTANCE_ENABLED, float(head.admittance_enabled)),
        (layout.P_HS_GROUND_SOURCE, float(head.force_source == "ground")),
        (layout.P_HS_HANGING_FORCE, stabilizer._hanging_force),
        (layout.P_HS_WHEEL_MASS, head.force_contact.wheel_mass),
        (layout.P_HS_HEAD_MASS, head.estimator.mass),
        (layout.P_AD_A0, admittance._a0),
        (layout.P_AD_A1, admittance._a1),
        (layout.P_AD_A2, admittance._a2),
        (layout.P_AD_INPUT_GAIN, admittance._input_gain),
        (layout.P_AD_MIN_LENGTH, head.admittance.min_leg_length),
        (layout.P_AD_MAX_LENGTH, head.admittance.max_leg_length),
        (layout.P_HC_FEEDFORWARD_MASS, height.feedforward_mass),
        (layout.P_HC_STIFFNESS, height.stiffness),
        (layout.P_HC_DAMPING, height.damping),
        (layout.P_HC_GRAVITY_MASS, height.gravity_compensation_mass),
        (layout.P_HC_GRAVITY, height.gravity),
        (layout.P_HC_KNEE_LIMIT, height.knee_effort_limit),
        (layout.P_LS_USE_FORCE, float(sensing._use_force)),
        (layout.P_CD_HEAD_BAND, contact.head_acceleration_band),
        (layout.P_CD_WHEEL_BAND, contact.wheel_acceleration_band),
        (layout.P_CD_TIME_CONSTANT, detector._head_filter._time_constant),
        (layout.P_CD_OFF_CONFIRM, contact.off_ground_confirm_time),
        (layout.P_CD_ON_CONFIRM, contact.touchdown_confirm_time),
        (layout.P_CD_GRAVITY, contact.gravity),
        (layout.P_FD_TIME_CONSTANT, force_detector._filter._time_constant),
        (layout.P_FD_OFF_FORCE, force_contact.off_force),
        (layout.P_FD_ON_FORCE, force_contact.on_force),
        (layout.P_FD_OFF_CONFIRM, force_contact.off_confirm_time),
        (layout.P_FD_ON_CONFIRM, force_contact.on_confirm_time),
        (layout.P_FE_HALF_MASS, estimator._half_mass),
        (layout.P_FE_K1, estimator._k1),
        (layout.P_FE_K2, estimator._k2),
        (layout.P_FE_MIN_MEASURE, estimator._min_measure),
        (layout.P_FE_MAX_FORCE, estimator._max_force),
        (layout.P_FE_SUBTRACT_LINKS, float(estimator._leg_weight is not None)),
        (layout.P_FE_HAS_LINKS, float(estimator._links is not None)),
    ):
        values[at] = value
    for side, part in enumerate(stabilizer._sensing):
        links = part.estimator._links
        if links is not None:
            (p11x, p11z), (p12x, p12z), (p21x, p21z), (p22x, p22z) = links._coefficients
            at = layout.P_LINKS + side * layout.LINKS_WIDTH
            values[at : at + layout.LINKS_WIDTH] = [
                p11x,
                p11z,
                p12x,
                p12z,
                p21x,
                p21z,
                p22x,
                p22z,
                links._weight,
            ]
    indices[layout.I_SCHEDULE] = len(values)
    for row in rows:
        values.extend(row)
    indices[layout.I_MOTORS] = len(values)
    for limits in motors._limits:
        values.extend(limits)
    values.extend(motors._safe_torques)
    values.extend(motors._safe_speeds)
    indices[layout.I_COUPLINGS], indices[layout.I_COUPLED] = len(values), len(motors._legs)
    for knee, wheel, coupling in motors._legs:
        values.extend((float(knee), float(wheel), coupling))
    return np.array(values, dtype=np.float64), np.array(indices, dtype=np.int64)


class CompiledController:
    """A :class:`DiabloController`'s step in one compiled call; the same protocol."""

    log_channels = LOG_CHANNELS

    def __init__(self, controller: Controller) -> None:
        """``controller``: a built one that :func:`unsupported` accepts."""
        reason = unsupported(controller)
        if reason:
            raise ParameterError(f"no compiled step: {reason}")
        assert isinstance(controller, DiabloController)  # unsupported() said so
        self.controller = controller
        self._parameters, self._indices = _parameters(controller)
        n = len(controller._motors.motors)
        self._joints = n
        self._state = np.zeros(layout.S_WIDTH)
        self._observation = np.empty(3 * n + 13)
        self._torques = np.empty(n)
        self._log = np.empty(layout.LOG_WIDTH)
        self._period = controller.parameters.stabilizer.admittance.sampling_time
        self._checked_dt = math.nan  # the last dt found valid
        self.reset()

    def reset(self) -> None:
        """Back to the initial state."""
        controller_reset(self._state)

    def _check(self, dt: float) -> None:
        """The Python classes' checks of ``dt`` [s], once per new value."""
        require_positive("dt", dt)
        period = self._period
        if not abs(dt - period) <= SAMPLING_TIME_TOLERANCE * period:
            raise ParameterError(
                f"dt = {dt!r} s differs from the admittance sampling time T = {period} s; "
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
            raise ParameterError(
                f"leg length command must be finite, got {observation.leg_length_command!r} m, "
                "0.0 m/s, 0.0 m/s^2"
            )
        return Command(tuple(self._torques.tolist()), tuple(self._log.tolist()))
