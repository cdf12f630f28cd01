"""Bad robot descriptions fail with one clear UrdfError naming what is wrong."""

import re

import pytest

from wbr_dyn import UrdfError, default_urdf_path, load_robot_model

KNEE = '<joint name="right_knee_joint" type="revolute">'


def test_missing_file(tmp_path):
    path = tmp_path / "absent.urdf"
    with pytest.raises(UrdfError, match=f"not found: {path}"):
        load_robot_model(path)


def test_directory_is_not_a_file(tmp_path):
    with pytest.raises(UrdfError, match="not found"):
        load_robot_model(tmp_path)


def test_malformed_xml_names_path_and_line(tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text('<robot name="x">\n  <link name="body">\n</robot>\n')
    with pytest.raises(UrdfError, match=r"malformed URDF XML in .*broken.urdf: .*line 3"):
        load_robot_model(path)


def test_not_a_robot(tmp_path):
    path = tmp_path / "world.sdf"
    path.write_text("<sdf/>")
    with pytest.raises(UrdfError, match="root element <sdf>"):
        load_robot_model(path)


def _description(path, text):
    path.with_suffix(".toml").write_text(text)
    return path


LEGS = (
    '[left]\nhip = "left_hip_joint"\nknee = "left_knee_joint"\nwheel = "left_wheel_joint"\n'
    '[right]\nhip = "right_hip_joint"\nknee = "right_knee_joint"\nwheel = "right_wheel_joint"\n'
)

ACTUATORS = LEGS + "[actuators]\n"


def test_a_leg_missing_from_the_tree_names_the_roles_and_what_was_found(modified_urdf):
    """Without its right wheel, the tree has a chain of two joints: not a wheeled biped."""
    text = default_urdf_path().read_text()

    def element(start: str, end: str) -> str:
        begin = text.index(start)
        return text[begin : text.index(end, begin) + len(end)]

    path = modified_urdf(
        (element('<joint name="right_wheel_joint"', "</joint>"), ""),
        (element('<link name="right_wheel">', "</link>"), ""),
    )
    with pytest.raises(UrdfError, match="not a serial-leg wheeled biped") as info:
        load_robot_model(path)
    assert "['right_hip_joint', 'right_knee_joint']" in str(info.value)
    assert "modified.toml" in str(info.value)  # where to name the roles instead


def test_renamed_joints_are_found_from_the_tree(modified_urdf):
    path = modified_urdf((KNEE, KNEE.replace("right_knee_joint", "right_elbow")))
    robot = load_robot_model(path)
    assert robot.description.legs["right"].knee == "right_elbow"
    assert robot.description.source == "the kinematic tree"


def test_a_described_joint_the_urdf_lacks(modified_urdf):
    path = _description(modified_urdf(), LEGS.replace('knee = "right_knee_joint"', 'knee = "x"'))
    where = re.escape(f"URDF {path} (roles from {path.with_suffix('.toml')}) ")
    with pytest.raises(
        UrdfError, match="^" + where + r"lacks the right knee joint 'x'; found joints \["
    ):
        load_robot_model(path)


def test_a_described_imu_the_urdf_lacks(modified_urdf):
    path = _description(modified_urdf(), 'imu = "camera"\n' + LEGS)
    with pytest.raises(UrdfError, match="lacks the IMU frame 'camera'"):
        load_robot_model(path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('colour = "red"\n' + LEGS, r"unknown keys \['colour'\]"),
        (LEGS.split("[right]")[0], r"lacks the \[right\] table"),
        (LEGS.replace('wheel = "left_wheel_joint"', ""), r"missing \['wheel'\]"),
        ("wheel_radius = -1\n" + LEGS, "wheel_radius must be >= 0 m, got -1"),
        ("knee_branch = 2\n" + LEGS, "knee_branch must be -1, 0 or 1, got 2"),
        ('name = "x\n', "malformed robot description"),
        (LEGS.replace("[right]", 'foot = "x"\n[right]'), r"missing \[\], unknown \['foot'\]"),
        ("wheel_radius = true\n" + LEGS, "wheel_radius must be >= 0 m, got True"),
        ('wheel_radius = "5"\n' + LEGS, "wheel_radius must be >= 0 m, got '5'"),
        ("knee_branch = -2\n" + LEGS, "knee_branch must be -1, 0 or 1, got -2"),
        ("knee_branch = true\n" + LEGS, "knee_branch must be -1, 0 or 1, got True"),
        (ACTUATORS + 'wheel_stator = "hub"\n', "must be 'shank' or 'thigh', got 'hub'"),
        (ACTUATORS + "wheel_continuous_torque = 0.0\n", "wheel_continuous_torque must be > 0"),
        (ACTUATORS + "leg_continuous_torque = true\n", "torque must be > 0 N m, got True"),
        (ACTUATORS + 'leg_continuous_torque = "5"\n', "torque must be > 0 N m, got '5'"),
    ],
)
def test_a_malformed_description(modified_urdf, text, message):
    with pytest.raises(UrdfError, match=message):
        load_robot_model(_description(modified_urdf(), text))


def test_an_explicit_description_that_does_not_exist(modified_urdf, tmp_path):
    with pytest.raises(UrdfError, match="robot description not found"):
        load_robot_model(modified_urdf(), tmp_path / "absent.toml")


def test_a_leg_that_is_not_a_chain(modified_urdf):
    """The roles given out of order: the knee is not the hip's child."""
    path = _description(
        modified_urdf(),
        LEGS.replace('hip = "left_hip_joint"\nknee = "left_knee_joint"',
                     'hip = "left_knee_joint"\nknee = "left_hip_joint"'),
    )  # fmt: skip
    with pytest.raises(UrdfError, match="must be a chain body -> left_knee_joint"):
        load_robot_model(path)


def test_wrong_joint_type(modified_urdf):
    path = modified_urdf((KNEE, KNEE.replace("revolute", "prismatic")))
    with pytest.raises(
        UrdfError, match=r"right knee joint right_knee_joint is of type 'prismatic'"
    ):
        load_robot_model(path)


def test_non_pitch_axis(modified_urdf):
    # The first pitch axis in the file is left_hip_joint's.
    path = modified_urdf(('<axis xyz="0 -1 0"/>', '<axis xyz="1 0 0"/>'), count=1)
    with pytest.raises(UrdfError, match=r"left_hip_joint has axis .* pitch axis"):
        load_robot_model(path)


@pytest.mark.parametrize("mass", ["-1.5", "nan", "heavy"])
def test_bad_mass(modified_urdf, mass):
    path = modified_urdf(('<mass value="2.9494"/>', f'<mass value="{mass}"/>'))
    with pytest.raises(UrdfError, match=f"left_wheel .* mass '{mass}'"):
        load_robot_model(path)


def test_a_mass_without_a_value_is_refused_naming_the_link_and_the_file(modified_urdf):
    path = modified_urdf(('<mass value="2.9494"/>', "<mass/>"))
    message = f"link left_wheel in {path} has mass ''; allowed: a finite value >= 0"
    with pytest.raises(UrdfError, match=f"^{re.escape(message)}$"):
        load_robot_model(path)


def test_unequal_links_are_a_planar_leg_too(modified_urdf):
    """Both shanks 1 cm longer: thigh 0.14, shank 0.15 m, and the model holds."""
    path = modified_urdf(
        ("0 0.0537 -0.14", "0 0.0537 -0.15"), ("0 -0.0537 -0.14", "0 -0.0537 -0.15")
    )
    robot = load_robot_model(path)
    assert robot.parameters.thigh_length == pytest.approx(0.14, abs=1e-12)
    assert robot.parameters.shank_length == pytest.approx(0.15, abs=1e-12)


def test_asymmetric_legs(modified_urdf):
    path = modified_urdf(('<origin xyz="0 -0.0537 -0.14"', '<origin xyz="0 -0.0600 -0.14"'))
    with pytest.raises(UrdfError, match="^" + re.escape(f"{path}: left and right legs differ")):
        load_robot_model(path)


def test_missing_wheel_cylinder(modified_urdf):
    cylinder = '<geometry><cylinder radius="0.0935" length="0.052"/></geometry>\n    </collision>'
    path = modified_urdf(
        (cylinder, '<geometry><sphere radius="0.0935"/></geometry>\n    </collision>')
    )
    with pytest.raises(UrdfError, match="no collision cylinder turns with the wheel joint"):
        load_robot_model(path)


def test_a_stated_wheel_radius_needs_no_cylinder(modified_urdf):
    cylinder = '<geometry><cylinder radius="0.0935" length="0.052"/></geometry>\n    </collision>'
    path = modified_urdf(
        (cylinder, '<geometry><sphere radius="0.0935"/></geometry>\n    </collision>')
    )
    robot = load_robot_model(_description(path, "wheel_radius = 0.09\n" + LEGS))
    assert robot.parameters.wheel_radius == 0.09


def test_a_tilted_hip_axis_is_printed_to_six_digits(modified_urdf):
    """An axis (1, 2, 0) / sqrt(5) in the body frame is printed rounded to 6 digits."""
    path = modified_urdf(('<axis xyz="0 -1 0"/>', '<axis xyz="1 2 0"/>'), count=1)
    with pytest.raises(
        UrdfError, match=re.escape("has axis [0.447214, 0.894427, 0.0] in the body")
    ):
        load_robot_model(path)
