"""Bad robot descriptions fail with one clear UrdfError naming what is wrong."""

import pytest

from wbr_dyn import UrdfError, load_robot_model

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


def test_missing_joint_lists_what_was_found(modified_urdf):
    path = modified_urdf((KNEE, KNEE.replace("right_knee_joint", "right_elbow")))
    with pytest.raises(UrdfError, match=r"lacks joints \['right_knee_joint'\]") as info:
        load_robot_model(path)
    assert "right_elbow" in str(info.value)


def test_missing_frame(modified_urdf):
    path = modified_urdf(
        ('<link name="imu">', '<link name="camera">'), ('link="imu"', 'link="camera"')
    )
    with pytest.raises(UrdfError, match=r"lacks links \['imu'\]"):
        load_robot_model(path)


def test_wrong_joint_type(modified_urdf):
    path = modified_urdf((KNEE, KNEE.replace("revolute", "prismatic")))
    with pytest.raises(UrdfError, match=r"right_knee_joint .* 'prismatic'; expected 'revolute'"):
        load_robot_model(path)


def test_non_pitch_axis(modified_urdf):
    # The first pitch axis in the file is left_hip_joint's.
    path = modified_urdf(('<axis xyz="0 -1 0"/>', '<axis xyz="1 0 0"/>'), count=1)
    with pytest.raises(UrdfError, match=r"left_hip_joint .* pitch axis"):
        load_robot_model(path)


@pytest.mark.parametrize("mass", ["-1.5", "nan", "heavy"])
def test_bad_mass(modified_urdf, mass):
    path = modified_urdf(('<mass value="2.9494"/>', f'<mass value="{mass}"/>'))
    with pytest.raises(UrdfError, match=f"left_wheel .* mass '{mass}'"):
        load_robot_model(path)


def test_unequal_links(modified_urdf):
    path = modified_urdf(
        ('<origin xyz="0 0 -0.14" rpy="0 0 0"/>', '<origin xyz="0 0 -0.15" rpy="0 0 0"/>')
    )
    with pytest.raises(UrdfError, match="needs equal links"):
        load_robot_model(path)


def test_asymmetric_legs(modified_urdf):
    path = modified_urdf(('<origin xyz="0 -0.0537 -0.14"', '<origin xyz="0 -0.0600 -0.14"'))
    with pytest.raises(UrdfError, match="left and right legs differ"):
        load_robot_model(path)


def test_missing_wheel_cylinder(modified_urdf):
    cylinder = '<geometry><cylinder radius="0.0935" length="0.052"/></geometry>\n    </collision>'
    path = modified_urdf(
        (cylinder, '<geometry><sphere radius="0.0935"/></geometry>\n    </collision>')
    )
    with pytest.raises(UrdfError, match=r"left_wheel .* <cylinder>"):
        load_robot_model(path)
