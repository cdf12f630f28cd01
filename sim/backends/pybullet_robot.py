"""Loading a wbr-dyn URDF into PyBullet with the settings the model needs."""

from dataclasses import dataclass
from pathlib import Path

import pybullet as p

from wbr_dyn.exceptions import UrdfError

# URDF_USE_INERTIA_FROM_FILE: without it PyBullet recomputes every inertia
# tensor from the collision shapes and ignores the URDF's.
LOAD_FLAGS = p.URDF_USE_INERTIA_FROM_FILE


Vector3 = tuple[float, float, float]
Quaternion = tuple[float, float, float, float]  # x, y, z, w


@dataclass(frozen=True)
class PyBulletRobot:
    """A robot in a PyBullet world: its body id and its links and joints by name.

    PyBullet places a base by its inertial frame (CoM and principal axes), not
    by its URDF link frame; :meth:`set_base_pose` and :meth:`base_pose` work
    with the link frame, as Pinocchio and the URDF do.
    """

    client: int
    body_id: int
    joint_index: dict[str, int]  # every joint, fixed ones included
    link_index: dict[str, int]  # child link of each joint; the base is -1
    base_inertial_offset: tuple[Vector3, Quaternion]  # inertial frame in the link frame

    def set_base_pose(self, position: Vector3, orientation: Quaternion) -> None:
        """Put the base link frame at ``position`` [m] with ``orientation`` (xyzw)."""
        inertial = p.multiplyTransforms(position, orientation, *self.base_inertial_offset)
        p.resetBasePositionAndOrientation(self.body_id, *inertial, physicsClientId=self.client)

    def base_pose(self) -> tuple[Vector3, Quaternion]:
        """World pose of the base link frame: position [m], orientation (xyzw)."""
        inertial = p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
        offset_inverse = p.invertTransform(*self.base_inertial_offset)
        return p.multiplyTransforms(*inertial, *offset_inverse)

    def movable_joints(self) -> list[str]:
        """Names of the revolute and continuous joints, in PyBullet's order."""
        return [
            name
            for name, index in self.joint_index.items()
            if p.getJointInfo(self.body_id, index, physicsClientId=self.client)[2]
            == p.JOINT_REVOLUTE
        ]


def load_pybullet_robot(
    client: int,
    urdf_path: Path,
    base_position: tuple[float, float, float] = (0.0, 0.0, 0.0),
    base_orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0),
) -> PyBulletRobot:
    """Load ``urdf_path`` with inertias from the file, no damping, motors off.

    PyBullet drives every joint with a velocity motor by default; it is
    disabled (zero force) so that torque control sets the joint torques alone.
    It also damps every link's velocity (0.04 by default), a drag the real
    robot does not have; it is set to zero.
    """
    if not Path(urdf_path).is_file():
        raise UrdfError(f"URDF file not found: {urdf_path}")
    try:
        body = p.loadURDF(
            str(urdf_path),
            base_position,
            base_orientation,
            flags=LOAD_FLAGS,
            physicsClientId=client,
        )
    except p.error as exc:
        raise UrdfError(f"PyBullet could not load {urdf_path}: {exc}") from None
    base_name = p.getBodyInfo(body, physicsClientId=client)[0].decode()
    joint_index: dict[str, int] = {}
    link_index = {base_name: -1}
    for index in range(p.getNumJoints(body, physicsClientId=client)):
        info = p.getJointInfo(body, index, physicsClientId=client)
        joint_index[info[1].decode()] = index
        link_index[info[12].decode()] = index
    dynamics = p.getDynamicsInfo(body, -1, physicsClientId=client)
    robot = PyBulletRobot(client, body, joint_index, link_index, (dynamics[3], dynamics[4]))
    robot.set_base_pose(base_position, base_orientation)
    for link in link_index.values():
        p.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=client)
    movable = [robot.joint_index[name] for name in robot.movable_joints()]
    p.setJointMotorControlArray(
        body, movable, p.VELOCITY_CONTROL, forces=[0.0] * len(movable), physicsClientId=client
    )
    return robot
