"""The target stabilizer (``wbr_dyn.control.target_stabilizer``) as compiled functions.

The legs follow a head target, Delta L, set from the wheels' path velocity
(:class:`~wbr_dyn.estimation.wheel_path_velocity.WheelPathVelocity`): through the
designed causal filter (intent ``follow``) or a leaky hold (intent ``hold``), under the
travel guard and the impact rule, on top of the paper's channel without its admittance
(:func:`.height_kernel.paper_step`). The same equations in the same order as the Python
classes, each named after it; their modules' docs give the physics.
"""

import math

import numpy as np

from .height_kernel import paper_step, relative_vertical_velocity
from .layout import (
    I_HISTORY,
    I_TAP_COUNT,
    I_TAPS,
    L_NORMAL_FORCE,
    LEG_WIDTH,
    P_TA_CALIBRATION_START,
    P_TA_FOLLOW,
    P_TA_HIGHEST,
    P_TA_HOLD_TIME,
    P_TA_IMPACT_FORCE,
    P_TA_IMPACT_TIME,
    P_TA_LOWEST,
    P_TA_RETURN_TIME,
    P_TA_START_DELAY,
    P_WP_GRAVITY,
    P_WP_TIME_CONSTANT,
    S_LEGS,
    S_STANDING,
    S_TA_ADJUSTMENT,
    S_TA_INDEX,
    S_TA_OUTPUT,
    S_TA_SHARE,
    S_TA_SINCE_IMPACT,
    S_TA_STARTED,
    S_TA_TIME,
    S_WP_BIAS,
    S_WP_CLOCK,
    S_WP_HIGH,
    S_WP_INTEGRAL,
    S_WP_LOW,
    S_WP_PREVIOUS,
    S_WP_SUMS,
    S_WP_VELOCITY,
)
from .numerics import clip, kernel
from .suspension_kernel import guard_update, leg_length_and_rate


@kernel
def target_reset(state: np.ndarray) -> None:
    """``TargetStabilizer.reset`` but its baseline's and guard's."""
    state[S_TA_TIME : S_WP_BIAS + 1] = 0.0
    state[S_TA_SHARE] = 1.0
    state[S_TA_SINCE_IMPACT] = math.inf


@kernel
def _restart(state: np.ndarray) -> None:
    """``WheelPathVelocity.restart``."""
    state[S_WP_HIGH : S_WP_VELOCITY + 1] = 0.0


@kernel
def _legs_finite(sensors: np.ndarray) -> bool:
    """Both legs' angles and rates finite (``wheel_path_velocity._sum``)."""
    for side in range(2):
        if not math.isfinite(
            sensors[side, 0] + sensors[side, 1] + sensors[side, 2] + sensors[side, 3]
        ):
            return False
    return True


@kernel
def _calibrate(
    params: np.ndarray,
    state: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    dt: float,
) -> None:
    """``WheelPathVelocity.calibrate``: the accelerometer's bias, a least-squares slope."""
    if not (math.isfinite(specific) and _legs_finite(sensors)):
        return
    relative = relative_vertical_velocity(params, sensors, body_x_axis_z, body_z_axis_z)
    state[S_WP_INTEGRAL] += (specific - params[P_WP_GRAVITY]) * dt
    state[S_WP_CLOCK] += dt
    y, t = state[S_WP_INTEGRAL] - relative, state[S_WP_CLOCK]
    sums = state[S_WP_SUMS : S_WP_SUMS + 5]
    sums[0] += 1.0
    sums[1] += t
    sums[2] += t * t
    sums[3] += y
    sums[4] += t * y
    count, s_t, s_tt, s_y, s_ty = sums[0], sums[1], sums[2], sums[3], sums[4]
    spread = count * s_tt - s_t * s_t
    if count > 2 and spread > 0.0:
        state[S_WP_BIAS] = (count * s_ty - s_t * s_y) / spread


@kernel
def _wheels_update(
    params: np.ndarray,
    state: np.ndarray,
    sensors: np.ndarray,
    specific: float,
    body_x_axis_z: float,
    body_z_axis_z: float,
    airborne: bool,
    dt: float,
) -> float:
    """``WheelPathVelocity.update``: V_hat [m/s]."""
    tau = params[P_WP_TIME_CONSTANT]
    if math.isfinite(specific):
        leak = 0.0 if airborne else state[S_WP_HIGH] / tau
        state[S_WP_HIGH] += dt * ((specific - params[P_WP_GRAVITY] - state[S_WP_BIAS]) - leak)
    if _legs_finite(sensors):
        relative = relative_vertical_velocity(params, sensors, body_x_axis_z, body_z_axis_z)
        state[S_WP_LOW] += dt / tau * (relative - state[S_WP_LOW])
        first = state[S_WP_HIGH] + state[S_WP_LOW] - relative
        state[S_WP_VELOCITY] += (first - state[S_WP_PREVIOUS]) - dt / tau * state[S_WP_VELOCITY]
        state[S_WP_PREVIOUS] = first
    return state[S_WP_VELOCITY]


@kernel
def _guarded(params: np.ndarray, state: np.ndarray, sensors: np.ndarray, dt: float) -> float:
    """``TargetStabilizer._guarded``: beta from the finite legs' lengths and rates."""
    count = 0
    lengths, rates = np.empty(2), np.empty(2)
    for side in range(2):
        q2, dq2 = sensors[side, 1], sensors[side, 3]
        if math.isfinite(q2 + dq2):
            lengths[count], rates[count] = leg_length_and_rate(params, q2, dq2)
            count += 1
    return guard_update(params, state, lengths[:count], rates[:count], np.empty(0), dt)[0]


@kernel
def _followed(
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    velocity: float,
    blend: float,
    on_ground: bool,
    nominal: float,
    dt: float,
) -> float:
    """``TargetStabilizer._followed``: kappa (G V_hat) [m] inside the margins."""
    rate = dt / params[P_TA_RETURN_TIME]
    share = state[S_TA_SHARE]
    state[S_TA_SHARE] = (
        share * (1.0 - blend * rate) if blend > 0.0 else share + (1.0 - share) * rate
    )
    if on_ground:
        count = indices[I_TAP_COUNT]
        history = state[indices[I_HISTORY] : indices[I_HISTORY] + 2 * count]
        index = (int(state[S_TA_INDEX]) + 1) % count
        state[S_TA_INDEX] = index
        history[index] = history[index + count] = velocity
        taps = params[indices[I_TAPS] : indices[I_TAPS] + count]
        state[S_TA_OUTPUT] = np.dot(taps, history[index + 1 : index + 1 + count])
    target = state[S_TA_SHARE] * state[S_TA_OUTPUT]
    return clip(target, params[P_TA_LOWEST] - nominal, params[P_TA_HIGHEST] - nominal)


@kernel
def target_step(
    params: np.ndarray,
    indices: np.ndarray,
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
) -> int:
    """``TargetStabilizer.step``: 0, or 1 if the command is not finite (``paper_step``'s)."""
    state[S_TA_TIME] += dt
    previous = state[S_TA_ADJUSTMENT]
    standing = state[S_STANDING] != 0.0
    if state[S_TA_TIME] <= params[P_TA_START_DELAY] or (standing and state[S_TA_STARTED] == 0.0):
        if state[S_TA_TIME] > params[P_TA_CALIBRATION_START]:
            _calibrate(params, state, sensors, specific, body_x_axis_z, body_z_axis_z, dt)
    else:
        state[S_TA_STARTED] = 1.0
        velocity = _wheels_update(
            params, state, sensors, specific, body_x_axis_z, body_z_axis_z, airborne, dt
        )
        state[S_TA_SINCE_IMPACT] += dt
        blend = _guarded(params, state, sensors, dt)
        on_ground = not airborne and math.isfinite(nominal)
        return_time = params[P_TA_RETURN_TIME]
        if state[S_TA_SINCE_IMPACT] <= params[P_TA_IMPACT_TIME]:
            _restart(state)
            count = indices[I_TAP_COUNT]
            state[indices[I_HISTORY] : indices[I_HISTORY] + 2 * count] = 0.0
            state[S_TA_OUTPUT] = 0.0
            state[S_TA_ADJUSTMENT] = previous * (1.0 - dt / return_time)
        elif params[P_TA_FOLLOW] != 0.0:
            state[S_TA_ADJUSTMENT] = _followed(
                params, indices, state, velocity, blend, on_ground, nominal, dt
            )
        elif blend > 0.0:
            state[S_TA_ADJUSTMENT] = previous * (1.0 - blend * dt / return_time)
        elif on_ground:
            target = previous - dt * (velocity + previous / params[P_TA_HOLD_TIME])
            state[S_TA_ADJUSTMENT] = clip(
                target, params[P_TA_LOWEST] - nominal, params[P_TA_HIGHEST] - nominal
            )
    adjustment = state[S_TA_ADJUSTMENT]
    rate = (adjustment - previous) / dt
    code = paper_step(
        params,
        state,
        sensors,
        specific,
        body_x_axis_z,
        body_z_axis_z,
        nominal + adjustment,
        0.0 + rate,
        offsets,
        airborne,
        dt,
        out,
    )
    if code:
        return code
    threshold = params[P_TA_IMPACT_FORCE]
    if threshold > 0.0:
        for side in range(2):
            force = state[S_LEGS + side * LEG_WIDTH + L_NORMAL_FORCE]
            if math.isfinite(force) and force > threshold:
                state[S_TA_SINCE_IMPACT] = 0.0
    return 0
