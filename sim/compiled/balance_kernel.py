"""The balance controller (``wbr_dyn.control.balance_controller``) as compiled functions.

The same equations in the same order as the Python classes they mirror, each named
after it: :class:`~wbr_dyn.estimation.ground_speed.GroundSpeed`,
:class:`~wbr_dyn.estimation.ground_resistance.GroundResistance`,
:class:`~wbr_dyn.control.curb_push.CurbPush`, the gain schedule and the carried CoM;
the Python modules' docs give the physics. Parameters are read from ``params`` and state
kept in ``state`` at the offsets of :mod:`.layout`. The push's refusal is its log code
(``curb_push.REFUSALS``: 1 torque, 2 lean, 3 friction, 0 none); where the Python code
compares (value, name) pairs, the names' alphabetical order breaks a tie here too.
"""

import math

import numpy as np

from .layout import (
    I_SCHEDULE,
    I_SCHEDULE_LAST,
    P_BLOCKED_INERTIA,
    P_BODY_COM,
    P_BODY_MASS,
    P_COM_X,
    P_COM_Z,
    P_GR_ROLLING_MASS,
    P_GR_TIME_CONSTANT,
    P_GRAVITY,
    P_GS_MAX_SLIP_TIME,
    P_GS_SLIP_SPEED,
    P_GS_TIME_CONSTANT,
    P_HALF_TRACK,
    P_IMU,
    P_MAX_LEAN,
    P_PITCH_GAINS,
    P_POSITION_ERROR_LIMIT,
    P_PUSH_BLOCKED_DAMPING,
    P_PUSH_BLOCKED_FREQUENCY,
    P_PUSH_DECAY_TIME,
    P_PUSH_ENABLED,
    P_PUSH_FRICTION_TORQUE,
    P_PUSH_GIVE_UP_TIME,
    P_PUSH_LAG_THRESHOLD,
    P_PUSH_MAX_LEAN,
    P_PUSH_MAX_TORQUE,
    P_PUSH_RATE,
    P_PUSH_SIN_LEAN,
    P_PUSH_SLIP_SPEED,
    P_PUSH_SLIP_TIME,
    P_PUSH_STOP_DECELERATION,
    P_PUSH_STOPPED_SPEED,
    P_PUSH_THRESHOLD,
    P_ROLL_GAIN,
    P_SCHEDULE_FIRST,
    P_SCHEDULE_STEP,
    P_SHANK,
    P_SPLIT_GAINS,
    P_THIGH,
    P_WHEEL_RADIUS,
    P_YAW_GAINS,
    S_CATCHING_UP,
    S_FOLLOWED,
    S_GR_FORCE,
    S_GR_LEAN_RATE,
    S_GR_SET,
    S_GR_SPEED,
    S_GR_TORQUE,
    S_GS_SET,
    S_GS_SLIP,
    S_GS_SLIP_TIME,
    S_GS_SLIPPING,
    S_GS_SPEED,
    S_HEADING_REFERENCE,
    S_LAST,
    S_POSITION_REFERENCE,
    S_PUSH_AT_LIMIT,
    S_PUSH_HOLDING,
    S_PUSH_PACE,
    S_PUSH_REFUSED,
    S_PUSH_ROLLING,
    S_PUSH_SLIPPING,
    S_PUSH_TORQUE,
    S_SLIP_DISTANCE,
    S_SPEED_COMMAND,
    S_SPEED_COMMAND_SET,
    S_X_ORIGIN,
    S_X_ORIGIN_SET,
)
from .numerics import clip, kernel, largest, remainder, smallest

TORQUE, LEAN, FRICTION = 1.0, 2.0, 3.0  # curb_push.REFUSALS
AT_LIMIT_SHARE = 0.9  # curb_push.AT_LIMIT_SHARE
RELEASE_SHARE = 0.05  # curb_push.RELEASE_SHARE


@kernel
def jacobian(params: np.ndarray, q1: float, q2: float) -> tuple[float, float, float, float]:
    """``PlanarLeg.jacobian``: (j11, j12, j21, j22) [m/rad] of eq. (3)."""
    thigh, shank = params[P_THIGH], params[P_SHANK]
    q12 = q1 + q2
    c12, s12 = shank * math.cos(q12), shank * math.sin(q12)
    return (thigh * math.cos(q1) + c12, c12, thigh * math.sin(q1) + s12, s12)


# -- ground speed ---------------------------------------------------------------------------
@kernel
def ground_speed_reset(state: np.ndarray) -> None:
    """``GroundSpeed.reset``."""
    state[S_GS_SET : S_GS_SLIP + 1] = 0.0  # the block, in the layout's order


@kernel
def ground_speed_step(
    params: np.ndarray, state: np.ndarray, odometry_speed: float, acceleration: float, dt: float
) -> float:
    """``GroundSpeed.step``: the estimate v_hat [m/s]."""
    if state[S_GS_SET] == 0.0:
        state[S_GS_SET], state[S_GS_SPEED], state[S_GS_SLIP] = 1.0, odometry_speed, 0.0
        return odometry_speed
    speed = state[S_GS_SPEED]
    speed += acceleration * dt
    slip = odometry_speed - speed
    magnitude = abs(slip)
    if state[S_GS_SLIPPING] != 0.0:
        state[S_GS_SLIP_TIME] += dt
        slipping = magnitude > 0.5 * params[P_GS_SLIP_SPEED]
        if state[S_GS_SLIP_TIME] >= params[P_GS_MAX_SLIP_TIME]:
            slipping, speed = False, odometry_speed
    else:
        slipping = magnitude > params[P_GS_SLIP_SPEED]
        state[S_GS_SLIP_TIME] = 0.0
    if not slipping:
        speed += smallest(dt / params[P_GS_TIME_CONSTANT], 1.0) * (odometry_speed - speed)
    state[S_GS_SLIPPING] = 1.0 if slipping else 0.0
    state[S_GS_SPEED], state[S_GS_SLIP] = speed, slip
    return speed


# -- ground resistance ----------------------------------------------------------------------
@kernel
def resistance_reset(state: np.ndarray) -> None:
    """``GroundResistance.reset``."""
    state[S_GR_SET : S_GR_TORQUE + 1] = 0.0


@kernel
def resistance_step(
    params: np.ndarray,
    state: np.ndarray,
    torque: float,
    speed: float,
    lean_rate: float,
    coupling: float,
    dt: float,
) -> float:
    """``GroundResistance.step``: r D_hat [N m]."""
    if state[S_GR_SET] == 0.0:
        state[S_GR_SET], state[S_GR_FORCE], state[S_GR_SPEED], state[S_GR_LEAN_RATE] = (
            1.0,
            0.0,
            speed,
            lean_rate,
        )
        return state[S_GR_TORQUE]
    radius = params[P_WHEEL_RADIUS]
    force = torque / radius
    time_constant = params[P_GR_TIME_CONSTANT]
    alpha = dt / (time_constant + dt)
    state[S_GR_FORCE] += alpha * (force - state[S_GR_FORCE])
    state[S_GR_SPEED] += alpha * (speed - state[S_GR_SPEED])
    state[S_GR_LEAN_RATE] += alpha * (lean_rate - state[S_GR_LEAN_RATE])
    resistance = (
        state[S_GR_FORCE]
        - params[P_GR_ROLLING_MASS] * (speed - state[S_GR_SPEED]) / time_constant
        - coupling * (lean_rate - state[S_GR_LEAN_RATE]) / time_constant
    )
    state[S_GR_TORQUE] = radius * resistance
    return state[S_GR_TORQUE]


# -- the push -------------------------------------------------------------------------------
@kernel
def _rank(code: float) -> float:
    """A refusal's place in its name's alphabetical order (friction, lean, torque)."""
    return 3.0 - code


@kernel
def _before(a: float, code_a: float, b: float, code_b: float) -> bool:
    """(a, name_a) < (b, name_b), as Python compares the pairs."""
    if a != b:
        return a < b
    return _rank(code_a) < _rank(code_b)


@kernel
def push_reset(state: np.ndarray) -> None:
    """``CurbPush.reset``."""
    state[S_PUSH_TORQUE : S_PUSH_SLIPPING + 1] = 0.0


@kernel
def _applied_limit(params: np.ndarray) -> tuple[float, float]:
    """``CurbPush.applied_limit``: ([N m], its refusal code)."""
    value, code = params[P_PUSH_MAX_TORQUE], TORQUE
    if _before(params[P_PUSH_FRICTION_TORQUE], FRICTION, value, code):
        value, code = params[P_PUSH_FRICTION_TORQUE], FRICTION
    return value, code


@kernel
def _limit(params: np.ndarray, gravity_torque: float) -> tuple[float, float]:
    """``CurbPush.limit``: the clamp [N m] and its refusal code."""
    value, code = params[P_PUSH_MAX_TORQUE], TORQUE
    lean = gravity_torque * params[P_PUSH_SIN_LEAN]
    if _before(lean, LEAN, value, code):
        value, code = lean, LEAN
    if _before(params[P_PUSH_FRICTION_TORQUE], FRICTION, value, code):
        value, code = params[P_PUSH_FRICTION_TORQUE], FRICTION
    return value, code


@kernel
def push_held(
    params: np.ndarray, state: np.ndarray, error: float, speed: float, direction: float
) -> bool:
    """``CurbPush.held``."""
    behind = -direction * error
    stopped = params[P_PUSH_STOPPED_SPEED]
    state[S_PUSH_ROLLING] = 1.0 if abs(speed) > stopped else 0.0
    if params[P_PUSH_ENABLED] == 0.0 or direction == 0.0 or state[S_PUSH_REFUSED] != 0.0:
        holding = False
    elif state[S_PUSH_HOLDING] != 0.0:
        holding = behind > 0.5 * params[P_PUSH_THRESHOLD] and direction * speed > -stopped
    else:
        holding = behind > params[P_PUSH_THRESHOLD] and direction * speed < stopped
    state[S_PUSH_HOLDING] = 1.0 if holding else 0.0
    return holding


@kernel
def push_off_pace(
    params: np.ndarray, state: np.ndarray, error: float, speed: float, command: float
) -> None:
    """``CurbPush.off_pace``."""
    away = error * (speed - command) > 0.0
    off = (
        params[P_PUSH_ENABLED] != 0.0
        and state[S_PUSH_REFUSED] == 0.0
        and abs(error) > params[P_PUSH_LAG_THRESHOLD]
        and away
    )
    state[S_PUSH_PACE] = (-1.0 if error > 0.0 else 1.0) if off else 0.0


@kernel
def push_blocked(params: np.ndarray, state: np.ndarray) -> bool:
    """``CurbPush.blocked``."""
    return state[S_PUSH_HOLDING] != 0.0 or (
        state[S_PUSH_REFUSED] != 0.0
        and state[S_PUSH_ROLLING] == 0.0
        and abs(state[S_PUSH_TORQUE]) > RELEASE_SHARE * params[P_PUSH_RATE]
    )


@kernel
def push_slipped(
    params: np.ndarray, state: np.ndarray, speed_error: float, direction: float, dt: float
) -> None:
    """``CurbPush.slipped``."""
    slip = direction * speed_error > params[P_PUSH_SLIP_SPEED]
    if state[S_PUSH_REFUSED] != 0.0 or state[S_PUSH_TORQUE] == 0.0 or not slip:
        state[S_PUSH_SLIPPING] = 0.0
        return
    state[S_PUSH_SLIPPING] += dt
    if state[S_PUSH_SLIPPING] < params[P_PUSH_SLIP_TIME]:
        return
    state[S_PUSH_REFUSED] = FRICTION


@kernel
def push_step(
    params: np.ndarray,
    state: np.ndarray,
    held: bool,
    direction: float,
    gravity_torque: float,
    applied_torque: float,
    lean: float,
    resistance: float,
    dt: float,
) -> tuple[float, float]:
    """``CurbPush.step``: (tau_p [N m], theta_p [rad])."""
    if state[S_PUSH_REFUSED] != 0.0 and direction == 0.0:
        state[S_PUSH_REFUSED] = 0.0
    applied_clamp, applied_code = _applied_limit(params)
    torque_share = abs(applied_torque) / applied_clamp if applied_clamp > 0.0 else math.inf
    lean_share = abs(lean) / params[P_PUSH_MAX_LEAN]
    room = torque_share < 1.0 and lean_share < 1.0
    clamp, code = _limit(params, gravity_torque)
    if abs(resistance) >= AT_LIMIT_SHARE * clamp:
        resistance = 0.0
    refused = state[S_PUSH_REFUSED] != 0.0
    rate, decay = params[P_PUSH_RATE], params[P_PUSH_DECAY_TIME]
    if held and not refused:
        if room:
            state[S_PUSH_TORQUE] += direction * rate * dt
    elif state[S_PUSH_PACE] != 0.0 and not refused:
        pace = state[S_PUSH_PACE]
        target = pace * largest(pace * resistance, 0.0)
        torque = state[S_PUSH_TORQUE]
        if pace * (target - torque) > 0.0:
            state[S_PUSH_TORQUE] = torque + pace * smallest(pace * (target - torque), rate * dt)
        else:
            state[S_PUSH_TORQUE] = target + (torque - target) * largest(1.0 - dt / decay, 0.0)
    else:
        torque = state[S_PUSH_TORQUE]
        floor = 0.0
        if not refused and torque != 0.0:
            sign = 1.0 if torque > 0.0 else -1.0
            floor = sign * smallest(largest(sign * resistance, 0.0), sign * torque)
        state[S_PUSH_TORQUE] = floor + (torque - floor) * largest(1.0 - dt / decay, 0.0)
    if abs(state[S_PUSH_TORQUE]) >= clamp:
        state[S_PUSH_TORQUE] = math.copysign(clamp, state[S_PUSH_TORQUE])
    # the nearest limit, as a share of it: max of three (share, name) pairs, the first kept
    share = abs(state[S_PUSH_TORQUE]) / clamp if clamp > 0.0 else math.inf
    if _before(share, code, torque_share, applied_code):
        share, code = torque_share, applied_code
    if _before(share, code, lean_share, LEAN):
        share, code = lean_share, LEAN
    if held and share >= AT_LIMIT_SHARE:
        state[S_PUSH_AT_LIMIT] += dt
        if state[S_PUSH_AT_LIMIT] >= params[P_PUSH_GIVE_UP_TIME] and state[S_PUSH_REFUSED] == 0.0:
            state[S_PUSH_REFUSED] = code
    else:
        state[S_PUSH_AT_LIMIT] = 0.0
    torque = state[S_PUSH_TORQUE]
    return torque, math.asin(largest(smallest(torque / gravity_torque, 1.0), -1.0))


# -- the balance ----------------------------------------------------------------------------
@kernel
def balance_reset(state: np.ndarray, keep_speed: bool) -> None:
    """``BalanceController.reset``."""
    state[S_LAST : S_LAST + 15] = 0.0
    state[S_X_ORIGIN_SET : S_SLIP_DISTANCE + 1] = 0.0
    push_reset(state)
    resistance_reset(state)
    if not keep_speed:
        ground_speed_reset(state)


@kernel
def _ground_speed(
    params: np.ndarray,
    state: np.ndarray,
    odometry_speed: float,
    axle_x: float,
    axle_z: float,
    axle_vx: float,
    axle_vz: float,
    pitch: float,
    pitch_rate: float,
    rotation: np.ndarray,
    specific_force: np.ndarray,
    dt: float,
) -> float:
    """``BalanceController._ground_speed``: the axle's forward speed [m/s]."""
    d_x, d_z = axle_x - params[P_IMU], axle_z - params[P_IMU + 1]
    cos_pitch, sin_pitch = math.cos(pitch), math.sin(pitch)
    relative = cos_pitch * (axle_vx + pitch_rate * d_z) + sin_pitch * (axle_vz - pitch_rate * d_x)
    r00, r01, r02, r10, r11, r12 = (
        rotation[0],
        rotation[1],
        rotation[2],
        rotation[3],
        rotation[4],
        rotation[5],
    )
    f_x, f_y, f_z = specific_force[0], specific_force[1], specific_force[2]
    heading = math.hypot(r00, r10)
    forward = (
        r00 * (r00 * f_x + r01 * f_y + r02 * f_z) + r10 * (r10 * f_x + r11 * f_y + r12 * f_z)
    ) / heading
    estimate = ground_speed_step(params, state, odometry_speed - relative, forward, dt)
    if state[S_GS_SLIPPING] == 0.0:
        return odometry_speed
    return estimate + relative


@kernel
def _followed(state: np.ndarray, command: float, waiting: bool, change: float) -> float:
    """``BalanceController._followed``: the speed command the LQR follows [m/s]."""
    followed = state[S_FOLLOWED]
    if waiting or state[S_CATCHING_UP] != 0.0:
        target = 0.0 if waiting else command
        followed += clip(target - followed, -change, change)
        state[S_CATCHING_UP] = 1.0 if (waiting or followed != command) else 0.0
    else:
        followed = command
    state[S_FOLLOWED] = followed
    return followed


@kernel
def balance_step(
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    legs: np.ndarray,
    rotation: np.ndarray,
    gyro: np.ndarray,
    specific_force: np.ndarray,
    speed_command: float,
    yaw_rate_command: float,
    dt: float,
) -> None:
    """``BalanceController.step``; its output in ``state[S_LAST:]`` (:mod:`.layout`).

    ``legs``: per leg (q1, q2, dq1, dq2, wheel angle, wheel rate), the paper's convention.
    """
    r00, r10, r20, r21, r22 = rotation[0], rotation[3], rotation[6], rotation[7], rotation[8]
    pitch = math.atan2(-r20, r22)
    roll = math.atan2(r21, r22)
    heading = math.atan2(r10, r00)
    gyro_x, gyro_y, gyro_z = gyro[0], gyro[1], gyro[2]
    pitch_rate = gyro_y
    yaw_rate = r20 * gyro_x + r21 * gyro_y + r22 * gyro_z
    left_q1, left_q2, left_dq1, left_dq2, left_wheel, left_spin = (
        legs[0],
        legs[1],
        legs[2],
        legs[3],
        legs[4],
        legs[5],
    )
    right_q1, right_q2, right_dq1, right_dq2, right_wheel, right_spin = (
        legs[6],
        legs[7],
        legs[8],
        legs[9],
        legs[10],
        legs[11],
    )
    if not math.isfinite(
        pitch
        + roll
        + heading
        + yaw_rate
        + left_q1
        + right_q1
        + left_q2
        + right_q2
        + left_dq1
        + right_dq1
        + left_dq2
        + right_dq2
        + left_wheel
        + right_wheel
        + left_spin
        + right_spin
    ):
        return  # a bad sample: hold the last output
    a11, a12, a21, a22 = jacobian(params, left_q1, left_q2)
    b11, b12, b21, b22 = jacobian(params, right_q1, right_q2)
    axle_x = 0.5 * (a21 + b21)
    axle_z = -0.5 * (a11 + b11)
    axle_vx = 0.5 * (a11 * left_dq1 + a12 * left_dq2 + b11 * right_dq1 + b12 * right_dq2)
    axle_vz = 0.5 * (a21 * left_dq1 + a22 * left_dq2 + b21 * right_dq1 + b22 * right_dq2)
    wheel_angle = 0.5 * (
        left_wheel + right_wheel + 2.0 * pitch - left_q1 - left_q2 - right_q1 - right_q2
    )
    wheel_rate = 0.5 * (
        left_spin + right_spin + 2.0 * pitch_rate - left_dq1 - left_dq2 - right_dq1 - right_dq2
    )
    leg_length = math.hypot(axle_x, axle_z)
    # the gain schedule at the leg length (GainSchedule.at)
    u = (leg_length - params[P_SCHEDULE_FIRST]) / params[P_SCHEDULE_STEP]
    index = min(max(int(u), 0), indices[I_SCHEDULE_LAST])
    f = clip(u - index, 0.0, 1.0)
    row = indices[I_SCHEDULE] + 7 * index
    a = params[row : row + 7]
    b = params[row + 7 : row + 14]
    k_x = a[0] + f * (b[0] - a[0])
    k_lean = a[1] + f * (b[1] - a[1])
    k_speed = a[2] + f * (b[2] - a[2])
    k_rate = a[3] + f * (b[3] - a[3])
    lean_per_acceleration = a[4] + f * (b[4] - a[4])
    torque_per_acceleration = a[5] + f * (b[5] - a[5])
    gravity_torque = a[6] + f * (b[6] - a[6])
    # the carried CoM (CarriedCom.from_jacobians)
    x = params[P_COM_X : P_COM_X + 9]
    z = params[P_COM_Z : P_COM_Z + 9]
    left12, right12 = left_dq1 + left_dq2, right_dq1 + right_dq2
    da11, da12 = -(a21 * left_dq1 + a22 * left_dq2), -a22 * left12
    da21, da22 = a11 * left_dq1 + a12 * left_dq2, a12 * left12
    db11, db12 = -(b21 * right_dq1 + b22 * right_dq2), -b22 * right12
    db21, db22 = b11 * right_dq1 + b12 * right_dq2, b12 * right12
    com_x = (
        x[0]
        + x[1] * a11
        + x[2] * a12
        + x[3] * a21
        + x[4] * a22
        + x[5] * b11
        + x[6] * b12
        + x[7] * b21
        + x[8] * b22
    )
    com_z = (
        z[0]
        + z[1] * a11
        + z[2] * a12
        + z[3] * a21
        + z[4] * a22
        + z[5] * b11
        + z[6] * b12
        + z[7] * b21
        + z[8] * b22
    )
    com_vx = (
        x[1] * da11
        + x[2] * da12
        + x[3] * da21
        + x[4] * da22
        + x[5] * db11
        + x[6] * db12
        + x[7] * db21
        + x[8] * db22
    )
    com_vz = (
        z[1] * da11
        + z[2] * da12
        + z[3] * da21
        + z[4] * da22
        + z[5] * db11
        + z[6] * db12
        + z[7] * db21
        + z[8] * db22
    )
    d_x, d_z = com_x - axle_x, com_z - axle_z
    lean = pitch + math.atan2(d_x, d_z)
    lean_rate = pitch_rate + ((com_vx - axle_vx) * d_z - d_x * (com_vz - axle_vz)) / (
        d_x * d_x + d_z * d_z
    )
    radius = params[P_WHEEL_RADIUS]
    odometry_speed = radius * wheel_rate
    speed = _ground_speed(
        params,
        state,
        odometry_speed,
        axle_x,
        axle_z,
        axle_vx,
        axle_vz,
        pitch,
        pitch_rate,
        rotation,
        specific_force,
        dt,
    )
    state[S_SLIP_DISTANCE] += (odometry_speed - speed) * dt
    position = radius * wheel_angle - state[S_SLIP_DISTANCE]
    if state[S_X_ORIGIN_SET] == 0.0:
        state[S_X_ORIGIN_SET], state[S_X_ORIGIN] = 1.0, position
        state[S_HEADING_REFERENCE] = heading
    command = speed_command
    direction = float((command > 0.0) - (command < 0.0))
    origin = state[S_X_ORIGIN]
    error = position - origin - state[S_POSITION_REFERENCE]
    held = push_held(params, state, error, speed, direction)
    push_off_pace(params, state, error, speed, command)
    push_slipped(params, state, state[S_GS_SLIP], direction, dt)
    waiting = held or state[S_PUSH_REFUSED] != 0.0
    followed = _followed(state, command, waiting, params[P_PUSH_STOP_DECELERATION] * dt)
    if not held:
        state[S_POSITION_REFERENCE] += followed * dt
    error = position - origin - state[S_POSITION_REFERENCE]
    limit = params[P_POSITION_ERROR_LIMIT]
    error = clip(error, -limit, limit)
    if state[S_PUSH_REFUSED] != 0.0:
        error *= largest(1.0 - dt / params[P_PUSH_DECAY_TIME], 0.0)
    state[S_POSITION_REFERENCE] = position - origin - error
    acceleration = (
        0.0 if state[S_SPEED_COMMAND_SET] == 0.0 else (followed - state[S_SPEED_COMMAND]) / dt
    )
    state[S_SPEED_COMMAND_SET], state[S_SPEED_COMMAND] = 1.0, followed
    lean_reference = lean_per_acceleration * acceleration
    max_lean = params[P_MAX_LEAN]
    if abs(lean_reference) > max_lean:
        acceleration *= max_lean / abs(lean_reference)
        lean_reference = math.copysign(max_lean, lean_reference)
    applied_torque = 0.0 + state[S_LAST + 2] + state[S_LAST + 3]
    needed = resistance_step(
        params, state, applied_torque, speed, lean_rate, gravity_torque / params[P_GRAVITY], dt
    )
    push_torque, push_lean = push_step(
        params, state, held, direction, gravity_torque, applied_torque, lean, needed, dt
    )
    lean_reference += push_lean
    total = (
        push_torque
        + torque_per_acceleration * acceleration
        - (
            k_x * error
            + k_lean * (lean - lean_reference)
            + k_speed * (speed - followed)
            + k_rate * lean_rate
        )
    )
    if push_blocked(params, state):
        inertia = params[P_BLOCKED_INERTIA]
        frequency = params[P_PUSH_BLOCKED_FREQUENCY]
        stiffness = gravity_torque + inertia * frequency * frequency
        damping = 2.0 * params[P_PUSH_BLOCKED_DAMPING] * inertia * frequency
        total = push_torque + stiffness * (lean - push_lean) + damping * lean_rate
    state[S_HEADING_REFERENCE] += yaw_rate_command * dt
    heading_error = remainder(state[S_HEADING_REFERENCE] - heading, math.tau)
    yaw = params[P_YAW_GAINS] * heading_error + params[P_YAW_GAINS + 1] * (
        yaw_rate_command - yaw_rate
    )
    c_x, c_z = params[P_BODY_COM], params[P_BODY_COM + 1]
    feedforward = (
        -0.5
        * params[P_BODY_MASS]
        * params[P_GRAVITY]
        * (math.cos(pitch) * c_x + math.sin(pitch) * c_z)
    )
    common = feedforward - params[P_PITCH_GAINS] * pitch - params[P_PITCH_GAINS + 1] * pitch_rate
    split = left_q1 - right_q1
    split_rate = left_dq1 - right_dq1
    differential = -params[P_SPLIT_GAINS] * split - params[P_SPLIT_GAINS + 1] * split_rate
    offset = params[P_ROLL_GAIN] * params[P_HALF_TRACK] * math.sin(roll)
    last = state[S_LAST : S_LAST + 15]
    last[0], last[1] = common + differential, common - differential
    last[2], last[3] = 0.5 * total - 0.5 * yaw, 0.5 * total + 0.5 * yaw
    last[4], last[5] = -offset, offset
    last[6], last[7], last[8], last[9] = lean, pitch, speed, lean_rate
    last[10], last[11], last[12] = push_torque, needed, state[S_PUSH_REFUSED]
    last[13], last[14] = position, followed
