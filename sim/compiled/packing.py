"""What the compiled step's arrays hold, copied from a built controller.

Every parameter, and every constant the Python classes derive from them at construction
(the LQR schedule, the gains, the carried CoM's fit, the motors' bounds), is read off the
built :class:`~wbr_dyn.control.diablo_controller.DiabloController`, so that both paths
compute from the same values. :mod:`.layout` says where each goes.
"""

import numpy as np

from wbr_dyn.control.diablo_controller import DiabloController
from wbr_dyn.control.head_stabilizer import HeadStabilizer
from wbr_dyn.control.height_controller import HeightControllerParameters
from wbr_dyn.control.suspension import SuspensionStabilizer
from wbr_dyn.control.target_stabilizer import TargetStabilizer
from wbr_dyn.control.travel_guard import TravelGuard
from wbr_dyn.estimation.leg_sensing import LegSensing
from wbr_dyn.model.actuators import ActuatorModel
from wbr_dyn.model.planar_leg import DEFAULT_MIN_SINGULARITY_MEASURE

from . import layout

# The height channels the kernel has, by DiabloControllerParameters.height_channel.
COMPILED_CHANNELS = ("paper", "skyhook", "lqr-suspension", "target")


def kernel_arrays(controller: DiabloController) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's ``params`` and ``indices`` (:mod:`.layout`) from the built ``controller``.

    Its height channel must be one of :data:`COMPILED_CHANNELS`.
    """
    values: list[float] = [0.0] * layout.P_FIXED
    indices = [0] * layout.I_WIDTH
    _balance(values, indices, controller)
    stabilizer = controller.stabilizer
    taps: tuple[float, ...] = ()
    if isinstance(stabilizer, HeadStabilizer):
        _paper(values, stabilizer)
        _sensing(values, stabilizer._sensing)
    elif isinstance(stabilizer, SuspensionStabilizer):
        _suspension(values, stabilizer)
        _sensing(values, stabilizer._sensing)
    else:
        _target(values, stabilizer)
        _sensing(values, stabilizer._baseline._sensing)
        taps = tuple(map(float, stabilizer._taps))
    balance, motors = controller.balance, controller._motors
    indices[layout.I_SCHEDULE] = len(values)
    for row in balance.schedule._rows:
        values.extend(row)
    _motors(values, indices, motors)
    indices[layout.I_TAPS], indices[layout.I_TAP_COUNT] = len(values), len(taps)
    values.extend(taps)
    indices[layout.I_HISTORY] = layout.S_WIDTH
    return np.array(values, dtype=np.float64), np.array(indices, dtype=np.int64)


def motor_arrays(motors: ActuatorModel) -> tuple[np.ndarray, np.ndarray]:
    """``params`` and ``indices`` of ``motors`` alone, for ``controller_kernel.motors_clip``."""
    values: list[float] = []
    indices = [0] * layout.I_WIDTH
    indices[layout.I_JOINTS] = len(motors.motors)
    _motors(values, indices, motors)
    return np.array(values, dtype=np.float64), np.array(indices, dtype=np.int64)


def _motors(values: list[float], indices: list[int], motors: ActuatorModel) -> None:
    """The motors' bounds: (peak, cap, 1 / no-load speed) each, the safe bounds, couplings."""
    indices[layout.I_MOTORS] = len(values)
    for limits in motors._limits:
        values.extend(limits)
    values.extend(motors._safe_torques)
    values.extend(motors._safe_speeds)
    indices[layout.I_COUPLINGS], indices[layout.I_COUPLED] = len(values), len(motors._legs)
    for knee, wheel, coupling in motors._legs:
        values.extend((float(knee), float(wheel), coupling))


def _balance(values: list[float], indices: list[int], controller: DiabloController) -> None:
    """The joints' slots, the balance, its push and estimators, and the airborne mode."""
    balance = controller.balance
    indices[layout.I_JOINTS] = len(controller._motors.motors)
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


def _sensing(values: list[float], sensings: list[LegSensing] | tuple[LegSensing, ...]) -> None:
    """Both legs' sensing: the detectors, the force estimator and each leg's links."""
    sensing = sensings[0]
    detector, force_detector, estimator = (
        sensing.detector,
        sensing.force_detector,
        sensing.estimator,
    )
    contact, force_contact = detector.parameters, force_detector.parameters
    for at, value in (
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
    for side, part in enumerate(sensings):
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


def _height(values: list[float], height: HeightControllerParameters) -> None:
    """The legs' height controller (eqs. 16-17)."""
    for at, value in (
        (layout.P_HC_FEEDFORWARD_MASS, height.feedforward_mass),
        (layout.P_HC_STIFFNESS, height.stiffness),
        (layout.P_HC_DAMPING, height.damping),
        (layout.P_HC_GRAVITY_MASS, height.gravity_compensation_mass),
        (layout.P_HC_GRAVITY, height.gravity),
        (layout.P_HC_KNEE_LIMIT, height.knee_effort_limit),
    ):
        values[at] = value


def _paper(values: list[float], stabilizer: HeadStabilizer) -> None:
    """The paper's height channel: the admittance, its timing and the legs' PD."""
    head = stabilizer.parameters
    admittance = stabilizer.admittance
    values[layout.P_CHANNEL] = 0.0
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
    ):
        values[at] = value
    _height(values, head.height)


def _suspension(values: list[float], stabilizer: SuspensionStabilizer) -> None:
    """A suspension's law, its velocity filter, its travel guard and its soft legs."""
    law, settings = stabilizer.law, stabilizer.law.settings
    k1, k2 = stabilizer._coupling or (0.0, 0.0)
    velocity = stabilizer._velocity
    values[layout.P_CHANNEL] = 1.0
    for at, value in (
        (layout.P_HS_START_DELAY, stabilizer.start_delay),
        (layout.P_HS_HANGING_FORCE, stabilizer._hanging_force),
        (layout.P_HS_WHEEL_MASS, stabilizer._sensing[0]._wheel_mass),
        (layout.P_SU_SKY_DAMPING, law.sky_damping),
        (layout.P_SU_INTEGRAL, law.integral),
        (layout.P_SU_INTEGRAL_LIMIT, settings.integral_force_limit),
        (layout.P_SU_STIFFNESS_DIFFERENCE, stabilizer._stiffness_difference),
        (layout.P_SU_DAMPING_DIFFERENCE, stabilizer._damping_difference),
        (layout.P_SU_COMPENSATE, float(stabilizer._coupling is not None)),
        (layout.P_SU_K1, k1),
        (layout.P_SU_K2, k2),
        (layout.P_SU_MIN_MEASURE, DEFAULT_MIN_SINGULARITY_MEASURE),
        (layout.P_VF_TIME_CONSTANT, velocity._tau),
        (layout.P_VF_GRAVITY, velocity._gravity),
    ):
        values[at] = value
    if stabilizer._guard is not None:
        _guard(values, stabilizer._guard)
    _height(values, stabilizer._legs[0].parameters)


def _guard(values: list[float], guard: TravelGuard) -> None:
    """A travel guard's margins, impacts and rates."""
    params = guard.params
    for at, value in (
        (layout.P_TG_PRESENT, 1.0),
        (layout.P_TG_ENABLED, float(params.enabled)),
        (layout.P_TG_SOFT_MARGIN, params.soft_margin),
        (layout.P_TG_HARD_MARGIN, params.hard_margin),
        (layout.P_TG_PREVIEW, params.preview_time),
        (layout.P_TG_IMPACT_DAMPING, float(params.impact_damping)),
        (layout.P_TG_IMPACT_FORCE, params.impact_share * guard._static_load),
        (layout.P_TG_HOLD, params.hold_time),
        (layout.P_TG_ENGAGE, params.engage_time),
        (layout.P_TG_RELEASE, params.release_time),
        (layout.P_TG_SHORTEST, guard._shortest),
        (layout.P_TG_LONGEST, guard._longest),
    ):
        values[at] = value


def _target(values: list[float], stabilizer: TargetStabilizer) -> None:
    """The target stabilizer: intent, margins, impacts, wheel path velocity and guard.

    On the paper's channel without admittance (its baseline).
    """
    _paper(values, stabilizer._baseline)
    params = stabilizer.parameters
    shortest, longest = stabilizer._range
    wheels = stabilizer._wheels
    values[layout.P_CHANNEL] = 2.0
    for at, value in (
        (layout.P_TA_FOLLOW, float(params.intent == "follow")),
        (layout.P_TA_HOLD_TIME, params.hold_time),
        (layout.P_TA_CALIBRATION_START, params.calibration_start),
        (layout.P_TA_IMPACT_TIME, params.impact_time),
        (layout.P_TA_IMPACT_FORCE, stabilizer._impact_force),
        (layout.P_TA_RETURN_TIME, params.return_time),
        (layout.P_TA_LOWEST, shortest + params.travel_margin),
        (layout.P_TA_HIGHEST, longest - params.travel_margin),
        (layout.P_TA_START_DELAY, stabilizer.start_delay),
        (layout.P_WP_TIME_CONSTANT, wheels._tau),
        (layout.P_WP_GRAVITY, wheels._gravity),
    ):
        values[at] = value
    _guard(values, stabilizer._guard)
