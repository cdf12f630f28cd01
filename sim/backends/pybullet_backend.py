"""PyBullet behind the simulator interface (``backend``)."""

import time
from importlib import metadata

import pybullet as p
from typing_extensions import override

from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.terrain.kinds import Terrain

from ..world_parameters import WorldParameters
from .backend import Quaternion, SimulatorBackend, TrueState, Vector3, WheelContacts
from .pybullet_world import create_world

_HAND_FORCE = 2000.0  # [N] the most the lifting hand's constraint pulls with


class PyBulletBackend(SimulatorBackend):
    """A PyBullet client with its world (``pybullet_world``).

    PyBullet keeps a base at its inertial frame (CoM and principal axes); the
    state is turned into the link frame's here.
    """

    engine = "pybullet"

    def __init__(
        self, robot: RobotModel, terrain: Terrain, params: WorldParameters, gui: bool = False
    ) -> None:
        self.version = metadata.version("pybullet")
        self.world = create_world(robot, terrain, params, gui=gui)
        self.ground_kind = self.world.ground_shape
        self.physics_seconds = 0.0
        bullet = self.world.robot
        self._robot = bullet
        self._client = bullet.client
        self._body = bullet.body_id
        self._joints = [bullet.joint_index[name] for name in robot.joint_names()]
        self._left_wheel = self.world.wheel_links["left"]
        self._grounds = frozenset(self.world.ground_ids)
        self._friction_sign = self.world.friction_sign
        # The wheel joints' child links: their frames' origins are the axles.
        self._wheel_centres = [
            bullet.joint_index[robot.description.legs[side].wheel] for side in ("left", "right")
        ]
        self._inertial_inverse = p.invertTransform(*bullet.base_inertial_offset)
        self._push: Vector3 | None = None
        self._hand: int | None = None
        self._hand_origin: Vector3 = (0.0, 0.0, 0.0)

    @override
    def place(
        self, base_position: Vector3, base_orientation: Quaternion, joint_positions: list[float]
    ) -> None:
        client, body = self._client, self._body
        self._robot.set_base_pose(base_position, base_orientation)
        for index, angle in zip(self._joints, joint_positions, strict=True):
            p.resetJointState(body, index, angle, 0.0, physicsClientId=client)
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=client)

    @override
    def state(self) -> TrueState:
        client, body = self._client, self._body
        fields = tuple(
            zip(*p.getJointStates(body, self._joints, physicsClientId=client), strict=True)
        )
        com, orientation = p.getBasePositionAndOrientation(body, physicsClientId=client)
        linear, angular = p.getBaseVelocity(body, physicsClientId=client)
        position, orientation = p.multiplyTransforms(com, orientation, *self._inertial_inverse)
        wx, wy, wz = angular
        rx, ry, rz = position[0] - com[0], position[1] - com[1], position[2] - com[2]
        velocity = (
            linear[0] + wy * rz - wz * ry,
            linear[1] + wz * rx - wx * rz,
            linear[2] + wx * ry - wy * rx,
        )
        return TrueState(fields[0], fields[1], position, orientation, velocity, angular)

    @override
    def step(self, joint_torques: tuple[float, ...]) -> None:
        client, body = self._client, self._body
        p.setJointMotorControlArray(
            body, self._joints, p.TORQUE_CONTROL, forces=joint_torques, physicsClientId=client
        )
        if self._push is not None:
            com = p.getBasePositionAndOrientation(body, physicsClientId=client)[0]
            p.applyExternalForce(body, -1, self._push, com, p.WORLD_FRAME, physicsClientId=client)
            self._push = None
        start = time.perf_counter()
        p.stepSimulation(physicsClientId=client)
        self.physics_seconds += time.perf_counter() - start

    @override
    def contacts(self) -> WheelContacts:
        normal = [0.0, 0.0]
        touch = [0.0, 0.0]
        force = [0.0] * 6
        point = [0.0] * 6
        left_wheel, grounds, sign = self._left_wheel, self._grounds, self._friction_sign
        for contact in p.getContactPoints(self._body, physicsClientId=self._client):
            if contact[2] not in grounds:
                continue
            side = 0 if contact[3] in left_wheel else 1  # only the wheels touch the ground
            n = contact[9]
            f1, f2 = sign * contact[10], sign * contact[12]
            (nx, ny, nz), (sx, sy, sz), (tx, ty, tz) = contact[7], contact[11], contact[13]
            normal[side] += n
            touch[side] = 1.0
            base = 3 * side
            force[base] += n * nx + f1 * sx + f2 * tx
            force[base + 1] += n * ny + f1 * sy + f2 * ty
            force[base + 2] += n * nz + f1 * sz + f2 * tz
            px, py, pz = contact[6]
            point[base] += n * px
            point[base + 1] += n * py
            point[base + 2] += n * pz
        for side in (0, 1):
            if normal[side] > 0.0:
                base = 3 * side
                for axis in (0, 1, 2):
                    point[base + axis] /= normal[side]
        return WheelContacts(normal, touch, force, point)

    @override
    def wheel_centres(self) -> tuple[Vector3, Vector3]:
        states = p.getLinkStates(self._body, self._wheel_centres, physicsClientId=self._client)
        return states[0][4], states[1][4]

    @override
    def push(self, force: Vector3) -> None:
        self._push = force

    @override
    def hold(self, forward: float, up: float) -> None:
        client, body = self._client, self._body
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
        p.changeConstraint(
            self._hand, (x + forward, y, z + up), maxForce=_HAND_FORCE, physicsClientId=client
        )

    @override
    def release(self) -> None:
        if self._hand is not None:
            p.removeConstraint(self._hand, physicsClientId=self._client)
            self._hand = None

    @override
    def close(self) -> None:
        self.world.close()
