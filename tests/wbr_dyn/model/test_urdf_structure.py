"""What wbr-dyn reads from the URDF's XML, against yourdfpy's parse of the same file."""

import pytest
import yourdfpy

from wbr_dyn import default_urdf_path
from wbr_dyn.model.urdf_structure import read_urdf_structure


@pytest.fixture(params=["diablo", "upkie"])
def urdf_path(request, upkie_urdf):
    return default_urdf_path() if request.param == "diablo" else upkie_urdf


def test_links_joints_and_root_are_yourdfpys(urdf_path):
    """The links in the file's order, every joint's type and the one root link (the
    body) are those yourdfpy reads."""
    structure = read_urdf_structure(urdf_path)
    reference = yourdfpy.URDF.load(
        str(urdf_path),
        build_scene_graph=False,
        load_meshes=False,
        build_collision_scene_graph=False,
    )
    assert structure.links == tuple(link.name for link in reference.robot.links)
    assert structure.joint_types == {joint.name: joint.type for joint in reference.robot.joints}
    children = {joint.child for joint in reference.robot.joints}
    assert {structure.root_link} == {link.name for link in reference.robot.links} - children
    assert structure.xml_text == urdf_path.read_text(encoding="utf-8")


def test_a_joint_without_a_type_reads_as_an_empty_type(modified_urdf):
    path = modified_urdf(
        ('<joint name="left_hip_frame" type="fixed">', '<joint name="left_hip_frame">')
    )
    structure = read_urdf_structure(path)
    assert structure.joint_types["left_hip_frame"] == ""
    assert structure.joint_types["right_hip_frame"] == "fixed"
