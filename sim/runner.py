"""Closed-loop runs: a scenario in, a :class:`~wbr_dyn.run_log.RunLog` out.

A run: the robot starts in its balanced stance at x = 0 (Pinocchio's static
solution), stands for ``settle_time`` (the admittance waits for it), then
the speed command ramps up smoothly (a half cosine, peak acceleration
``acceleration``) and holds until the robot is ``run_out`` past the end of
the terrain. It ends early as ``fell`` (pitch past ``max_pitch``, or a corner
of the body box below the terrain, checked every ``FALL_CHECK_PERIOD``
steps) or ``diverged`` (a non-finite
state); the log is kept either way. Runs are deterministic for a seed.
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

from .scenario import RunParameters, prepare_run
from .sensors import Sensors
from .world import World, create_world

# The body box is checked against the terrain every this many steps [-].
FALL_CHECK_PERIOD = 10

# Channels of the log, with their width (1 = a plain series).
CHANNELS = {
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
    "leg_length": 2,  # [m] actual, from the true joint angles
    "contact_force_estimate": 2,  # F_z of eq. (9) [N]
    "support_force_estimate": 2,  # ground support through the leg [N]
    "contact_force_true": 2,  # PyBullet's wheel-ground normal force [N]
    "contact_estimated": 2,  # 1 on the ground, as detected
    "contact_true": 2,  # 1 when PyBullet reports wheel-ground contact
    "joint_positions": 6,  # URDF order and signs, true
    "joint_velocities": 6,
    "joint_torques": 6,  # applied [N m]
    "wheel_position": 6,  # world position of each wheel centre (left xyz, right xyz)
    "terrain_height": 2,  # under each wheel centre [m]
}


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
                admittance_delay=max(
                    params.controller.stabilizer.admittance_delay, params.scenario.settle_time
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
        self._wheel_centres = [
            bullet.link_index[f"{side}_wheel_center"] for side in ("left", "right")
        ]
        self._inertial_inverse = p.invertTransform(*bullet.base_inertial_offset)
        names = robot.joint_names()
        self._knees = [
            (names.index(f"{side}_knee_joint"), robot.legs[side].knee_sign)
            for side in ("left", "right")
        ]
        self._gravity = np.array([0.0, 0.0, params.world.gravity])
        self._applied = np.zeros(len(self._joints))
        self._corners = self.world.body_corners()
        self._previous_velocity: np.ndarray | None = None
        self._place_robot()
        self.time = 0.0
        self.steps = 0
        self.physics_seconds = 0.0  # wall time [s] spent inside stepSimulation

    def _place_robot(self) -> None:
        robot, scenario = self.robot, self.parameters.scenario
        stance = balanced_stance(robot, scenario.leg_length)
        model, data = robot.model, robot.model.createData()
        pin.framesForwardKinematics(model, data, stance.q)
        axle_x = np.mean(
            [data.oMf[leg.wheel_center_frame_id].translation[0] for leg in robot.legs.values()]
        )
        position = stance.q[:3] - np.array([axle_x, 0.0, 0.0])
        self.world.robot.set_base_pose(tuple(position), tuple(stance.q[3:7]))
        for name, index in zip(robot.joint_names(), self._joints, strict=True):
            joint = model.joints[model.getJointId(name)]
            angle = 0.0 if "wheel" in name else float(stance.q[joint.idx_q])
            p.resetJointState(self._body, index, angle, 0.0, physicsClientId=self._client)
        p.resetBaseVelocity(self._body, [0, 0, 0], [0, 0, 0], physicsClientId=self._client)
        self.controller.reset()

    def close(self) -> None:
        self.world.close()

    def step(self) -> dict[str, object]:
        """Sense, control, actuate, step the physics; returns this step's record."""
        client, body = self._client, self._body
        dt = self.parameters.world.time_step
        scenario = self.parameters.scenario
        states = p.getJointStates(body, self._joints, physicsClientId=client)
        positions = np.array([s[0] for s in states])
        velocities = np.array([s[1] for s in states])
        com_position, com_orientation = p.getBasePositionAndOrientation(
            body, physicsClientId=client
        )
        linear, angular = p.getBaseVelocity(body, physicsClientId=client)
        head_position, head_orientation = p.multiplyTransforms(
            com_position, com_orientation, *self._inertial_inverse
        )
        rotation = np.array(p.getMatrixFromQuaternion(head_orientation)).reshape(3, 3)
        wx, wy, wz = angular
        rx, ry, rz = (h - c for h, c in zip(head_position, com_position, strict=True))
        head_velocity = np.array(
            (
                linear[0] + wy * rz - wz * ry,
                linear[1] + wz * rx - wx * rz,
                linear[2] + wx * ry - wy * rx,
            )
        )
        angular = np.array(angular)
        if self._previous_velocity is None:
            acceleration = np.zeros(3)
        else:
            acceleration = (head_velocity - self._previous_velocity) / dt
        self._previous_velocity = head_velocity
        specific_force = rotation.T @ (acceleration + self._gravity)
        observation = self.sensors.read(
            positions,
            velocities,
            self._applied,
            head_orientation,
            rotation.T @ angular,
            specific_force,
        )
        observation.speed_command = scenario.speed_command(self.time)
        observation.leg_length_command = scenario.leg_length
        command = self.controller.step(observation, dt)
        torques = np.array(command.joint_torques)
        p.setJointMotorControlArray(
            body, self._joints, p.TORQUE_CONTROL, forces=torques.tolist(), physicsClientId=client
        )
        self._applied = torques
        start = time.perf_counter()
        p.stepSimulation(physicsClientId=client)
        self.physics_seconds += time.perf_counter() - start
        contacts = p.getContactPoints(
            bodyA=body, bodyB=self.world.ground_id, physicsClientId=client
        )
        normal = [0.0, 0.0]
        touching = [0.0, 0.0]
        for contact in contacts:  # only the wheels collide with the ground
            side = self._wheels.index(contact[3])
            normal[side] += contact[9]
            touching[side] = 1.0
        body_on_ground = False
        if self.steps % FALL_CHECK_PERIOD == 0:
            corners = np.asarray(head_position) + self._corners @ rotation.T
            ground = self.terrain.height(corners[:, 0], corners[:, 1])
            body_on_ground = bool(np.any(corners[:, 2] < ground))
        wheels = p.getLinkStates(body, self._wheel_centres, physicsClientId=client)
        wheel_position = np.array([w[4] for w in wheels])
        leg = self.robot.planar_leg
        leg_lengths = [leg.leg_length(sign * positions[index]) for index, sign in self._knees]
        height = command.height
        pitch = command.balance.pitch
        self.time += dt
        self.steps += 1
        return {
            "time": self.time,
            "speed_command": observation.speed_command,
            "head_position": head_position,
            "head_velocity": head_velocity,
            "head_orientation": head_orientation,
            "head_angular_velocity": angular,
            "pitch": pitch,
            "lean": command.balance.lean,
            "speed": command.balance.speed,
            "leg_length_command": [
                scenario.leg_length + o for o in command.balance.leg_length_offset
            ],
            "leg_length_reference": height.leg_length_reference,
            "leg_length": leg_lengths,
            "contact_force_estimate": height.contact_force_z,
            "support_force_estimate": height.support_force_z,
            "contact_force_true": normal,
            "contact_estimated": [float(v) for v in height.on_ground],
            "contact_true": touching,
            "joint_positions": positions,
            "joint_velocities": velocities,
            "joint_torques": torques,
            "wheel_position": wheel_position.ravel(),
            "terrain_height": self.terrain.height(wheel_position[:, 0], wheel_position[:, 1]),
            "_fell": body_on_ground
            or abs(math.atan2(-rotation[2, 0], rotation[2, 2])) > scenario.max_pitch,
            "_finite": bool(np.all(np.isfinite(positions)) and np.all(np.isfinite(head_velocity))),
        }


def run(
    terrain: Terrain | str | Path = "flat",
    controller: str = "baseline",
    overrides: dict[str, object] | None = None,
    robot: RobotModel | None = None,
    progress: Callable[[int, int], None] | None = None,
    gui: bool = False,
) -> RunLog:
    """Run one scenario; ``overrides`` set parameters by dotted name (``RunParameters``)."""
    robot, terrain, params = prepare_run(terrain, controller, overrides, robot)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params, gui=gui)
    buffers = {name: np.zeros((steps, width)) for name, width in CHANNELS.items()}
    status = "completed"
    done = 0
    try:
        for k in range(steps):
            record = simulation.step()
            for name in CHANNELS:
                buffers[name][k] = record[name]
            done = k + 1
            if not record["_finite"]:
                status = "diverged"
                break
            if record["_fell"]:
                status = "fell"
                break
            if progress is not None and k % 100 == 0:
                progress(k, steps)
    finally:
        simulation.close()
    channels = {
        name: (data[:done, 0] if CHANNELS[name] == 1 else data[:done])
        for name, data in buffers.items()
    }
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
