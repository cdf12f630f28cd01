"""MuJoCo behind the simulator interface (``backend``), on the model of ``mujoco_model``.

A step is MuJoCo's two halves: ``mj_step1`` (kinematics and collision of the
current state) has run before the step, so the wheel axles and the state
are read without computing them again; ``mj_step2`` applies the torques,
solves the contacts and integrates; the step's contact forces are read
from MuJoCo's own contact data (``mj_contactForce``) before ``mj_step1``
prepares the next state. The free joint's angular velocity is in the base
frame (MuJoCo's convention) and turned into the world's here. The lifting
hand is a mocap body welded to the base; MuJoCo builds its constraints in
``mj_step1``, so taking hold, moving the hand and letting go act one step
(1 ms) after they are asked for, where PyBullet's constraint acts at once.
"""

import math
import time

import mujoco
import numpy as np
from typing_extensions import override

from wbr_dyn.exceptions import ParameterError, UrdfError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.terrain.kinds import Terrain

from ..world_parameters import WorldParameters
from .backend import Quaternion, SimulatorBackend, TrueState, Vector3, WheelContacts
from .ground import build_ground
from .mujoco_model import GROUND_GROUP, HAND, build_model, wheel_geom_prefix


class MujocoBackend(SimulatorBackend):
    """A MuJoCo model and its data for one run."""

    engine = "mujoco"
    version = mujoco.__version__

    def __init__(
        self, robot: RobotModel, terrain: Terrain, params: WorldParameters, gui: bool = False
    ) -> None:
        if gui:
            raise ParameterError(
                "--gui opens PyBullet's window; MuJoCo runs without one here: run with "
                "--simulator pybullet, or replay the log (`wbr replay RUN.npz`)"
            )
        ground = build_ground(terrain, params)
        self.ground_kind = ground.kind
        self.model, grounds = build_model(robot, ground, params)
        self.data = mujoco.MjData(self.model)
        self.physics_seconds = 0.0
        model = self.model
        base_joint = model.joint("wbr_base")
        self._base = int(model.jnt_bodyid[base_joint.id])
        self._qpos_joints = [int(model.joint(n).qposadr[0]) for n in robot.joint_names()]
        self._qvel_joints = [int(model.joint(n).dofadr[0]) for n in robot.joint_names()]
        # build_model adds one motor per joint, in the robot's joint order: ctrl[:] = torques
        motors = [model.actuator(i).name for i in range(model.nu)]
        if motors != robot.joint_names():
            raise UrdfError(f"MuJoCo's motors {motors} are not the joints {robot.joint_names()}")
        self._wheel_bodies = [
            int(model.jnt_bodyid[model.joint(robot.description.legs[side].wheel).id])
            for side in ("left", "right")
        ]
        ground_ids = {model.geom(name).id for name in grounds}
        self._side = {}  # geom id of a wheel -> 0 (left) or 1 (right)
        for geom in range(model.ngeom):
            name = model.geom(geom).name
            for side, prefix in enumerate((wheel_geom_prefix("left"), wheel_geom_prefix("right"))):
                if name.startswith(prefix):
                    self._side[geom] = side
        self._grounds = frozenset(ground_ids)
        self._hand_mocap = int(model.body_mocapid[model.body(HAND).id])
        self._hand_origin = np.zeros(3)
        self._holding = False
        self._pushed = False
        self._contacts = WheelContacts([0.0, 0.0], [0.0, 0.0], [0.0] * 6, [0.0] * 6)
        mujoco.mj_forward(model, self.data)  # every pose, before the robot is placed
        # Every contact has the wheels' condim: normal only, or normal and two tangents,
        # which an elliptic cone's constraint forces are directly.
        self._normal_only = params.mujoco.condim == 1
        self._direct_forces = params.mujoco.cone == "elliptic"
        self._buffer = np.zeros(6)

    @override
    def place(
        self, base_position: Vector3, base_orientation: Quaternion, joint_positions: list[float]
    ) -> None:
        model, data = self.model, self.data
        mujoco.mj_resetData(model, data)
        x, y, z, w = base_orientation
        data.qpos[:7] = [*base_position, w, x, y, z]
        data.qpos[self._qpos_joints] = joint_positions
        mujoco.mj_forward(model, data)

    @override
    def state(self) -> TrueState:
        data = self.data
        qpos, qvel = data.qpos.tolist(), data.qvel.tolist()
        px, py, pz, w, x, y, z = qpos[:7]
        vx, vy, vz, lx, ly, lz = qvel[:6]
        r = data.xmat[self._base].tolist()  # row-major, base to world
        return TrueState(
            tuple([qpos[i] for i in self._qpos_joints]),
            tuple([qvel[i] for i in self._qvel_joints]),
            (px, py, pz),
            (x, y, z, w),
            (vx, vy, vz),
            (
                r[0] * lx + r[1] * ly + r[2] * lz,
                r[3] * lx + r[4] * ly + r[5] * lz,
                r[6] * lx + r[7] * ly + r[8] * lz,
            ),
        )

    @override
    def step(self, joint_torques: tuple[float, ...]) -> None:
        model, data = self.model, self.data
        data.ctrl[:] = joint_torques
        start = time.perf_counter()
        mujoco.mj_step2(model, data)
        self.physics_seconds += time.perf_counter() - start
        if self._pushed:
            data.xfrc_applied[self._base] = 0.0
            self._pushed = False
        self._contacts = self._read_contacts()
        start = time.perf_counter()
        mujoco.mj_step1(model, data)
        self.physics_seconds += time.perf_counter() - start

    def _read_contacts(self) -> WheelContacts:
        """The wheels' contacts from MuJoCo's contact list and constraint forces.

        A contact's frame has the normal first, pointing from its first geom
        to its second, then the two tangents; the force (normal, tangents)
        acts on the second geom. With an elliptic cone it is the constraint
        force itself; with a pyramidal one ``mj_contactForce`` converts it.
        """
        normal = [0.0, 0.0]
        touch = [0.0, 0.0]
        force = [0.0] * 6
        point = [0.0] * 6
        data = self.data
        if data.ncon == 0:
            return WheelContacts(normal, touch, force, point)
        contact = data.contact
        efc = data.efc_force.tolist()
        side_of, grounds, direct = self._side, self._grounds, self._direct_forces
        for index, ((geom1, geom2), frame, position, address) in enumerate(
            zip(
                contact.geom.tolist(),
                contact.frame.tolist(),
                contact.pos.tolist(),
                contact.efc_address.tolist(),
                strict=True,
            )
        ):
            if geom1 in grounds:
                side, sign = side_of.get(geom2), 1.0
            elif geom2 in grounds:
                side, sign = side_of.get(geom1), -1.0
            else:
                continue
            if side is None or address < 0:
                continue
            if self._normal_only:
                n, f1, f2 = efc[address], 0.0, 0.0
            elif direct:
                n, f1, f2 = efc[address], efc[address + 1], efc[address + 2]
            else:
                mujoco.mj_contactForce(self.model, data, index, self._buffer)
                n, f1, f2 = self._buffer[:3].tolist()
            normal[side] += n
            touch[side] = 1.0
            base = 3 * side
            n, f1, f2 = sign * n, sign * f1, sign * f2
            force[base] += n * frame[0] + f1 * frame[3] + f2 * frame[6]
            force[base + 1] += n * frame[1] + f1 * frame[4] + f2 * frame[7]
            force[base + 2] += n * frame[2] + f1 * frame[5] + f2 * frame[8]
            weight = abs(n)
            point[base] += weight * position[0]
            point[base + 1] += weight * position[1]
            point[base + 2] += weight * position[2]
        for side in (0, 1):
            total = normal[side]
            if total > 0.0:
                base = 3 * side
                point[base] /= total
                point[base + 1] /= total
                point[base + 2] /= total
        return WheelContacts(normal, touch, force, point)

    @override
    def contacts(self) -> WheelContacts:
        return self._contacts

    @override
    def wheel_centres(self) -> tuple[Vector3, Vector3]:
        xpos = self.data.xpos
        left, right = self._wheel_bodies
        return tuple(xpos[left].tolist()), tuple(xpos[right].tolist())

    @override
    def push(self, force: Vector3) -> None:
        self.data.xfrc_applied[self._base, :3] = force
        self._pushed = True

    @override
    def hold(self, forward: float, up: float) -> None:
        data = self.data
        if not self._holding:
            self._hand_origin = data.xpos[self._base].copy()
            data.mocap_quat[self._hand_mocap] = data.xquat[self._base]
            data.eq_active[0] = 1
            self._holding = True
        data.mocap_pos[self._hand_mocap] = self._hand_origin + np.array((forward, 0.0, up))

    @override
    def release(self) -> None:
        if self._holding:
            self.data.eq_active[0] = 0
            self._holding = False

    def close(self) -> None:
        """Nothing to free: the model and data go with the object."""


def ground_error(backend: MujocoBackend, terrain: Terrain, x: np.ndarray, y: np.ndarray) -> float:
    """Largest |z - h(x, y)| [m] of the ground MuJoCo's rays hit, straight down at each (x, y).

    The ground the wheels meet, against the terrain's height function.
    """
    groups = np.zeros(6, dtype=np.uint8)
    groups[GROUND_GROUP] = 1
    down = np.array([0.0, 0.0, -1.0])
    hit = np.zeros(1, dtype=np.int32)
    errors = []
    for px, py in zip(np.ravel(x), np.ravel(y), strict=True):
        top = float(terrain.height(px, py)) + 1.0
        distance = mujoco.mj_ray(
            backend.model, backend.data, np.array([px, py, top]), down, groups, 1, -1, hit
        )
        if distance < 0.0:
            return math.inf
        errors.append(abs(1.0 - distance))
    return float(max(errors))
