"""The roles read from the kinematic tree, against the ones a description file names."""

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
