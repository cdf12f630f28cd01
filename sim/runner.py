"""Closed-loop runs: a scenario in, a :class:`~wbr_dyn.run_log.RunLog` out.

A run: the robot starts in its balanced stance at x = 0 (Pinocchio's static
solution), stands for ``settle_time`` while the contacts settle (the
admittance waits: F_z is large until then), stands ``hold_time`` more with
the admittance on (so its static adjustment is done before the head height
is taken as a reference), then the speed command ramps up smoothly (a half
cosine, peak acceleration ``acceleration``) and holds until the robot is
``run_out`` past the end of the terrain. It ends early as ``fell`` (pitch
past ``max_pitch``, or a corner of the body box below the terrain, checked
every ``FALL_CHECK_PERIOD`` steps) or ``diverged`` (a non-finite state); the
log is kept either way. Runs are deterministic for a seed.
"""

import dataclasses
import math
import platform
import subprocess
import time
from collections.abc import Callable
from importlib import metadata as package_metadata
from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as p

from wbr_dyn.diablo_controller import DiabloController
from wbr_dyn.robot_model import RobotModel
from wbr_dyn.run_log import RunLog
from wbr_dyn.static_stance import balanced_stance
from wbr_dyn.terrain import Terrain

from .scenario import RunParameters, ScenarioParameters, prepare_run
from .sensors import Sensors
from .world import World, create_world

# The body box is checked against the terrain every this many steps [-].
FALL_CHECK_PERIOD = 10

# Channels recorded at every step, with their width (1 = a plain series),
# in the order of a row of ``Simulation.step``.
RECORDED = {
    "time": 1,
    "speed_command": 1,
    "head_position": 3,  # world, body frame origin [m]
    "head_velocity": 3,  # world [m/s]
    "head_orientation": 4,  # (x, y, z, w)
    "head_angular_velocity": 3,  # world [rad/s]
    "pitch": 1,  # [rad] about +y
    "lean": 1,  # [rad] the WIP's theta, as the controller estimates it
    "speed": 1,  # [m/s] wheel odometry
    "leg_length_command": 2,  # [m] nominal + roll offset, per leg
    "leg_length_reference": 2,  # [m] given to the height controller (admittance-adjusted)
    "contact_force_estimate": 2,  # F_z of eq. (9) [N]
    "support_force_estimate": 2,  # ground support through the leg [N]
    "contact_force_true": 2,  # PyBullet's wheel-ground normal force [N]
    "contact_estimated": 2,  # 1 on the ground, as detected
    "contact_true": 2,  # 1 when PyBullet reports wheel-ground contact
    "joint_positions": 6,  # URDF order and signs, true
    "joint_velocities": 6,
    "joint_torques": 6,  # applied [N m]
    "wheel_position": 6,  # world position of each wheel centre (left xyz, right xyz)
    "contact_force_vector_true": 6,  # PyBullet's ground-on-wheel force, world (left, right)
    "normal_force_estimate": 2,  # [N] ground on wheel, from the leg and the wheel's inertia
    "airborne": 1,  # 1 while the controller's airborne mode is on
}
RECORDED_WIDTH = sum(RECORDED.values())
# Channels derived after the run from the recorded ones.
DERIVED = {
    "leg_length": 2,  # [m] actual, from the true knee angles
    "terrain_height": 2,  # [m] under each wheel centre
}
CHANNELS = {**RECORDED, **DERIVED}


def _channels(robot: RobotModel, terrain: Terrain, rows: np.ndarray) -> dict[str, np.ndarray]:
    """Split the recorded rows into channels and add the derived ones."""
    channels = {}
    column = 0
    for name, width in RECORDED.items():
        block = rows[:, column : column + width]
        channels[name] = block[:, 0].copy() if width == 1 else block.copy()
        column += width
    names = robot.joint_names()
    knees = []
    for side in ("left", "right"):
        angle = (
            robot.legs[side].knee_sign
            * channels["joint_positions"][:, names.index(f"{side}_knee_joint")]
        )
        knees.append(2.0 * robot.parameters.link_length * np.abs(np.cos(0.5 * angle)))
    channels["leg_length"] = np.column_stack(knees) if knees[0].size else np.zeros((0, 2))
    wheels = channels["wheel_position"]
    channels["terrain_height"] = (
        np.column_stack(
            [terrain.height(wheels[:, 0], wheels[:, 1]), terrain.height(wheels[:, 3], wheels[:, 4])]
        )
        if len(wheels)
        else np.zeros((0, 2))
    )
    return channels


def _git_revision() -> str:
    try:
        return subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            check=True,
            timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in ("wbr-dyn", "pin", "pybullet", "numpy"):
        try:
            versions[name] = package_metadata.version(name)
        except package_metadata.PackageNotFoundError:
            versions[name] = "unknown"
    return versions


class Simulation:
    """One world, one controller, stepped at the control rate."""

    def __init__(
        self,
        robot: RobotModel,
        terrain: Terrain,
        params: RunParameters,
        gui: bool = False,
    ) -> None:
        self.robot = robot
        self.terrain = terrain
        self.parameters = params
        self.world: World = create_world(robot.urdf_path, terrain, params.world, gui=gui)
        controller = dataclasses.replace(
            params.controller,
            stabilizer=dataclasses.replace(
                params.controller.stabilizer,
                start_delay=max(
                    params.controller.stabilizer.start_delay, params.scenario.settle_time
                ),
            ),
        )
        self.controller = DiabloController(robot, controller)
        self.sensors = Sensors(params.sensors, params.scenario.seed)
        bullet = self.world.robot
        self._client = bullet.client
        self._body = bullet.body_id
        self._joints = [bullet.joint_index[name] for name in robot.joint_names()]
        self._wheels = [bullet.link_index[f"{side}_wheel"] for side in ("left", "right")]
        self._grounds = frozenset(self.world.ground_ids)
        self._friction_sign = self.world.friction_sign
        self._wheel_centres = [
            bullet.link_index[f"{side}_wheel_center"] for side in ("left", "right")
        ]
        self._inertial_inverse = p.invertTransform(*bullet.base_inertial_offset)
        names = robot.joint_names()
        self._knees = [
            (names.index(f"{side}_knee_joint"), robot.legs[side].knee_sign)
            for side in ("left", "right")
        ]
        self._gravity = params.world.gravity
        self._dt = params.world.time_step
        self._applied = (0.0,) * len(self._joints)
        self._corners = self.world.body_corners()
        self._corner_list = [tuple(map(float, corner)) for corner in self._corners]
        self._ground_top = _highest_ground(terrain, params.world.heightfield_width)
        self._hand: int | None = None  # the lifting hand's constraint
        self._hand_origin = (0.0, 0.0, 0.0)
        self._previous_velocity: tuple[float, float, float] | None = None
        self._oracle = params.controller.stabilizer.force_source == "oracle"
        self._normal = (0.0, 0.0)  # [N] the last step's true wheel normal forces
        self._place_robot()
        self.time = 0.0
        self.steps = 0
        self.status = "completed"
        self.physics_seconds = 0.0  # wall time [s] spent inside stepSimulation

    def _place_robot(self) -> None:
        robot, scenario = self.robot, self.parameters.scenario
        stance = balanced_stance(robot, scenario.leg_length)
        model, data = robot.model, robot.model.createData()
        pin.framesForwardKinematics(model, data, stance.q)
        axle_x = np.mean(
            [data.oMf[leg.wheel_center_frame_id].translation[0] for leg in robot.legs.values()]
        )
        position = stance.q[:3] - np.array([axle_x, 0.0, -scenario.drop_height])
        self.world.robot.set_base_pose(tuple(position), tuple(stance.q[3:7]))
        for name, index in zip(robot.joint_names(), self._joints, strict=True):
            joint = model.joints[model.getJointId(name)]
            angle = 0.0 if "wheel" in name else float(stance.q[joint.idx_q])
            p.resetJointState(self._body, index, angle, 0.0, physicsClientId=self._client)
        p.resetBaseVelocity(self._body, [0, 0, 0], [0, 0, 0], physicsClientId=self._client)
        self.controller.reset()

    def close(self) -> None:
        self.world.close()

    def step(self) -> tuple[float, ...] | None:
        """Sense, control, actuate, step the physics.

        Returns this step's row of the recorded channels (``RECORDED`` order),
        or None when the run must end (``self.status`` says why).
        """
        client, body = self._client, self._body
        dt = self._dt
        scenario = self.parameters.scenario
        fields = tuple(
            zip(*p.getJointStates(body, self._joints, physicsClientId=client), strict=True)
        )
        positions, velocities = fields[0], fields[1]
        com_position, com_orientation = p.getBasePositionAndOrientation(
            body, physicsClientId=client
        )
        linear, angular = p.getBaseVelocity(body, physicsClientId=client)
        head_position, head_orientation = p.multiplyTransforms(
            com_position, com_orientation, *self._inertial_inverse
        )
        r = p.getMatrixFromQuaternion(head_orientation)
        wx, wy, wz = angular
        rx = head_position[0] - com_position[0]
        ry = head_position[1] - com_position[1]
        rz = head_position[2] - com_position[2]
        velocity = (
            linear[0] + wy * rz - wz * ry,
            linear[1] + wz * rx - wx * rz,
            linear[2] + wx * ry - wy * rx,
        )
        previous = self._previous_velocity
        if previous is None:
            ax = ay = 0.0
            az = self._gravity
        else:
            ax = (velocity[0] - previous[0]) / dt
            ay = (velocity[1] - previous[1]) / dt
            az = (velocity[2] - previous[2]) / dt + self._gravity
        self._previous_velocity = velocity
        # World vectors into the body frame: R^T v, R row-major.
        specific_force = (
            r[0] * ax + r[3] * ay + r[6] * az,
            r[1] * ax + r[4] * ay + r[7] * az,
            r[2] * ax + r[5] * ay + r[8] * az,
        )
        gyro = (
            r[0] * wx + r[3] * wy + r[6] * wz,
            r[1] * wx + r[4] * wy + r[7] * wz,
            r[2] * wx + r[5] * wy + r[8] * wz,
        )
        observation = self.sensors.read(
            positions, velocities, self._applied, head_orientation, gyro, specific_force
        )
        speed_command = scenario.speed_command(self.time)
        observation.speed_command = speed_command
        observation.leg_length_command = scenario.leg_length
        if self._oracle:  # an experiment: the controller is handed the truth
            observation.true_normal_force = self._normal
        command = self.controller.step(observation, dt)
        torques = command.joint_torques
        p.setJointMotorControlArray(
            body, self._joints, p.TORQUE_CONTROL, forces=torques, physicsClientId=client
        )
        self._applied = torques
        self._disturb(scenario, com_position)
        start = time.perf_counter()
        p.stepSimulation(physicsClientId=client)
        self.physics_seconds += time.perf_counter() - start
        normal = [0.0, 0.0]
        touch = [0.0, 0.0]
        vector = [0.0] * 6  # ground on wheel, world frame, left xyz then right xyz
        left_wheel, grounds, friction_sign = self._wheels[0], self._grounds, self._friction_sign
        for contact in p.getContactPoints(body, physicsClientId=client):
            if contact[2] not in grounds:
                continue
            side = 0 if contact[3] == left_wheel else 1  # only the wheels touch the ground
            n = contact[9]
            f1, f2 = friction_sign * contact[10], friction_sign * contact[12]
            (nx, ny, nz), (sx, sy, sz), (tx, ty, tz) = contact[7], contact[11], contact[13]
            normal[side] += n
            touch[side] = 1.0
            base = 3 * side
            vector[base] += n * nx + f1 * sx + f2 * tx
            vector[base + 1] += n * ny + f1 * sy + f2 * ty
            vector[base + 2] += n * nz + f1 * sz + f2 * tz
        self._normal = (normal[0], normal[1])
        left_centre, right_centre = (
            state[4] for state in p.getLinkStates(body, self._wheel_centres, physicsClientId=client)
        )
        self.time += dt
        self.steps += 1
        if not math.isfinite(sum(positions) + sum(velocity)):
            self.status = "diverged"
            return None
        pitch = math.atan2(-r[6], r[8])
        if abs(pitch) > scenario.max_pitch or (
            self.steps % FALL_CHECK_PERIOD == 0 and self._body_below_ground(head_position, r)
        ):
            self.status = "fell"
        height, balance = command.height, command.balance
        offsets = balance.leg_length_offset
        return (
            self.time,
            speed_command,
            *head_position,
            *velocity,
            *head_orientation,
            *angular,
            pitch,
            balance.lean,
            balance.speed,
            scenario.leg_length + offsets[0],
            scenario.leg_length + offsets[1],
            *height.leg_length_reference,
            *height.contact_force_z,
            *height.support_force_z,
            *normal,
            float(height.on_ground[0]),
            float(height.on_ground[1]),
            *touch,
            *positions,
            *velocities,
            *torques,
            *left_centre,
            *right_centre,
            *vector,
            *height.normal_force_z,
            float(command.airborne),
        )

    def _disturb(self, scenario: ScenarioParameters, com_position: tuple[float, ...]) -> None:
        """Apply the scenario's push and the lifting hand for the coming step."""
        client, body = self._client, self._body
        push = scenario.push_at(self.time)
        if push is not None:
            p.applyExternalForce(
                body, -1, push, com_position, p.WORLD_FRAME, physicsClientId=client
            )
        held = scenario.lift_at(self.time)
        if held is None:
            if self._hand is not None:
                p.removeConstraint(self._hand, physicsClientId=client)
                self._hand = None
            return
        if self._hand is None:
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=client)
            self._hand_origin = position
            self._hand = p.createConstraint(
                body,
                -1,
                -1,
                -1,
                p.JOINT_FIXED,
                (0, 0, 0),
                (0, 0, 0),
                position,
                childFrameOrientation=orientation,
                physicsClientId=client,
            )
        x, y, z = self._hand_origin
        forward, up = held
        p.changeConstraint(
            self._hand, (x + forward, y, z + up), maxForce=2000.0, physicsClientId=client
        )

    def _body_below_ground(self, position: tuple[float, ...], rotation: tuple[float, ...]) -> bool:
        """A corner of the body box below the terrain.

        The corners' heights in plain floats first: while the lowest is above
        the highest ground anywhere (nearly always), the terrain is not asked.
        """
        z, r6, r7, r8 = position[2], rotation[6], rotation[7], rotation[8]
        lowest = min(z + r6 * cx + r7 * cy + r8 * cz for cx, cy, cz in self._corner_list)
        if lowest > self._ground_top:
            return False
        matrix = np.asarray(rotation).reshape(3, 3)
        corners = np.asarray(position) + self._corners @ matrix.T
        return bool(np.any(corners[:, 2] < self.terrain.height(corners[:, 0], corners[:, 1])))


def _highest_ground(terrain: Terrain, width: float) -> float:
    """An upper bound [m] of the terrain's height over the world's ground.

    Sampled every 1 cm along x and across the ground's width, plus 1 cm: a
    piecewise-linear profile peaks at a knot, so the samples miss at most a
    slope times 5 mm.
    """
    x = np.arange(-1.0, terrain.length + 3.0, 0.01)
    y = np.arange(-0.5 * width, 0.5 * width + 0.005, 0.01)
    grid_x, grid_y = np.meshgrid(x, y)
    return max(float(np.max(terrain.height(grid_x, grid_y))), 0.0) + 0.01


def run(
    terrain: Terrain | str | Path = "flat",
    controller: str = "baseline",
    overrides: dict[str, object] | None = None,
    robot: RobotModel | None = None,
    progress: Callable[[int, int], None] | None = None,
    gui: bool = False,
) -> RunLog:
    """Run one scenario; ``overrides`` set parameters by dotted name (``RunParameters``).

    Ctrl-C ends the run early with status ``interrupted``; its log holds every
    step run so far.
    """
    robot, terrain, params = prepare_run(terrain, controller, overrides, robot)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params, gui=gui)
    rows = []
    try:
        for k in range(steps):
            row = simulation.step()
            if row is not None:
                rows.append(row)
            if simulation.status != "completed":
                break
            if progress is not None and k % 100 == 0:
                progress(k, steps)
    except KeyboardInterrupt:  # Ctrl-C: keep what was run, say so in the status
        simulation.status = "interrupted"
    finally:
        simulation.close()
    channels = _channels(robot, terrain, np.array(rows).reshape(len(rows), RECORDED_WIDTH))
    status = simulation.status
    metadata = {
        "controller": controller,
        "terrain": {"kind": terrain.kind, **_plain(dataclasses.asdict(terrain))},
        "parameters": _plain(dataclasses.asdict(params)),
        "overrides": {k: str(v) for k, v in (overrides or {}).items()},
        "seed": params.scenario.seed,
        "urdf": str(robot.urdf_path),
        "versions": _versions(),
        "git_revision": _git_revision(),
        "channels": {name: width for name, width in CHANNELS.items()},
    }
    if progress is not None:
        progress(steps, steps)
    return RunLog(channels, metadata, status)


def _plain(value: object) -> object:
    """JSON-friendly copy of a parameter tree."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value
