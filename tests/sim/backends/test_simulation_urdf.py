"""The URDF the engine loads, against the robot's own and Pinocchio's reading of it."""

import xml.etree.ElementTree as ET

import pinocchio as pin
import pytest

from sim.backends.simulation_urdf import simulation_urdf
from sim.runner import run
from wbr_dyn import UrdfError, load_robot_model
from wbr_dyn.paths import default_urdf_path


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
    shape, a sphere of the wheel radius; no other link keeps one (nothing else
    touches the ground in either engine), and no link keeps a visual."""
    robot = any_robot
    path, turning = simulation_urdf(robot, "sphere", tmp_path)
    prepared = ET.parse(path).getroot()
    for side in ("left", "right"):
        assert set(turning[side]) == _wheel_bodies(robot, side)
        shapes = [shape for link in turning[side] for shape in _collisions(prepared, link)]
        assert [shape.tag for shape in shapes] == ["sphere"]
        assert float(shapes[0].get("radius")) == pytest.approx(robot.parameters.wheel_radius)
    wheels = set(turning["left"]) | set(turning["right"])
    for link in prepared.iter("link"):
        if link.get("name") not in wheels:
            assert _collisions(prepared, link.get("name")) == []
    assert not list(prepared.iter("visual"))


def test_cylinder_wheels_keep_their_urdf_collisions(robot, tmp_path):
    path, turning = simulation_urdf(robot, "cylinder", tmp_path)
    prepared = ET.parse(path).getroot()
    original = ET.parse(robot.urdf_path).getroot()
    for name in turning["left"] + turning["right"]:
        assert [s.tag for s in _collisions(prepared, name)] == [
            s.tag for s in _collisions(original, name)
        ]


def test_package_meshes_become_existing_files(upkie, tmp_path):
    """Upkie's package://upkie_description/... meshes (its visuals, kept for a window),
    resolved for the copy written elsewhere: every one an absolute path to a file."""
    original = ET.parse(upkie.urdf_path).getroot()
    assert any(m.get("filename").startswith("package://") for m in original.iter("mesh"))
    path, _ = simulation_urdf(upkie, "sphere", tmp_path, visuals=True)
    meshes = list(ET.parse(path).getroot().iter("mesh"))
    assert meshes
    for mesh in meshes:
        filename = mesh.get("filename")
        assert not filename.startswith("package://")
        assert (tmp_path / filename).is_file() and filename.startswith("/")


def test_a_missing_collision_mesh_is_named_before_an_engine_loads_it(modified_urdf, tmp_path):
    mesh = '<collision><geometry><mesh filename="meshes/gone.stl"/></geometry></collision>'
    urdf = modified_urdf(('<link name="left_wheel">', '<link name="left_wheel">' + mesh))
    with pytest.raises(UrdfError, match="put the mesh where the URDF names it, or state"):
        load_robot_model(urdf)  # Pinocchio reads the wheel radius off the collisions
    description = tmp_path / "roles.toml"  # so the description states it
    roles = default_urdf_path().with_suffix(".toml").read_text()
    description.write_text("wheel_radius = 0.0935\n" + roles)
    robot = load_robot_model(urdf, description)
    with pytest.raises(UrdfError, match=r"link 'left_wheel' has a collision mesh 'meshes/gone"):
        simulation_urdf(robot, "cylinder", tmp_path)


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_a_robot_whose_visual_meshes_are_missing_runs_headless(upkie_urdf, tmp_path, simulator):
    copy = tmp_path / "upkie.urdf"  # away from its package: none of its meshes is found
    copy.write_text(upkie_urdf.read_text())
    robot = load_robot_model(copy)
    log = run("flat", "baseline", {"scenario.duration": 0.2, "world.simulator": simulator}, robot)
    assert log.status == "completed"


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
