"""The URDF the physics engine loads: the robot's own, prepared for clean wheel contact.

From the robot's URDF and its roles (:class:`~wbr_dyn.model.robot_model.RobotModel`):

- each wheel's collision cylinder of the wheel's radius becomes a sphere of
  that radius (``wheel_shape = "sphere"``, the default; see ``world``), and
  the wheel's other collision shapes (hubs, rotors inside the tyre) are
  dropped, so each wheel touches the ground with one shape;
- only the wheels keep collision shapes, and the visual shapes are dropped
  unless a window shows them; the meshes left become absolute paths (a
  ``package://NAME/...`` one found below the URDF's package folders), since
  the prepared file is written to a temporary folder, and a missing one is
  named before an engine loads it;
- with a payload (``world.payload_share``), the body link's mass and
  rotational inertia are times (1 + share), its centre of mass where it was:
  a load the controllers, which read the robot's own URDF, do not know of.

It also gives, per side, the links that turn with each wheel (the wheel
joint's child and the links fixed to it): the links whose contacts are the
wheel's.
"""

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from wbr_dyn.exceptions import UrdfError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.paths import package_folders


def wheel_links(root: ET.Element, wheel_joint: str) -> list[str]:
    """The links that turn with the wheel: the joint's child and what is fixed to it."""
    joints = list(root.iter("joint"))
    child = next(
        (_child(j, "child").get("link") for j in joints if j.get("name") == wheel_joint), None
    )
    if child is None:
        raise UrdfError(f"no wheel joint {wheel_joint!r} in the URDF")
    links, frontier = [child], [child]
    while frontier:
        parent = frontier.pop()
        for joint in joints:
            if joint.get("type") == "fixed" and _child(joint, "parent").get("link") == parent:
                name = str(_child(joint, "child").get("link"))
                links.append(name)
                frontier.append(name)
    return links


def _resolve_meshes(root: ET.Element, urdf_path: Path) -> None:
    """Every mesh the engine will load as an absolute path.

    ``package://NAME/rest`` the first existing NAME/rest below the URDF's package folders
    (``wbr_dyn.paths.package_folders``, as Pinocchio is given them), a relative path from the URDF's
    folder. A :class:`UrdfError` names a mesh that is not there, before an engine is asked to load
    it.
    """
    folders = package_folders(urdf_path)
    for link in root.iter("link"):
        for element in link:
            mesh = element.find("geometry/mesh")
            if mesh is None:
                continue
            filename = mesh.get("filename", "")
            if filename.startswith("package://"):
                relative = filename[len("package://") :]
                candidates = [folder / relative for folder in folders]
            else:
                plain = Path(filename.removeprefix("file://"))
                candidates = [plain if plain.is_absolute() else urdf_path.parent / plain]
            found = next((path for path in candidates if path.is_file()), None)
            if found is None:
                raise UrdfError(
                    f"{urdf_path}: link {link.get('name')!r} has a {element.tag} mesh "
                    f"{filename!r} that is not there (looked for {candidates[0]}"
                    f"{' and above' if len(candidates) > 1 else ''}): put the robot's "
                    "meshes where its URDF names them"
                )
            mesh.set("filename", str(found))


def _child(element: ET.Element, tag: str) -> ET.Element:
    """``element``'s child ``tag``, which the URDF's structure check has found there."""
    child = element.find(tag)
    if child is None:
        raise UrdfError(f"a URDF <{element.tag}> without its <{tag}>")
    return child


def _add_payload(body: ET.Element, share: float, source: Path) -> None:
    """The body link's mass and inertia times (1 + ``share``)."""
    inertial = body.find("inertial")
    mass = inertial.find("mass") if inertial is not None else None
    if mass is None:
        raise UrdfError(f"{source}: the body link {body.get('name')!r} has no mass for a payload")
    factor = 1.0 + share
    mass.set("value", repr(float(mass.get("value", "nan")) * factor))
    inertia = _child(body, "inertial").find("inertia")
    if inertia is not None:
        for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            inertia.set(name, repr(float(inertia.get(name, "0")) * factor))


def simulation_urdf(
    robot: RobotModel,
    shape: str,
    folder: Path,
    payload_share: float = 0.0,
    visuals: bool = False,
) -> tuple[Path, dict[str, list[str]]]:
    """(the prepared URDF in ``folder``, per side the links that turn with the wheel).

    Only the wheels keep collision shapes (nothing else of the robot touches the
    ground in either engine), and the visual shapes only with ``visuals`` (a
    window to look at): a mesh the run never uses need not be there.
    """
    source = robot.urdf_path
    root = ET.fromstring(source.read_text(encoding="utf-8"))
    links = {str(element.get("name")): element for element in root.iter("link")}
    if payload_share != 0.0:
        _add_payload(links[robot.description.body], payload_share, source)
    radius = robot.parameters.wheel_radius
    turning = {}
    for side, leg in robot.description.legs.items():
        turning[side] = wheel_links(root, leg.wheel)
        if shape != "sphere":
            continue
        swapped = 0
        for name in turning[side]:
            for collision in list(links[name].iter("collision")):
                cylinder = collision.find("geometry/cylinder")
                if cylinder is not None and math.isclose(
                    float(cylinder.get("radius", "nan")), radius, rel_tol=1e-9
                ):
                    geometry = _child(collision, "geometry")
                    geometry.remove(cylinder)
                    ET.SubElement(geometry, "sphere", radius=repr(radius))
                    swapped += 1
                else:
                    links[name].remove(collision)
        if swapped != 1:
            raise UrdfError(
                f"{source}: expected one collision cylinder of the wheel's radius {radius} m "
                f"on the {side} wheel ({', '.join(turning[side])}), found {swapped}"
            )
    wheels = {name for names in turning.values() for name in names}
    for name, link in links.items():
        for element in list(link):
            if (element.tag == "visual" and not visuals) or (
                element.tag == "collision" and name not in wheels
            ):
                link.remove(element)
    _resolve_meshes(root, source)
    path = folder / source.name
    path.write_text(ET.tostring(root, encoding="unicode"), encoding="utf-8")
    return path, turning
