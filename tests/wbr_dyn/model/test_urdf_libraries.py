"""The URDF in yourdfpy and PyBullet, cross-checked against Pinocchio."""

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest
import yourdfpy

from sim.backends.pybullet_robot import load_pybullet_robot
from wbr_dyn import UrdfError, default_urdf_path
from wbr_dyn.model.leg_validation import random_configuration


@pytest.fixture
def bullet():
    client = p.connect(p.DIRECT)
    yield client
    p.disconnect(client)


def _urdf_angles(robot, q):
    """URDF joint angles by name (hip, knee, wheel) from a Pinocchio configuration."""
    angles = {}
    for side, leg in robot.legs.items():
        roles = robot.description.legs[side]
        angles[roles.hip] = float(q[leg.hip_q_index])
        angles[roles.knee] = float(q[leg.knee_q_index])
        angles[roles.wheel] = 0.0
    return angles


def _leg_links(robot):
    """The links each leg's joints move, by the URDF's names: the child of every
    hip, knee and wheel joint, and the IMU's frame."""
    model = robot.model
    links = [robot.description.imu]
    for roles in robot.description.legs.values():
        for joint in (roles.hip, roles.knee, roles.wheel):
            joint_id = model.getJointId(joint)
            links += [
                frame.name
                for frame in model.frames
                if frame.parentJoint == joint_id and frame.type == pin.FrameType.BODY
            ][:1]
    return links


def test_yourdfpy_validates_and_agrees_with_pinocchio(any_robot):
    """Both robots: every leg joint's child link where yourdfpy's forward kinematics
    puts it, relative to the root link. yourdfpy's strict validation passes DIABLO's
    URDF and finds in Upkie's only what it has: revolute wheels without position
    limits (lower and upper missing, two each)."""
    robot = any_robot
    urdf = yourdfpy.URDF.load(str(robot.urdf_path), load_meshes=False)
    found = []
    valid = urdf.validate(lambda errors: not found.extend(errors) and not errors)
    if robot.name == "upkie":
        assert not valid
        assert sorted(str(error) for error in found) == sorted(
            f"URDFIncompleteError: Tag <limit> of joint is missing attribute '{bound}'."
            for bound in ("lower", "upper", "lower", "upper")
        )
    else:
        assert valid
    assert sorted(urdf.actuated_joint_names) == sorted(robot.joint_names())
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(4)
    links = _leg_links(robot)
    assert len(links) == 7
    for _ in range(10):
        q = random_configuration(robot, rng)
        q[:7] = pin.neutral(model)[:7]  # yourdfpy has a fixed root
        pin.framesForwardKinematics(model, data, q)
        urdf.update_cfg(_urdf_angles(robot, q))
        for link in links:
            transform = urdf.get_transform(link, robot.description.body)
            np.testing.assert_allclose(
                transform[:3, 3], data.oMf[model.getFrameId(link)].translation, atol=1e-12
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


def test_pybullet_kinematics_agree_with_pinocchio(any_robot, bullet):
    robot = any_robot
    loaded = load_pybullet_robot(bullet, robot.urdf_path)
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
        for frame in _leg_links(robot):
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
