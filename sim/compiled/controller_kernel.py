"""DIABLO's whole controller, balance plus the paper's height channel, in one compiled step.

``controller_step`` is ``DiabloController.step`` with the ``paper`` height channel
(the baseline and the paper's admittance): the observation's sensors in, the joint
torques the robot's motors give and the log of ``LOG_CHANNELS`` out, by the same
equations in the same order as the Python classes (``diablo_controller``,
``head_stabilizer``, ``airborne``, ``actuators``), whose modules' docs give the physics.
One call per control period: the balance (:mod:`.balance_kernel`), the airborne mode,
the height channel (:mod:`.height_kernel`) and the motors' torque-speed limits.
"""

import math

import numpy as np

from .balance_kernel import balance_reset, balance_step
from .height_kernel import admittance_reset, leg_reset, paper_step
from .layout import (
    I_COUPLED,
    I_COUPLINGS,
    I_JOINTS,
    I_LEFT,
    I_MOTORS,
    I_RIGHT,
    L_FE_CONTACT,
    L_FE_SUPPORT,
    L_FORCE_ON_GROUND,
    L_NORMAL_FORCE,
    LEG_WIDTH,
    P_AIR_ENABLED,
    P_AIR_LIFT_OFF_TIME,
    P_AIR_WHEEL_DAMPING,
    P_CHANNEL,
    P_LEG_SIGNS,
    P_SHANK,
    P_SPLIT_GAINS,
    P_THIGH,
    S_AIRBORNE,
    S_HS_SINCE_TOUCHDOWN,
    S_LAST,
    S_LEGS,
    S_OFF_TIME,
    S_STANDING,
)
from .numerics import kernel, largest, rotation_from_quaternion, smallest
from .sensors_kernel import sensors_read
from .suspension_kernel import suspension_reset, suspension_step
from .target_kernel import target_reset, target_step

BAD_COMMAND = 1  # controller_step's code for a leg length command that is not finite


@kernel
def controller_reset(state: np.ndarray) -> None:
    """``DiabloController.reset``: the balance, the height channel and the airborne mode."""
    state[:] = 0.0  # the target's history, past S_WIDTH, too
    balance_reset(state, False)
    for side in range(2):
        leg_reset(state[S_LEGS + side * LEG_WIDTH : S_LEGS + (side + 1) * LEG_WIDTH])
    admittance_reset(state)
    suspension_reset(state)
    target_reset(state)
    state[S_HS_SINCE_TOUCHDOWN] = math.inf
    state[S_STANDING] = 1.0


@kernel
def _within(params: np.ndarray, motor: int, torque: float, omega: float) -> float:
    """``actuators._within``: ``torque`` [N m] within motor ``motor``'s torque-speed bounds."""
    peak, cap, inverse = params[motor], params[motor + 1], params[motor + 2]
    ratio = omega * inverse
    high = smallest(smallest(largest(peak * (1.0 - ratio), 0.0), peak), cap)
    low = largest(largest(smallest(-peak * (1.0 + ratio), 0.0), -peak), -cap)
    return low if torque < low else high if torque > high else torque


@kernel
def motors_clip(
    params: np.ndarray, indices: np.ndarray, torques: np.ndarray, speeds: np.ndarray
) -> None:
    """``ActuatorModel.clip`` in place: the serial torques [N m] the motors give."""
    n = indices[I_JOINTS]
    motors = indices[I_MOTORS]  # (peak, cap, 1 / no-load speed) per motor, then the safe bounds
    safe = True
    for j in range(n):
        if not (
            abs(torques[j]) <= params[motors + 3 * n + j]
            and abs(speeds[j]) <= params[motors + 4 * n + j]
        ):
            safe = False
            break
    if safe:
        return
    speed = speeds.copy()
    couplings, coupled = indices[I_COUPLINGS], indices[I_COUPLED]
    for leg in range(coupled):
        knee, wheel = int(params[couplings + 3 * leg]), int(params[couplings + 3 * leg + 1])
        speed[wheel] += params[couplings + 3 * leg + 2] * speeds[knee]
    asked = torques.copy()
    for j in range(n):
        torques[j] = _within(params, motors + 3 * j, asked[j], speed[j])
    for leg in range(coupled):
        knee, wheel = int(params[couplings + 3 * leg]), int(params[couplings + 3 * leg + 1])
        coupling = params[couplings + 3 * leg + 2]
        motor = asked[knee] - coupling * torques[wheel]
        torques[knee] = _within(params, motors + 3 * knee, motor, speed[knee])
        torques[knee] = torques[knee] + coupling * torques[wheel]


@kernel
def _airborne_update(
    params: np.ndarray, state: np.ndarray, left: bool, right: bool, dt: float
) -> bool:
    """``AirborneMonitor.update``: True at a touchdown."""
    if params[P_AIR_ENABLED] == 0.0:
        return False
    if state[S_AIRBORNE] == 0.0:
        if left or right:
            state[S_OFF_TIME] = 0.0
            return False
        state[S_OFF_TIME] += dt
        if state[S_OFF_TIME] < params[P_AIR_LIFT_OFF_TIME] - 1e-12:
            return False
        state[S_AIRBORNE], state[S_OFF_TIME] = 1.0, 0.0
        return False
    if left or right:
        state[S_AIRBORNE] = 0.0
        return True
    return False


@kernel
def controller_step(
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    observation: np.ndarray,
    dt: float,
    torques: np.ndarray,
    log: np.ndarray,
) -> int:
    """One control period of ``dt`` [s]: ``torques`` (model order and signs) and ``log``.

    ``observation``: the joint positions, velocities and torques (n each), the IMU's
    orientation (x, y, z, w), gyro and accelerometer, then the speed [m/s], yaw rate
    [rad/s] and leg length [m] commands. Returns 0, or :data:`BAD_COMMAND`.
    """
    n = indices[I_JOINTS]
    positions = observation[0:n]
    velocities = observation[n : 2 * n]
    measured = observation[2 * n : 3 * n]
    x, y = observation[3 * n], observation[3 * n + 1]
    z, w = observation[3 * n + 2], observation[3 * n + 3]
    gyro = observation[3 * n + 4 : 3 * n + 7]
    accelerometer = observation[3 * n + 7 : 3 * n + 10]
    speed_command = observation[3 * n + 10]
    yaw_rate_command = observation[3 * n + 11]
    nominal = observation[3 * n + 12]
    # each leg's sensors in the paper's convention: q1, q2, dq1, dq2, torques, wheel's
    sensors = np.empty((2, 7))
    legs = np.empty(12)
    wheel_velocities = np.empty(2)
    for side in range(2):
        first = I_LEFT if side == 0 else I_RIGHT
        hip, knee, wheel = indices[first], indices[first + 1], indices[first + 2]
        signs = P_LEG_SIGNS + 5 * side
        hip_sign, knee_sign, hip_offset, knee_offset, wheel_sign = (
            params[signs],
            params[signs + 1],
            params[signs + 2],
            params[signs + 3],
            params[signs + 4],
        )
        leg = sensors[side]
        leg[0] = hip_sign * positions[hip] + hip_offset
        leg[1] = knee_sign * positions[knee] + knee_offset
        leg[2] = hip_sign * velocities[hip]
        leg[3] = knee_sign * velocities[knee]
        leg[4] = hip_sign * measured[hip]
        leg[5] = knee_sign * measured[knee]
        leg[6] = wheel_sign * measured[wheel]
        wheel_velocities[side] = wheel_sign * velocities[wheel]
        legs[6 * side : 6 * side + 4] = leg[0:4]
        legs[6 * side + 4] = wheel_sign * positions[wheel]
        legs[6 * side + 5] = wheel_velocities[side]
    rotation = np.empty(9)
    rotation_from_quaternion(x, y, z, w, rotation)
    balance_step(
        params,
        indices,
        state,
        legs,
        rotation,
        gyro,
        accelerometer,
        speed_command,
        yaw_rate_command,
        dt,
    )
    balance = state[S_LAST : S_LAST + 15].copy()
    airborne = state[S_AIRBORNE] != 0.0
    if airborne:  # airborne.hanging_torques
        stiffness, damping = params[P_SPLIT_GAINS], params[P_SPLIT_GAINS + 1]
        thigh, shank = params[P_THIGH], params[P_SHANK]
        brake = params[P_AIR_WHEEL_DAMPING]
        for side in range(2):
            q1, q2 = sensors[side, 0], sensors[side, 1]
            angle = q1 + math.atan2(shank * math.sin(q2), thigh + shank * math.cos(q2))
            balance[side] = -stiffness * angle - damping * sensors[side, 2]
            balance[2 + side] = -brake * wheel_velocities[side]
        balance[4] = balance[5] = 0.0
        balance[10] = balance[11] = balance[12] = 0.0
    r20, r21, r22 = rotation[6], rotation[7], rotation[8]
    specific = r20 * accelerometer[0] + r21 * accelerometer[1] + r22 * accelerometer[2]
    if speed_command != 0.0 or yaw_rate_command != 0.0:
        state[S_STANDING] = 0.0
    # -- the height channel: out holds per leg (hip, knee, on the ground, reference), beta_s
    out = np.empty(9)
    offsets = (balance[4], balance[5])
    channel = params[P_CHANNEL]
    if channel == 0.0:
        if paper_step(
            params, state, sensors, specific, r20, r22, nominal, 0.0, offsets, airborne, dt, out
        ):
            return BAD_COMMAND
    elif channel == 2.0:
        if target_step(
            params, indices, state, sensors, specific, r20, r22, nominal, offsets, airborne, dt, out
        ):
            return BAD_COMMAND
    else:
        suspension_step(
            params, state, sensors, specific, r20, r22, nominal, offsets, airborne, dt, out
        )
    left_leg = state[S_LEGS : S_LEGS + LEG_WIDTH]
    right_leg = state[S_LEGS + LEG_WIDTH : S_LEGS + 2 * LEG_WIDTH]
    force_left = left_leg[L_FORCE_ON_GROUND] != 0.0
    force_right = right_leg[L_FORCE_ON_GROUND] != 0.0
    if _airborne_update(params, state, force_left, force_right, dt):
        balance_reset(state, True)
    # -- the joint torques, in the model's order and signs, as the motors give them --
    torques[:n] = 0.0
    for side in range(2):
        first = I_LEFT if side == 0 else I_RIGHT
        hip, knee, wheel = indices[first], indices[first + 1], indices[first + 2]
        signs = P_LEG_SIGNS + 5 * side
        torques[hip] = params[signs] * (out[4 * side] + balance[side])
        torques[knee] = params[signs + 1] * out[4 * side + 1]
        torques[wheel] = params[signs + 4] * balance[2 + side]
    motors_clip(params, indices, torques[:n], velocities)
    log[0], log[1] = balance[6], balance[8]
    log[2], log[3] = nominal + offsets[0], nominal + offsets[1]
    log[4], log[5] = out[3], out[7]
    log[6], log[7] = left_leg[L_FE_CONTACT], right_leg[L_FE_CONTACT]
    log[8], log[9] = left_leg[L_FE_SUPPORT], right_leg[L_FE_SUPPORT]
    log[10], log[11] = out[2], out[6]
    log[12], log[13] = left_leg[L_NORMAL_FORCE], right_leg[L_NORMAL_FORCE]
    log[14] = 1.0 if airborne else 0.0
    log[15] = out[8]
    log[16], log[17], log[18] = balance[10], balance[12], balance[11]
    return 0


@kernel
def sensed_step(
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    ring: np.ndarray,
    ring_state: np.ndarray,
    noise: np.ndarray,
    true: np.ndarray,
    speed_command: float,
    leg_length_command: float,
    dt: float,
    observation: np.ndarray,
    torques: np.ndarray,
    log: np.ndarray,
) -> int:
    """The sensor model (:func:`.sensors_kernel.sensors_read`) then :func:`controller_step`.

    ``true``: the readings as the simulator gives them (``sensors_read``'s); the operator's
    commands are this period's, the yaw rate's zero (the runner's).
    """
    n = indices[I_JOINTS]
    sensors_read(ring, ring_state, noise, true, observation[: 3 * n + 10])
    observation[3 * n + 10] = speed_command
    observation[3 * n + 11] = 0.0
    observation[3 * n + 12] = leg_length_command
    return controller_step(params, indices, state, observation, dt, torques, log)
