"""The roles read from the kinematic tree, against the ones a description file names."""

import os
import subprocess
import sys

import pytest

from wbr_dyn import UrdfError, load_robot_model

IMU = """  <link name="imu">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <joint name="imu_frame" type="fixed">
    <parent link="body"/>
    <child link="imu"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
"""
RIGHT_HIP = '<child link="right_hip"/>\n    <origin xyz="0 -0.18755 0"'


def test_the_tree_gives_the_roles_diablos_description_file_names(modified_urdf):
    """The shipped URDF alone (no description beside it): each leg's hip, knee and wheel
    as urdf/diablo.toml names them, the body the tree's root, the IMU its link."""
    named = load_robot_model().description
    inferred = load_robot_model(modified_urdf()).description
    assert inferred.source == "the kinematic tree" != named.source
    assert inferred.legs == named.legs
    assert (inferred.body, inferred.imu, inferred.name) == ("body", "imu", "modified")


def test_upkies_tree_gives_each_side_its_named_joints(upkie):
    """Upkie ships no description: the tree puts the joints its URDF names left_* on
    the left (the hip at +y), right_* on the right."""
    description = upkie.description
    assert description.source == "the kinematic tree"
    for side, roles in description.legs.items():
        assert (roles.hip, roles.knee, roles.wheel) == tuple(
            f"{side}_{role}" for role in ("hip", "knee", "wheel")
        )
    assert (description.body, description.imu) == ("base", "imu")


def test_without_an_imu_link_the_imu_is_the_body(modified_urdf):
    description = load_robot_model(modified_urdf((IMU, ""))).description
    assert description.imu == description.body == "body"


def test_both_hips_on_one_side_are_refused_naming_the_urdf(modified_urdf):
    path = modified_urdf((RIGHT_HIP, RIGHT_HIP.replace("-0.18755", "0.18755")))
    with pytest.raises(UrdfError, match="both legs' hips are on the left") as info:
        load_robot_model(path)
    assert f"URDF {path}:" in str(info.value)
    assert str(path.with_suffix(".toml")) in str(info.value)  # where to name them instead


LEGS = (
    '[left]\nhip = "left_hip_joint"\nknee = "left_knee_joint"\nwheel = "left_wheel_joint"\n'
    '[right]\nhip = "right_hip_joint"\nknee = "right_knee_joint"\nwheel = "right_wheel_joint"\n'
)


def test_a_description_files_defaults_and_settings(modified_urdf):
    """Without a name the URDF's stem names the robot, the body is the tree's root, the
    knee branch 0 and the wheel radius 0 (the URDF's cylinder); each setting given is
    read as written, both actuator torques among them."""
    path = modified_urdf()
    path.with_suffix(".toml").write_text(LEGS)
    bare = load_robot_model(path).description
    assert (bare.name, bare.body, bare.imu) == ("modified", "body", "imu")
    assert (bare.knee_branch, bare.wheel_radius) == (0, 0.0)
    assert bare.source == str(path.with_suffix(".toml"))
    path.with_suffix(".toml").write_text(
        'name = "mine"\nknee_branch = -1\nwheel_radius = 0.1\n'
        + LEGS
        + '[actuators]\nwheel_stator = "shank"\nleg_continuous_torque = 0.5\n'
        + "wheel_continuous_torque = 3\n"
    )
    given = load_robot_model(path).description
    assert (given.name, given.knee_branch, given.wheel_radius) == ("mine", -1, 0.1)
    assert (given.wheel_stator, given.leg_continuous_torque) == ("shank", 0.5)
    assert given.wheel_continuous_torque == 3.0


def test_an_explicit_description_is_read_instead_of_the_one_beside_the_urdf(
    modified_urdf, tmp_path
):
    path = modified_urdf()
    path.with_suffix(".toml").write_text('name = "beside"\n' + LEGS)
    elsewhere = tmp_path / "elsewhere.toml"
    elsewhere.write_text('name = "elsewhere"\n' + LEGS)
    assert load_robot_model(path).description.name == "beside"
    assert load_robot_model(path, elsewhere).description.name == "elsewhere"


def test_files_with_non_ascii_text_load_under_an_ascii_locale(modified_urdf):
    """A URDF and a description whose comments are not ASCII are read as UTF-8 whatever
    the locale: in-process, and in a process whose locale is plain ASCII (C, neither
    coerced nor in UTF-8 mode), where the platform's default encoding would fail."""
    path = modified_urdf(("DIABLO-class", "DIABLO-class (Direct Drive Tech., Zhōngguó)"))
    path.with_suffix(".toml").write_text("# rôles\n" + LEGS, encoding="utf-8")
    robot = load_robot_model(path)
    assert robot.body_corners().shape[1] == 3
    script = (
        "import sys; from wbr_dyn import load_robot_model; "
        "robot = load_robot_model(sys.argv[1]); robot.body_corners(); "
        "print(robot.description.source)"
    )
    ascii_locale = {"LC_ALL": "C", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0"}
    done = subprocess.run(
        [sys.executable, "-c", script, str(path)],
        env={**os.environ, **ascii_locale},
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(path.with_suffix(".toml"))


def test_a_movable_joint_that_is_no_leg_is_refused_wherever_the_tree_puts_it(head_pan_urdf):
    """A head that pans on the body, its joint the tree's first: three chains from the
    body, one of them a single joint, so not a serial-leg biped (the roles are named in a
    description file instead)."""
    path = head_pan_urdf
    with pytest.raises(UrdfError, match=r"not a serial-leg wheeled biped.*\['head_pan'\]"):
        load_robot_model(path)
