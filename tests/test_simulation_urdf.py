"""The URDF the engine loads, against the robot's own and Pinocchio's reading of it."""

import xml.etree.ElementTree as ET

import pinocchio as pin
import pytest

from sim.backends.simulation_urdf import simulation_urdf
from wbr_dyn import UrdfError, load_robot_model


def _collisions(root: ET.Element, link: str) -> list[ET.Element]:
    element = next(e for e in root.iter("link") if e.get("name") == link)
    return [c.find("geometry")[0] for c in element.iter("collision")]


def _wheel_bodies(robot, side: str) -> set[str]:
    """Pinocchio's bodies on the wheel joint: its child and the links fixed to it."""
    joint = robot.legs[side].wheel_joint_id
    return {
        frame.name
        for frame in robot.model.frames
        if frame.parentJoint == joint and frame.type == pin.FrameType.BODY
    }


def test_each_wheel_touches_with_one_sphere_of_its_radius(any_robot, tmp_path):
    """The wheel's links (Pinocchio's bodies on the wheel joint) keep one collision
    shape, a sphere of the wheel radius; every other link keeps its own."""
    robot = any_robot
    path, turning = simulation_urdf(robot, "sphere", tmp_path)
    prepared = ET.parse(path).getroot()
    original = ET.parse(robot.urdf_path).getroot()
    for side in ("left", "right"):
        assert set(turning[side]) == _wheel_bodies(robot, side)
        shapes = [shape for link in turning[side] for shape in _collisions(prepared, link)]
        assert [shape.tag for shape in shapes] == ["sphere"]
        assert float(shapes[0].get("radius")) == pytest.approx(robot.parameters.wheel_radius)
    wheels = set(turning["left"]) | set(turning["right"])
    for link in original.iter("link"):
        name = link.get("name")
        if name not in wheels:
            before = [shape.tag for shape in _collisions(original, name)]
            assert [shape.tag for shape in _collisions(prepared, name)] == before


def test_cylinder_wheels_keep_the_urdf_collisions(robot, tmp_path):
    path, _ = simulation_urdf(robot, "cylinder", tmp_path)
    prepared = ET.parse(path).getroot()
    original = ET.parse(robot.urdf_path).getroot()
    for link in original.iter("link"):
        name = link.get("name")
        assert [s.tag for s in _collisions(prepared, name)] == [
            s.tag for s in _collisions(original, name)
        ]


def test_package_meshes_become_existing_files(upkie, tmp_path):
    """Upkie's package://upkie_description/... meshes, resolved for the copy written
    elsewhere: every one an absolute path to a file that exists."""
    original = ET.parse(upkie.urdf_path).getroot()
    assert any(m.get("filename").startswith("package://") for m in original.iter("mesh"))
    path, _ = simulation_urdf(upkie, "sphere", tmp_path)
    for mesh in ET.parse(path).getroot().iter("mesh"):
        filename = mesh.get("filename")
        assert not filename.startswith("package://")
        assert (tmp_path / filename).is_file() and filename.startswith("/")


def test_a_wheel_with_two_tyre_cylinders_is_refused(modified_urdf, tmp_path):
    tyre = '<geometry><cylinder radius="0.0935" length="0.052"/></geometry>'
    urdf = modified_urdf(
        (
            '<link name="left_wheel">',
            '<link name="left_wheel"><collision>' + tyre + "</collision>",
        )
    )
    robot = load_robot_model(urdf)
    with pytest.raises(UrdfError, match=r"expected one collision cylinder .* found 2"):
        simulation_urdf(robot, "sphere", tmp_path)


@pytest.mark.parametrize("share", [-0.3, 0.3])
def test_a_payload_changes_the_body_link_alone_as_pinocchio_reads_it(any_robot, share, tmp_path):
    """Pinocchio's reading of the prepared URDF: the total mass grows by the share of
    the body link's mass (the URDF's), every joint below the body keeps its own."""
    robot = any_robot
    path, _ = simulation_urdf(robot, "sphere", tmp_path, payload_share=share)
    loaded = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    original = ET.parse(robot.urdf_path).getroot()
    body = next(e for e in original.iter("link") if e.get("name") == robot.description.body)
    body_mass = float(body.find("inertial/mass").get("value"))
    assert pin.computeTotalMass(loaded) == pytest.approx(
        pin.computeTotalMass(robot.model) + share * body_mass, rel=1e-9
    )
    for index in range(2, robot.model.njoints):
        assert loaded.inertias[index].mass == pytest.approx(robot.model.inertias[index].mass)
