"""The active suspensions (``wbr_dyn.control.suspension``) as compiled functions.

The skyhook, the LQR suspension and the hybrid share one leg-force law
(:class:`~wbr_dyn.control.suspension.SuspensionStabilizer`), its head velocity filter
(:class:`~wbr_dyn.estimation.head_velocity_filter.HeadVelocityFilter`) and travel guard
(:class:`~wbr_dyn.control.travel_guard.TravelGuard`); their modules' docs give the
physics. The same equations in the same order as the Python classes, each named after
it, on the arrays of :mod:`.layout`.
"""

import math

import numpy as np

from .balance_kernel import jacobian
from .height_kernel import height_step, relative_vertical_velocity, sense_leg
from .layout import (
    L_NORMAL_FORCE,
    LEG_WIDTH,
    P_HS_HANGING_FORCE,
    P_HS_START_DELAY,
    P_SHANK,
    P_SU_COMPENSATE,
    P_SU_DAMPING_DIFFERENCE,
    P_SU_INTEGRAL,
    P_SU_INTEGRAL_LIMIT,
    P_SU_K1,
    P_SU_K2,
    P_SU_MIN_MEASURE,
    P_SU_SKY_DAMPING,
    P_SU_STIFFNESS_DIFFERENCE,
    P_TG_ENABLED,
    P_TG_ENGAGE,
    P_TG_HARD_MARGIN,
    P_TG_HOLD,
    P_TG_IMPACT_DAMPING,
    P_TG_IMPACT_FORCE,
    P_TG_LONGEST,
    P_TG_PRESENT,
    P_TG_PREVIEW,
    P_TG_RELEASE,
    P_TG_SHORTEST,
    P_TG_SOFT_MARGIN,
    P_THIGH,
    P_VF_GRAVITY,
    P_VF_TIME_CONSTANT,
    S_LEGS,
    S_SU_INTEGRAL,
    S_SU_TIME,
    S_TG_BLEND,
    S_TG_DAMPING_BLEND,
    S_TG_SINCE_IMPACT,
    S_VF_HIGH,
    S_VF_LOW,
)
from .numerics import clip, kernel, largest, smallest


@kernel
def suspension_reset(state: np.ndarray) -> None:
    """``SuspensionStabilizer.reset`` but its legs' (``height_kernel.leg_reset``)."""
    state[S_SU_TIME : S_TG_SINCE_IMPACT + 1] = 0.0
    state[S_TG_SINCE_IMPACT] = math.inf


@kernel
def leg_length_and_rate(params: np.ndarray, q2: float, dq2: float) -> tuple[float, float]:
    """``PlanarLeg.leg_length_and_rate``: (|OC| [m], its rate [m/s])."""
    thigh, shank = params[P_THIGH], params[P_SHANK]
    length = math.sqrt(
        largest(thigh * thigh + shank * shank + 2.0 * thigh * shank * math.cos(q2), 0.0)
    )
    if length == 0.0:
        return length, 0.0
    return length, -thigh * shank * math.sin(q2) * dq2 / length


@kernel
def _velocity_update(
    params: np.ndarray,
    state: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    airborne: bool,
    dt: float,
) -> float:
    """``HeadVelocityFilter.update``: v_hat [m/s]."""
    tau = params[P_VF_TIME_CONSTANT]
    if math.isfinite(specific):
        leak = 0.0 if airborne else state[S_VF_HIGH] / tau
        state[S_VF_HIGH] += dt * ((specific - params[P_VF_GRAVITY]) - leak)
    if airborne:
        return state[S_VF_HIGH] + state[S_VF_LOW]
    relative = relative_vertical_velocity(params, sensors, body_x_axis_z, body_z_axis_z)
    if math.isfinite(relative):
        state[S_VF_LOW] += dt / tau * (relative - state[S_VF_LOW])
    return state[S_VF_HIGH] + state[S_VF_LOW]


@kernel
def _follow(params: np.ndarray, blend: float, target: float, dt: float) -> float:
    """``TravelGuard._follow``."""
    if target > blend:
        return smallest(blend + dt / params[P_TG_ENGAGE], target)
    return largest(blend - dt / params[P_TG_RELEASE], target)


@kernel
def guard_update(
    params: np.ndarray,
    state: np.ndarray,
    lengths: np.ndarray,
    rates: np.ndarray,
    forces: np.ndarray,
    dt: float,
) -> tuple[float, float]:
    """``TravelGuard.update``: (beta_s, beta_d)."""
    if params[P_TG_ENABLED] == 0.0:
        state[S_TG_BLEND] = state[S_TG_DAMPING_BLEND] = 0.0
        return 0.0, 0.0
    impact = False
    if params[P_TG_IMPACT_DAMPING] != 0.0:
        for force in forces:
            if math.isfinite(force) and force > params[P_TG_IMPACT_FORCE]:
                impact = True
    if impact:
        state[S_TG_SINCE_IMPACT] = 0.0
    else:
        state[S_TG_SINCE_IMPACT] += dt
    nearest = math.inf  # TravelGuard.target
    soft, hard = params[P_TG_SOFT_MARGIN], params[P_TG_HARD_MARGIN]
    for side in range(len(lengths)):
        length, rate = lengths[side], rates[side]
        if math.isfinite(length + rate):
            ahead = length + rate * params[P_TG_PREVIEW]
            low, high = (ahead, length) if ahead < length else (length, ahead)
            margin = smallest(low - params[P_TG_SHORTEST], params[P_TG_LONGEST] - high)
            nearest = smallest(nearest, margin)
    spring = 0.0 if nearest == math.inf else clip((soft - nearest) / (soft - hard), 0.0, 1.0)
    damping = 1.0 if state[S_TG_SINCE_IMPACT] <= params[P_TG_HOLD] else spring
    state[S_TG_BLEND] = _follow(params, state[S_TG_BLEND], spring, dt)
    state[S_TG_DAMPING_BLEND] = _follow(params, state[S_TG_DAMPING_BLEND], damping, dt)
    return state[S_TG_BLEND], state[S_TG_DAMPING_BLEND]


@kernel
def _reaction_along_leg(params: np.ndarray, q1: float, q2: float, tau_wheel: float) -> float:
    """``contact_force_estimator.wheel_reaction_along_leg`` [N]."""
    if not math.isfinite(q1 + q2 + tau_wheel):
        return 0.0
    if not abs(math.sin(q2)) >= params[P_SU_MIN_MEASURE]:
        return 0.0
    j11, j12, j21, j22 = jacobian(params, q1, q2)
    tau1, tau2 = params[P_SU_K1] * tau_wheel, params[P_SU_K2] * tau_wheel
    det = j11 * j22 - j12 * j21
    f_x, f_z = (j22 * tau1 - j21 * tau2) / det, (j11 * tau2 - j12 * tau1) / det
    thigh, shank = params[P_THIGH], params[P_SHANK]
    q12 = q1 + q2
    x = thigh * math.sin(q1) + shank * math.sin(q12)
    z = -thigh * math.cos(q1) - shank * math.cos(q12)
    return (x * f_x + z * f_z) / math.hypot(x, z)


@kernel
def suspension_step(
    params: np.ndarray,
    state: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    nominal: float,
    offsets: tuple[float, float],
    airborne: bool,
    dt: float,
    out: np.ndarray,
) -> None:
    """``SuspensionStabilizer.step``.

    ``out``: per leg (hip torque, knee torque, on the ground, reference), then beta_s.
    """
    sky_force = (
        -0.5
        * params[P_SU_SKY_DAMPING]
        * _velocity_update(
            params, state, sensors, specific, body_x_axis_z, body_z_axis_z, airborne, dt
        )
    )
    errors, rates, lengths, references = np.empty(2), np.empty(2), np.empty(2), np.empty(2)
    forces = np.empty(2)
    for side in range(2):
        block = state[S_LEGS + side * LEG_WIDTH : S_LEGS + (side + 1) * LEG_WIDTH]
        on = sense_leg(params, state, side, sensors, specific, body_x_axis_z, body_z_axis_z, dt)
        out[4 * side + 2] = 1.0 if on else 0.0
        q1, q2, dq1, dq2 = sensors[side, 0], sensors[side, 1], sensors[side, 2], sensors[side, 3]
        reference = nominal + offsets[side]
        if math.isfinite(q1 + q2 + dq1 + dq2):
            length, rate = leg_length_and_rate(params, q2, dq2)
        else:
            length, rate = reference, 0.0
        errors[side], rates[side], lengths[side] = reference - length, rate, length
        references[side] = reference
        forces[side] = block[L_NORMAL_FORCE]
    blend = damping_blend = 0.0
    if params[P_TG_PRESENT] != 0.0:
        blend, damping_blend = guard_update(params, state, lengths, rates, forces, dt)
    common_error = 0.5 * (errors[0] + errors[1])
    common_rate = 0.5 * (rates[0] + rates[1])
    limit = 0.5 * params[P_SU_INTEGRAL_LIMIT]
    state[S_SU_TIME] += dt
    stiffness_difference = params[P_SU_STIFFNESS_DIFFERENCE]
    damping_difference = params[P_SU_DAMPING_DIFFERENCE]
    stiff = stiffness_difference * common_error
    if state[S_SU_TIME] <= params[P_HS_START_DELAY]:
        state[S_SU_INTEGRAL] = correction = clip(stiff, -limit, limit)
        sky_force = -damping_difference * common_rate
    elif airborne:
        correction = stiff
        sky_force = -damping_difference * common_rate
    else:
        gain = 0.5 * params[P_SU_INTEGRAL]
        state[S_SU_INTEGRAL] = clip(state[S_SU_INTEGRAL] + gain * common_error * dt, -limit, limit)
        stiff_damping = -damping_difference * common_rate
        sky_force = (1.0 - damping_blend) * sky_force + damping_blend * stiff_damping
        correction = (1.0 - blend) * state[S_SU_INTEGRAL] + blend * stiff
    hanging = params[P_HS_HANGING_FORCE] if airborne else 0.0
    reaction = 0.0
    if params[P_SU_COMPENSATE] != 0.0:
        total = 0.0
        for side in range(2):
            total += _reaction_along_leg(
                params, sensors[side, 0], sensors[side, 1], sensors[side, 6]
            )
        reaction = 0.5 * total
    for side in range(2):
        block = state[S_LEGS + side * LEG_WIDTH : S_LEGS + (side + 1) * LEG_WIDTH]
        differential = stiffness_difference * (errors[side] - common_error) - damping_difference * (
            rates[side] - common_rate
        )
        out[4 * side], out[4 * side + 1] = height_step(
            params,
            block,
            sensors[side],
            references[side],
            0.0,
            0.0,
            sky_force + correction + differential + hanging - reaction,
        )
        out[4 * side + 3] = references[side]
    out[8] = blend
