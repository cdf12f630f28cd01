"""The runner's MuJoCo loop (``sim.runner.Simulation.step``) as one compiled function.

:func:`run_loop` runs steps of a run without coming back to Python: per step it reads
the true state off MuJoCo's arrays, turns it into the IMU's readings (the runner's
kinematics), runs the sensor model and the controller
(:func:`.controller_kernel.sensed_step`), clips the torques to the run's motors, writes
them to MuJoCo's controls, sets the scenario's push and lifting hand, calls
``mj_step2``, reads the wheels' contacts off their contact sensors, calls ``mj_step1``,
and writes the log's row and checks the run's end as the runner does. The same
equations in the same order as :meth:`~sim.runner.Simulation.step` and
``MujocoBackend``; their docs give the conventions.

It stops and returns a code where Python must act: a chunk of steps done (the noise
and the speed commands of the next, the progress, Ctrl-C), a wheel with more contacts
than its sensor's slots (Python reads MuJoCo's contact list, then the loop resumes
where it stopped), the body low enough that the terrain must be asked whether it is
down, and the run's end.
"""

import math

import numpy as np

from .controller_kernel import BAD_COMMAND, motors_clip, sensed_step
from .mujoco_calls import DATA, MODEL, STEP1, STEP2, call
from .numerics import kernel, rotation_from_quaternion

# what run_loop returns; BAD: the controller's BAD_COMMAND (a leg length command not finite)
CHUNK_DONE, OVERFLOW, GROUND_CHECK, FELL, ARRIVED, DIVERGED, BAD = range(7)

# the loop's state (float64): the run's time [s], the steps run, the recorded rows, the
# next step, the phase (0: the step's start, 1: mj_step2 run, its contacts read), whether
# the last step arrived, whether a velocity was seen, that velocity (world) [m/s], the
# step's rotation (row-major), whether the hand holds the body, where it took hold
# (world) [m], then the torques applied last [N m] (one per joint)
G_TIME, G_STEPS, G_RECORDED, G_NEXT, G_PHASE, G_ARRIVED, G_SEEN = range(7)
G_VELOCITY = 7
G_ROTATION = 10
G_HOLDING = 19
G_HAND = 20
G_APPLIED = 23

# a step's disturbances (float64, per step of a chunk): a push (1 when one acts, then
# the force (world) [N]) and the hand (1 when it holds, then forward and up [m] from
# where it took hold): the scenario's push_at and lift_at
PUSH_WIDTH, LIFT_WIDTH = 4, 3

# the world's numbers (float64): dt [s], gravity [m/s^2], the leg length command [m],
# max pitch [rad], the highest ground [m], the arrival x [m] (inf: none), the fall
# check's period [steps], how many body corners, then the corners (x, y, z each) [m]
W_DT, W_GRAVITY, W_LEG_LENGTH, W_MAX_PITCH, W_GROUND_TOP, W_ARRIVAL_X = range(6)
W_FALL_PERIOD, W_CORNER_COUNT = 6, 7
W_CORNERS = 8

# the links (int64): joints n, the base body, the wheels' bodies, their contact
# sensors' addresses in sensordata, the slots per sensor, the hand's mocap index, the
# hand's weld's index, whether the scenario pushes or lifts (1) or not (0), then n qpos
# and n qvel indices
L_JOINTS, L_BASE, L_LEFT_WHEEL, L_RIGHT_WHEEL, L_LEFT_SENSOR, L_RIGHT_SENSOR = range(6)
L_SLOTS, L_HAND, L_WELD, L_DISTURBED = 6, 7, 8, 9
L_QPOS = 10

# a contact sensor's slot: found, the force in the contact frame, position, normal,
# first tangent
SLOT_WIDTH = 13

# contacts (float64, 16): normal (2) [N], touch (2), force (left xyz, right xyz) [N],
# point (6) [m]: MujocoBackend's WheelContacts
CONTACTS_WIDTH = 16


@kernel
def sensed_contacts(sensordata: np.ndarray, links: np.ndarray, contacts: np.ndarray) -> bool:
    """``MujocoBackend._read_contacts`` from the wheels' contact sensors, into ``contacts``.

    A sensor's force is the wheel's on the ground in the frame (normal, tangent,
    normal x tangent), so the ground's on the wheel is its opposite. False (contacts
    unread) when a wheel has more contacts than its sensor's slots.
    """
    slots = links[L_SLOTS]
    for side in range(2):
        if sensordata[links[L_LEFT_SENSOR + side]] > slots:
            return False
    contacts[:] = 0.0
    for side in range(2):
        start = links[L_LEFT_SENSOR + side]
        found = int(sensordata[start])
        base = 4 + 3 * side
        point = 10 + 3 * side
        for slot in range(found):
            at = start + slot * SLOT_WIDTH
            n, f1, f2 = sensordata[at + 1], sensordata[at + 2], sensordata[at + 3]
            nx, ny, nz = sensordata[at + 7], sensordata[at + 8], sensordata[at + 9]
            tx, ty, tz = sensordata[at + 10], sensordata[at + 11], sensordata[at + 12]
            bx, by, bz = ny * tz - nz * ty, nz * tx - nx * tz, nx * ty - ny * tx
            contacts[side] += n
            contacts[2 + side] = 1.0
            contacts[base] += -(n * nx + f1 * tx + f2 * bx)
            contacts[base + 1] += -(n * ny + f1 * ty + f2 * by)
            contacts[base + 2] += -(n * nz + f1 * tz + f2 * bz)
            weight = abs(n)
            contacts[point] += weight * sensordata[at + 4]
            contacts[point + 1] += weight * sensordata[at + 5]
            contacts[point + 2] += weight * sensordata[at + 6]
        total = contacts[side]
        if total > 0.0:
            contacts[point] /= total
            contacts[point + 1] /= total
            contacts[point + 2] /= total
    return True


@kernel
def _before(
    qpos: np.ndarray,
    qvel: np.ndarray,
    xmat: np.ndarray,
    links: np.ndarray,
    world: np.ndarray,
    glue: np.ndarray,
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    ring: np.ndarray,
    ring_state: np.ndarray,
    noise: np.ndarray,
    speed_command: float,
    motor_params: np.ndarray,
    motor_indices: np.ndarray,
    true: np.ndarray,
    observation: np.ndarray,
    torques: np.ndarray,
    log: np.ndarray,
    ctrl: np.ndarray,
    row: np.ndarray,
) -> int:
    """The step's start: the state, the IMU, the sensors, the controller, the motors."""
    n = links[L_JOINTS]
    for j in range(n):
        true[j] = qpos[links[L_QPOS + j]]
        true[n + j] = qvel[links[L_QPOS + n + j]]
        true[2 * n + j] = glue[G_APPLIED + j]
    px, py, pz, w, x, y, z = qpos[0], qpos[1], qpos[2], qpos[3], qpos[4], qpos[5], qpos[6]
    vx, vy, vz, lx, ly, lz = qvel[0], qvel[1], qvel[2], qvel[3], qvel[4], qvel[5]
    m = xmat[links[L_BASE]]  # base to world: the free joint's angular velocity is the base's
    wx = m[0] * lx + m[1] * ly + m[2] * lz
    wy = m[3] * lx + m[4] * ly + m[5] * lz
    wz = m[6] * lx + m[7] * ly + m[8] * lz
    r = glue[G_ROTATION : G_ROTATION + 9]
    rotation_from_quaternion(x, y, z, w, r)
    dt = world[W_DT]
    if glue[G_SEEN] == 0.0:
        ax = ay = 0.0
        az = world[W_GRAVITY]
    else:
        ax = (vx - glue[G_VELOCITY]) / dt
        ay = (vy - glue[G_VELOCITY + 1]) / dt
        az = (vz - glue[G_VELOCITY + 2]) / dt + world[W_GRAVITY]
    glue[G_SEEN] = 1.0
    glue[G_VELOCITY], glue[G_VELOCITY + 1], glue[G_VELOCITY + 2] = vx, vy, vz
    q = 3 * n
    true[q], true[q + 1], true[q + 2], true[q + 3] = x, y, z, w
    true[q + 4] = r[0] * wx + r[3] * wy + r[6] * wz
    true[q + 5] = r[1] * wx + r[4] * wy + r[7] * wz
    true[q + 6] = r[2] * wx + r[5] * wy + r[8] * wz
    true[q + 7] = r[0] * ax + r[3] * ay + r[6] * az
    true[q + 8] = r[1] * ax + r[4] * ay + r[7] * az
    true[q + 9] = r[2] * ax + r[5] * ay + r[8] * az
    code = sensed_step(
        params, indices, state, ring, ring_state, noise, true, speed_command,
        world[W_LEG_LENGTH], dt, observation, torques, log,
    )  # fmt: skip
    if code == BAD_COMMAND:
        return BAD
    motors_clip(motor_params, motor_indices, torques, true[n : 2 * n])
    row[1] = speed_command
    row[2], row[3], row[4] = px, py, pz
    row[5], row[6], row[7] = vx, vy, vz
    row[8], row[9], row[10], row[11] = x, y, z, w
    row[12], row[13], row[14] = wx, wy, wz
    row[15] = math.atan2(-r[6], r[8])
    for j in range(n):
        glue[G_APPLIED + j] = torques[j]
        ctrl[j] = torques[j]
        row[20 + j] = true[j]
        row[20 + n + j] = true[n + j]
        row[20 + 2 * n + j] = torques[j]
    start = 20 + 3 * n + 12
    for c in range(len(log)):
        row[start + c] = log[c]
    return CHUNK_DONE


@kernel
def _disturb(
    links: np.ndarray,
    glue: np.ndarray,
    push: np.ndarray,
    lift: np.ndarray,
    xpos: np.ndarray,
    xquat: np.ndarray,
    xfrc_applied: np.ndarray,
    mocap_pos: np.ndarray,
    mocap_quat: np.ndarray,
    eq_active: np.ndarray,
) -> None:
    """The runner's ``_disturb`` and ``MujocoBackend``'s push, hold and release."""
    base, hand = links[L_BASE], links[L_HAND]
    if push[0] == 1.0:
        xfrc_applied[base, 0], xfrc_applied[base, 1] = push[1], push[2]
        xfrc_applied[base, 2] = push[3]
    if lift[0] == 0.0:
        if glue[G_HOLDING] == 1.0:
            eq_active[links[L_WELD]] = 0
            glue[G_HOLDING] = 0.0
        return
    if glue[G_HOLDING] == 0.0:
        for c in range(3):
            glue[G_HAND + c] = xpos[base, c]
        for c in range(4):
            mocap_quat[hand, c] = xquat[base, c]
        eq_active[links[L_WELD]] = 1
        glue[G_HOLDING] = 1.0
    mocap_pos[hand, 0] = glue[G_HAND] + lift[1]
    mocap_pos[hand, 1] = glue[G_HAND + 1] + 0.0
    mocap_pos[hand, 2] = glue[G_HAND + 2] + lift[2]


@kernel
def _after(
    xpos: np.ndarray,
    links: np.ndarray,
    world: np.ndarray,
    glue: np.ndarray,
    contacts: np.ndarray,
    row: np.ndarray,
) -> int:
    """The step's end: the contacts and the axles into the row, the run's end checked."""
    n = links[L_JOINTS]
    glue[G_TIME] += world[W_DT]
    glue[G_STEPS] += 1.0
    row[0] = glue[G_TIME]
    row[16], row[17], row[18], row[19] = contacts[0], contacts[1], contacts[2], contacts[3]
    wheels = 20 + 3 * n
    left, right = xpos[links[L_LEFT_WHEEL]], xpos[links[L_RIGHT_WHEEL]]
    for c in range(3):
        row[wheels + c] = left[c]
        row[wheels + 3 + c] = right[c]
    for c in range(6):
        row[wheels + 6 + c] = contacts[4 + c]
    total = 0.0
    for j in range(n):
        total += row[20 + j]
    speed = 0.0
    for c in range(3):
        speed += row[5 + c]
    if not math.isfinite(total + speed):
        return DIVERGED
    glue[G_RECORDED] += 1.0
    glue[G_ARRIVED] = 1.0 if 0.5 * (left[0] + right[0]) > world[W_ARRIVAL_X] else 0.0
    if abs(row[15]) > world[W_MAX_PITCH]:
        return FELL
    steps = int(glue[G_STEPS])
    if steps % int(world[W_FALL_PERIOD]) == 0:
        r = glue[G_ROTATION : G_ROTATION + 9]
        lowest = math.inf
        for corner in range(int(world[W_CORNER_COUNT])):
            at = W_CORNERS + 3 * corner
            height = row[4] + r[6] * world[at] + r[7] * world[at + 1] + r[8] * world[at + 2]
            lowest = min(lowest, height)
        if not lowest > world[W_GROUND_TOP]:
            return GROUND_CHECK
    return ARRIVED if glue[G_ARRIVED] == 1.0 else CHUNK_DONE


@kernel
def run_loop(
    calls: np.ndarray,
    qpos: np.ndarray,
    qvel: np.ndarray,
    xmat: np.ndarray,
    xpos: np.ndarray,
    ctrl: np.ndarray,
    sensordata: np.ndarray,
    xquat: np.ndarray,
    xfrc_applied: np.ndarray,
    mocap_pos: np.ndarray,
    mocap_quat: np.ndarray,
    eq_active: np.ndarray,
    links: np.ndarray,
    world: np.ndarray,
    glue: np.ndarray,
    params: np.ndarray,
    indices: np.ndarray,
    state: np.ndarray,
    ring: np.ndarray,
    ring_state: np.ndarray,
    noise: np.ndarray,
    speeds: np.ndarray,
    pushes: np.ndarray,
    lifts: np.ndarray,
    first: int,
    motor_params: np.ndarray,
    motor_indices: np.ndarray,
    true: np.ndarray,
    observation: np.ndarray,
    torques: np.ndarray,
    log: np.ndarray,
    contacts: np.ndarray,
    rows: np.ndarray,
    end: int,
) -> int:
    """Steps from ``glue[G_NEXT]`` up to ``end``, or to the first code Python must act on.

    ``noise``, ``speeds``, ``pushes`` and ``lifts``: the sensor noise rows, the operator's
    speed commands [m/s] and the disturbances of steps ``first``, ``first + 1``, ...;
    ``rows``: the run's log rows, step k's at k. On :data:`OVERFLOW` Python fills
    ``contacts`` and calls again; the loop resumes with ``mj_step1``.
    """
    while int(glue[G_NEXT]) < end:
        k = int(glue[G_NEXT])
        row = rows[k]
        if glue[G_PHASE] == 0.0:
            code = _before(
                qpos, qvel, xmat, links, world, glue, params, indices, state, ring,
                ring_state, noise[k - first], speeds[k - first], motor_params,
                motor_indices, true, observation, torques, log, ctrl, row,
            )  # fmt: skip
            if code != CHUNK_DONE:
                return code
            pushed = False
            if links[L_DISTURBED]:
                push = pushes[k - first]
                pushed = push[0] == 1.0
                _disturb(
                    links, glue, push, lifts[k - first], xpos, xquat, xfrc_applied, mocap_pos,
                    mocap_quat, eq_active,
                )  # fmt: skip
            call(calls[STEP2], calls[MODEL], calls[DATA])
            if pushed:
                xfrc_applied[links[L_BASE]] = 0.0
            glue[G_PHASE] = 1.0
            if not sensed_contacts(sensordata, links, contacts):
                return OVERFLOW
        call(calls[STEP1], calls[MODEL], calls[DATA])
        glue[G_PHASE] = 0.0
        glue[G_NEXT] = k + 1
        code = _after(xpos, links, world, glue, contacts, row)
        if code != CHUNK_DONE:
            return code
    return CHUNK_DONE
