"""The paper's height channel (``wbr_dyn.control.head_stabilizer``) as compiled functions.

Per leg: the sensing of ``wbr_dyn.estimation.leg_sensing`` (Table indices's detector, the
force estimator of eqs. 5-9 and the force detector), the height controller of eqs.
(16)-(17); for the pair, the admittance of eqs. (10)-(15). The same equations in the
same order as the Python classes they mirror, each named after it; their modules'
docs give the physics. ``leg`` is a leg's block of ``state`` (:data:`.layout.LEG_WIDTH`
values, :mod:`.layout`'s ``L_*`` offsets) and ``links`` its links' coefficients.
"""

import math

import numpy as np

from .balance_kernel import jacobian
from .layout import (
    L_CD_HEAD_SET,
    L_CD_ON_GROUND,
    L_CD_PENDING,
    L_CD_WHEEL_SET,
    L_FD_ON_GROUND,
    L_FD_PENDING,
    L_FD_SET,
    L_FE_CONTACT,
    L_FE_LINKS_SUPPORT,
    L_FE_SUPPORT,
    L_FE_VALID,
    L_FORCE_ON_GROUND,
    L_HC_HIP,
    L_HC_KNEE,
    L_NORMAL_FORCE,
    L_PREVIOUS_DQ1,
    L_PREVIOUS_DQ2,
    L_PREVIOUS_SET,
    LEG_WIDTH,
    LINKS_WIDTH,
    P_AD_A0,
    P_AD_A1,
    P_AD_A2,
    P_AD_INPUT_GAIN,
    P_AD_MAX_LENGTH,
    P_AD_MIN_LENGTH,
    P_CD_GRAVITY,
    P_CD_HEAD_BAND,
    P_CD_OFF_CONFIRM,
    P_CD_ON_CONFIRM,
    P_CD_TIME_CONSTANT,
    P_CD_WHEEL_BAND,
    P_FD_OFF_CONFIRM,
    P_FD_OFF_FORCE,
    P_FD_ON_CONFIRM,
    P_FD_ON_FORCE,
    P_FD_TIME_CONSTANT,
    P_FE_HALF_MASS,
    P_FE_HAS_LINKS,
    P_FE_K1,
    P_FE_K2,
    P_FE_MAX_FORCE,
    P_FE_MIN_MEASURE,
    P_FE_SUBTRACT_LINKS,
    P_HC_DAMPING,
    P_HC_FEEDFORWARD_MASS,
    P_HC_GRAVITY,
    P_HC_GRAVITY_MASS,
    P_HC_KNEE_LIMIT,
    P_HC_STIFFNESS,
    P_HS_ADMITTANCE_ENABLED,
    P_HS_GROUND_SOURCE,
    P_HS_HANGING_FORCE,
    P_HS_HEAD_MASS,
    P_HS_PERIOD,
    P_HS_START_DELAY,
    P_HS_TOUCHDOWN_HOLD,
    P_HS_WHEEL_MASS,
    P_LINKS,
    P_LS_USE_FORCE,
    S_AD_ACCELERATION,
    S_AD_DELTA,
    S_AD_DELTA_PREVIOUS,
    S_AD_RATE,
    S_HS_SINCE_TOUCHDOWN,
    S_HS_TIME,
    S_LEGS,
)
from .numerics import clip, kernel

FOLDED_LENGTH = 1e-6  # [m] height_controller.FOLDED_LENGTH


@kernel
def leg_reset(leg: np.ndarray) -> None:
    """``LegSensing.reset`` and ``HeightController.reset`` of one leg."""
    leg[:] = 0.0
    leg[L_FORCE_ON_GROUND] = leg[L_CD_ON_GROUND] = 1.0
    leg[L_FD_ON_GROUND] = 1.0


@kernel
def _low_pass(leg: np.ndarray, at: int, time_constant: float, sample: float, dt: float) -> float:
    """``LowPassFilter.update`` of the filter whose (set, value) are ``leg[at:at + 2]``."""
    if leg[at] == 0.0 or time_constant == 0.0:
        leg[at], leg[at + 1] = 1.0, sample
    else:
        leg[at + 1] += dt / (time_constant + dt) * (sample - leg[at + 1])
    return leg[at + 1]


@kernel
def _classify(value: float, reference: float, band: float) -> int:
    """``contact_detection.classify``: -1 below, 0 equal, 1 above."""
    if value > reference + band:
        return 1
    if value < reference - band:
        return -1
    return 0


@kernel
def _contact_step(
    params: np.ndarray, leg: np.ndarray, head: float, wheel: float, dt: float
) -> bool:
    """``ContactDetector.step``: Table indices, filtered and debounced."""
    on_ground = leg[L_CD_ON_GROUND] != 0.0
    if not (math.isfinite(head) and math.isfinite(wheel)):
        return on_ground
    time_constant = params[P_CD_TIME_CONSTANT]
    zdd = _low_pass(leg, L_CD_HEAD_SET, time_constant, head, dt)
    a_z = _low_pass(leg, L_CD_WHEEL_SET, time_constant, wheel, dt)
    head_class = _classify(zdd, params[P_CD_GRAVITY], params[P_CD_HEAD_BAND])
    wheel_class = _classify(a_z, 0.0, params[P_CD_WHEEL_BAND])
    raw = (
        (head_class == 1 and wheel_class == -1)
        or (head_class == -1 and wheel_class == 1)
        or (head_class == 0 and wheel_class == 0)
    )
    if raw == on_ground:
        leg[L_CD_PENDING] = 0.0
        return on_ground
    leg[L_CD_PENDING] += dt
    confirm = params[P_CD_ON_CONFIRM] if raw else params[P_CD_OFF_CONFIRM]
    if leg[L_CD_PENDING] >= confirm - 1e-12:
        on_ground = raw
        leg[L_CD_ON_GROUND] = 1.0 if raw else 0.0
        leg[L_CD_PENDING] = 0.0
    return on_ground


@kernel
def _force_contact_step(
    params: np.ndarray, leg: np.ndarray, normal_force: float, dt: float
) -> bool:
    """``ForceContactDetector.step``: the normal force with hysteresis."""
    on_ground = leg[L_FD_ON_GROUND] != 0.0
    if not math.isfinite(normal_force):
        return on_ground
    force = _low_pass(leg, L_FD_SET, params[P_FD_TIME_CONSTANT], normal_force, dt)
    if on_ground:
        wants_change, confirm = force < params[P_FD_OFF_FORCE], params[P_FD_OFF_CONFIRM]
    else:
        wants_change, confirm = force > params[P_FD_ON_FORCE], params[P_FD_ON_CONFIRM]
    if not wants_change:
        leg[L_FD_PENDING] = 0.0
        return on_ground
    leg[L_FD_PENDING] += dt
    if leg[L_FD_PENDING] >= confirm - 1e-12:
        on_ground = not on_ground
        leg[L_FD_ON_GROUND] = 1.0 if on_ground else 0.0
        leg[L_FD_PENDING] = 0.0
    return on_ground


@kernel
def _estimator_step(
    params: np.ndarray,
    leg: np.ndarray,
    links: np.ndarray,
    q1: float,
    q2: float,
    tau_hip: float,
    tau_knee: float,
    tau_wheel: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    specific_force_z: float,
) -> None:
    """``LegForceEstimator.step``: eqs. (6)-(9)."""
    tau1 = tau_hip + params[P_FE_K1] * tau_wheel
    tau2 = tau_knee + params[P_FE_K2] * tau_wheel
    total = q1 + q2 + tau1 + tau2 + body_x_axis_z + body_z_axis_z + specific_force_z
    if not math.isfinite(total):
        leg[L_FE_VALID] = 0.0
        return
    if not abs(math.sin(q2)) >= params[P_FE_MIN_MEASURE]:  # singular: hold the last estimate
        leg[L_FE_VALID] = 0.0
        return
    j11, j12, j21, j22 = jacobian(params, q1, q2)
    det = j11 * j22 - j12 * j21
    f_x, f_z = (j22 * tau1 - j21 * tau2) / det, (j11 * tau2 - j12 * tau1) / det
    links_z = 0.0
    subtract = params[P_FE_SUBTRACT_LINKS] != 0.0
    if params[P_FE_HAS_LINKS] != 0.0:
        p11x, p11z, p12x, p12z = links[0], links[1], links[2], links[3]
        p21x, p21z, p22x, p22z, weight = links[4], links[5], links[6], links[7], links[8]
        hip_x = -p11x * j21 - p12x * j22 + p21x * j11 + p22x * j12
        hip_z = -p11z * j21 - p12z * j22 + p21z * j11 + p22z * j12
        knee_x = -(p11x + p12x) * j22 + (p21x + p22x) * j12
        knee_z = -(p11z + p12z) * j22 + (p21z + p22z) * j12
        hold_hip = weight * (body_x_axis_z * hip_x + body_z_axis_z * hip_z)
        hold_knee = weight * (body_x_axis_z * knee_x + body_z_axis_z * knee_z)
        g_x = (j22 * hold_hip - j21 * hold_knee) / det
        g_z = (j11 * hold_knee - j12 * hold_hip) / det
        links_z = body_x_axis_z * g_x + body_z_axis_z * g_z
        if subtract:
            f_x -= g_x
            f_z -= g_z
    limit = params[P_FE_MAX_FORCE]
    vertical = body_x_axis_z * f_x + body_z_axis_z * f_z
    leg[L_FE_SUPPORT] = clip(-vertical, -limit, limit)
    links_vertical = vertical if subtract else vertical - links_z
    leg[L_FE_LINKS_SUPPORT] = clip(-links_vertical, -limit, limit)
    leg[L_FE_CONTACT] = clip(vertical + params[P_FE_HALF_MASS] * specific_force_z, -limit, limit)
    leg[L_FE_VALID] = 1.0


@kernel
def sense(
    params: np.ndarray,
    leg: np.ndarray,
    links: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    wheel_mass: float,
    dt: float,
) -> tuple[bool, float]:
    """``LegSensing.sense``: (on the ground, a_z [m/s^2]).

    ``sensors``: (q1, q2, dq1, dq2, hip, knee and wheel torques), the paper's convention.
    """
    q1, q2, dq1, dq2 = sensors[0], sensors[1], sensors[2], sensors[3]
    if leg[L_PREVIOUS_SET] == 0.0:
        ddq1 = ddq2 = 0.0
    else:
        ddq1 = (dq1 - leg[L_PREVIOUS_DQ1]) / dt
        ddq2 = (dq2 - leg[L_PREVIOUS_DQ2]) / dt
    leg[L_PREVIOUS_SET], leg[L_PREVIOUS_DQ1], leg[L_PREVIOUS_DQ2] = 1.0, dq1, dq2
    if math.isfinite(q1 + q2 + dq1 + dq2 + ddq1 + ddq2):  # PlanarLeg.wheel_acceleration
        j11, j12, j21, j22 = jacobian(params, q1, q2)
        dq12 = dq1 + dq2
        d11 = -(j21 - j22) * dq1 - j22 * dq12
        d12 = -j22 * dq12
        d21 = (j11 - j12) * dq1 + j12 * dq12
        d22 = j12 * dq12
        a_x = d11 * dq1 + d12 * dq2 + j11 * ddq1 + j12 * ddq2
        a_z = d21 * dq1 + d22 * dq2 + j21 * ddq1 + j22 * ddq2
    else:
        a_x = a_z = math.nan
    on_ground = _contact_step(params, leg, specific, a_z, dt)
    _estimator_step(
        params,
        leg,
        links,
        q1,
        q2,
        sensors[4],
        sensors[5],
        sensors[6],
        body_x_axis_z,
        body_z_axis_z,
        specific,
    )
    vertical = body_x_axis_z * a_x + body_z_axis_z * a_z
    normal = leg[L_FE_LINKS_SUPPORT] + wheel_mass * (specific + vertical)
    if leg[L_FE_VALID] != 0.0 and math.isfinite(normal):
        leg[L_NORMAL_FORCE] = normal
        on = _force_contact_step(params, leg, normal, dt)
        leg[L_FORCE_ON_GROUND] = 1.0 if on else 0.0
    if params[P_LS_USE_FORCE] != 0.0:
        on_ground = leg[L_FORCE_ON_GROUND] != 0.0
    return on_ground, (a_z if math.isfinite(a_z) else 0.0)


@kernel
def sense_leg(
    params: np.ndarray,
    state: np.ndarray,
    side: int,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    dt: float,
) -> bool:
    """:func:`sense` of leg ``side`` (0 left, 1 right) on its blocks: on the ground."""
    block = state[S_LEGS + side * LEG_WIDTH : S_LEGS + (side + 1) * LEG_WIDTH]
    links = params[P_LINKS + side * LINKS_WIDTH : P_LINKS + (side + 1) * LINKS_WIDTH]
    on_ground, _ = sense(
        params,
        block,
        links,
        sensors[side],
        specific,
        body_x_axis_z,
        body_z_axis_z,
        params[P_HS_WHEEL_MASS],
        dt,
    )
    return on_ground


@kernel
def relative_vertical_velocity(
    params: np.ndarray, sensors: np.ndarray, body_x_axis_z: float, body_z_axis_z: float
) -> float:
    """``head_velocity_filter.relative_vertical_velocity`` [m/s].

    The head's vertical velocity relative to the axles, both legs' mean; a leg with a
    non-finite sample adds nothing.
    """
    relative = 0.0
    for side in range(2):
        q1, q2, dq1, dq2 = sensors[side, 0], sensors[side, 1], sensors[side, 2], sensors[side, 3]
        if math.isfinite(q1 + q2 + dq1 + dq2):
            j11, j12, j21, j22 = jacobian(params, q1, q2)
            v_x, v_z = j11 * dq1 + j12 * dq2, j21 * dq1 + j22 * dq2
            relative -= 0.5 * (body_x_axis_z * v_x + body_z_axis_z * v_z)
    return relative


@kernel
def height_step(
    params: np.ndarray,
    leg: np.ndarray,
    sensors: np.ndarray,
    length_desired: float,
    rate_desired: float,
    acceleration_desired: float,
    extra_force: float,
) -> tuple[float, float]:
    """``HeightController.step``: (tau_hip, tau_knee) [N m] of eqs. (16)-(17)."""
    q1, q2, dq1, dq2 = sensors[0], sensors[1], sensors[2], sensors[3]
    if not math.isfinite(
        q1 + q2 + dq1 + dq2 + length_desired + rate_desired + acceleration_desired + extra_force
    ):
        return leg[L_HC_HIP], leg[L_HC_KNEE]
    j11, j12, j21, j22 = jacobian(params, q1, q2)
    x, z = j21, -j11
    length = math.hypot(x, z)
    rate = (x * j12 + z * j22) * dq2 / length if length > FOLDED_LENGTH else 0.0
    force = (
        params[P_HC_FEEDFORWARD_MASS] * acceleration_desired
        + params[P_HC_STIFFNESS] * (length_desired - length)
        + params[P_HC_DAMPING] * (rate_desired - rate)
        + params[P_HC_GRAVITY_MASS] * params[P_HC_GRAVITY]
        + extra_force
    )
    scale = force / length if length > FOLDED_LENGTH else 0.0
    f_x, f_z = x * scale, z * scale
    knee_limit = params[P_HC_KNEE_LIMIT]
    tau_knee = j12 * f_x + j22 * f_z
    leg[L_HC_HIP] = j11 * f_x + j21 * f_z
    leg[L_HC_KNEE] = clip(tau_knee, -knee_limit, knee_limit)
    return leg[L_HC_HIP], leg[L_HC_KNEE]


@kernel
def admittance_reset(state: np.ndarray) -> None:
    """``DiscreteAdmittance.reset``."""
    state[S_AD_DELTA : S_AD_ACCELERATION + 1] = 0.0


@kernel
def admittance_step(
    params: np.ndarray, state: np.ndarray, contact_force_z: float, nominal: float
) -> float:
    """``DiscreteAdmittance.step``: eqs. (13)-(14), the adjusted leg length L' [m]."""
    delta = (
        params[P_AD_INPUT_GAIN] * contact_force_z
        - params[P_AD_A1] * state[S_AD_DELTA]
        - params[P_AD_A2] * state[S_AD_DELTA_PREVIOUS]
    ) / params[P_AD_A0]
    delta = clip(delta, params[P_AD_MIN_LENGTH] - nominal, params[P_AD_MAX_LENGTH] - nominal)
    period = params[P_HS_PERIOD]
    rate = (delta - state[S_AD_DELTA]) / period
    state[S_AD_ACCELERATION] = (rate - state[S_AD_RATE]) / period
    state[S_AD_RATE] = rate
    state[S_AD_DELTA_PREVIOUS] = state[S_AD_DELTA]
    state[S_AD_DELTA] = delta
    return nominal + delta


@kernel
def paper_step(
    params: np.ndarray,
    state: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    command_length: float,
    command_rate: float,
    offsets: tuple[float, float],
    airborne: bool,
    dt: float,
    out: np.ndarray,
) -> int:
    """``HeadStabilizer.track``: 0, or 1 if the command is not finite.

    ``command_length`` [m] and ``command_rate`` [m/s]: L_d and its rate (the observation's,
    or a target's on top).

    ``out``: per leg (hip torque, knee torque, on the ground, reference), then beta_s (0).
    """
    left_offset, right_offset = offsets[0], offsets[1]
    if not math.isfinite(command_length + (0.0 + left_offset + right_offset) + command_rate + 0.0):
        return 1
    state[S_HS_TIME] += dt
    if airborne:
        state[S_HS_SINCE_TOUCHDOWN] = 0.0
    else:
        state[S_HS_SINCE_TOUCHDOWN] += dt
    active = (
        state[S_HS_TIME] > params[P_HS_START_DELAY]
        and state[S_HS_SINCE_TOUCHDOWN] > params[P_HS_TOUCHDOWN_HOLD]
    )
    on = np.empty(2, dtype=np.bool_)
    for side in range(2):
        on[side] = sense_leg(
            params, state, side, sensors, specific, body_x_axis_z, body_z_axis_z, dt
        )
    if airborne:
        on[0] = on[1] = False
    left_leg = state[S_LEGS : S_LEGS + LEG_WIDTH]
    right_leg = state[S_LEGS + LEG_WIDTH : S_LEGS + 2 * LEG_WIDTH]
    if on[0] and on[1] and active and params[P_HS_ADMITTANCE_ENABLED] != 0.0:
        if params[P_HS_GROUND_SOURCE] == 0.0:
            total_force = left_leg[L_FE_CONTACT] + right_leg[L_FE_CONTACT]
        else:  # HeadStabilizer._ground_force
            wheel_weight = params[P_HS_WHEEL_MASS] * params[P_HC_GRAVITY]
            head = 0.5 * params[P_HS_HEAD_MASS] * specific
            total_force = (
                0.0
                + (wheel_weight - left_leg[L_NORMAL_FORCE] + head)
                + (wheel_weight - right_leg[L_NORMAL_FORCE] + head)
            )
        delta = admittance_step(params, state, total_force, command_length) - command_length
        rate, acceleration = state[S_AD_RATE], state[S_AD_ACCELERATION]
    else:
        admittance_reset(state)
        delta = rate = acceleration = 0.0
    rate += command_rate
    acceleration += 0.0
    hanging = params[P_HS_HANGING_FORCE] if airborne else 0.0
    references = (command_length + left_offset + delta, command_length + right_offset + delta)
    for side in range(2):
        block = state[S_LEGS + side * LEG_WIDTH : S_LEGS + (side + 1) * LEG_WIDTH]
        out[4 * side], out[4 * side + 1] = height_step(
            params, block, sensors[side], references[side], rate, acceleration, hanging
        )
        out[4 * side + 2] = 1.0 if on[side] else 0.0
        out[4 * side + 3] = references[side]
    out[8] = 0.0  # the paper's legs have no stiff blend
    return 0
