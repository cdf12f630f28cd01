"""The URDF in yourdfpy and PyBullet, cross-checked against Pinocchio."""

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest
import yourdfpy

from sim.pybullet_robot import load_pybullet_robot
from wbr_dyn import UrdfError, default_urdf_path
from wbr_dyn.model.leg_validation import random_configuration

FRAMES = ("imu", "left_hip", "right_hip", "left_wheel_center", "right_wheel_center")


@pytest.fixture
def bullet():
    client = p.connect(p.DIRECT)
    yield client
    p.disconnect(client)


def _urdf_angles(robot, q):
    """URDF joint angles by name (hip and knee) from a Pinocchio configuration."""
    return {
        f"{side}_{part}_joint": float(q[getattr(leg, f"{part}_q_index")])
        for side, leg in robot.legs.items()
        for part in ("hip", "knee")
    }


def test_yourdfpy_validates_and_agrees_with_pinocchio(robot):
    urdf = yourdfpy.URDF.load(str(default_urdf_path()))
    assert urdf.validate()
    assert sorted(urdf.actuated_joint_names) == sorted(robot.joint_names())
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = random_configuration(robot, rng)
        q[:7] = pin.neutral(model)[:7]  # yourdfpy has a fixed root
        pin.framesForwardKinematics(model, data, q)
        angles = _urdf_angles(robot, q)
        urdf.update_cfg({**angles, "left_wheel_joint": 0.0, "right_wheel_joint": 0.0})
        for frame in FRAMES:
            transform = urdf.get_transform(frame, "body")
            np.testing.assert_allclose(
                transform[:3, 3], data.oMf[model.getFrameId(frame)].translation, atol=1e-12
            )


def test_pybullet_loads_masses_inertias_and_limits(robot, bullet):
    loaded = load_pybullet_robot(bullet, default_urdf_path())
    assert loaded.movable_joints() == robot.joint_names()
    masses = [
        p.getDynamicsInfo(loaded.body_id, i, physicsClientId=bullet)[0]
        for i in loaded.link_index.values()
    ]
    assert sum(masses) == pytest.approx(robot.parameters.total_mass, abs=1e-9)
    # With URDF_USE_INERTIA_FROM_FILE the base keeps the URDF's principal moments.
    body_inertia = robot.model.inertias[1].inertia
    principal = p.getDynamicsInfo(loaded.body_id, -1, physicsClientId=bullet)[2]
    np.testing.assert_allclose(
        sorted(principal), sorted(np.linalg.eigvalsh(body_inertia)), atol=1e-9
    )
    for name in robot.joint_names():
        info = p.getJointInfo(loaded.body_id, loaded.joint_index[name], physicsClientId=bullet)
        joint_id = robot.model.getJointId(name)
        v_index = robot.model.joints[joint_id].idx_v
        assert info[10] == pytest.approx(robot.model.effortLimit[v_index])
        assert info[11] == pytest.approx(robot.model.velocityLimit[v_index])
        if "wheel" not in name:
            q_index = robot.model.joints[joint_id].idx_q
            assert (info[8], info[9]) == pytest.approx(
                (robot.model.lowerPositionLimit[q_index], robot.model.upperPositionLimit[q_index])
            )


@pytest.mark.parametrize("disable_motors", [True, False])
def test_pybullet_velocity_motors_are_off(bullet, disable_motors):
    """A spinning wheel keeps spinning; PyBullet's default motor would brake it.

    No gravity, no contact, link damping off: an axisymmetric wheel on a free
    base keeps its speed exactly.
    """
    if disable_motors:
        loaded = load_pybullet_robot(bullet, default_urdf_path())
        body, wheel = loaded.body_id, loaded.joint_index["left_wheel_joint"]
    else:  # the reference: a plain loadURDF keeps the default velocity motors
        body = p.loadURDF(
            str(default_urdf_path()), flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=bullet
        )
        wheel = 4
    p.resetJointState(body, wheel, 0.0, targetVelocity=5.0, physicsClientId=bullet)
    for _ in range(100):
        p.stepSimulation(physicsClientId=bullet)
    velocity = p.getJointState(body, wheel, physicsClientId=bullet)[1]
    if disable_motors:
        assert velocity == pytest.approx(5.0, rel=1e-9)
    else:
        assert abs(velocity) < 0.5


def test_pybullet_kinematics_agree_with_pinocchio(robot, bullet):
    loaded = load_pybullet_robot(bullet, default_urdf_path())
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(6)
    for _ in range(10):
        q = random_configuration(robot, rng)
        loaded.set_base_pose(tuple(q[:3]), tuple(q[3:7]))
        # PyBullet's transform helpers round to single precision (~1e-7).
        position, orientation = loaded.base_pose()
        np.testing.assert_allclose(position, q[:3], atol=1e-6)
        np.testing.assert_allclose(np.abs(np.dot(orientation, q[3:7])), 1.0, atol=1e-6)
        for name, angle in _urdf_angles(robot, q).items():
            p.resetJointState(
                loaded.body_id, loaded.joint_index[name], angle, physicsClientId=bullet
            )
        pin.framesForwardKinematics(model, data, q)
        for frame in FRAMES:
            state = p.getLinkState(
                loaded.body_id,
                loaded.link_index[frame],
                computeForwardKinematics=True,
                physicsClientId=bullet,
            )
            np.testing.assert_allclose(
                state[4], data.oMf[model.getFrameId(frame)].translation, atol=1e-6
            )


def test_pybullet_missing_file_is_a_urdf_error(bullet, tmp_path):
    with pytest.raises(UrdfError, match="not found"):
        load_pybullet_robot(bullet, tmp_path / "absent.urdf")
