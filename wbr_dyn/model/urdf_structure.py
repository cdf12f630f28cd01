"""Reading and checking a URDF's XML before Pinocchio sees it.

Pinocchio's parser reports a bad file as "does not contain a valid URDF
model" and prints the details from C++; this module reads the XML first, so a
user learns which file, which line, and which link or joint is wrong. What a
wheeled biped needs of the kinematic tree (the roles of its joints and links)
is :mod:`~wbr_dyn.model.robot_description`'s.
"""

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import UrdfError

LEG_SIDES = ("left", "right")
MOVABLE_TYPES = ("revolute", "continuous")


@dataclass(frozen=True)
class UrdfStructure:
    """What wbr-dyn reads from the XML itself."""

    path: Path
    xml_text: str
    root_link: str  # the link no joint has as its child: the floating base
    links: tuple[str, ...]
    joint_types: dict[str, str]  # joint name -> URDF type


def read_urdf_structure(path: Path) -> UrdfStructure:
    """Read ``path``: well-formed XML, a ``<robot>``, one root link, finite masses."""
    path = Path(path)
    if not path.is_file():
        raise UrdfError(f"URDF file not found: {path}")
    try:
        xml_text = path.read_text(encoding="utf-8")
        root = ET.fromstring(xml_text)
    except ET.ParseError as exc:
        raise UrdfError(f"malformed URDF XML in {path}: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UrdfError(f"cannot read URDF {path}: {exc}") from None
    if root.tag != "robot":
        raise UrdfError(f"{path} is not a URDF: root element <{root.tag}>, expected <robot>")
    links = {str(link.get("name")): link for link in root.iter("link") if link.get("name")}
    joints = [joint for joint in root.iter("joint") if joint.get("name")]
    children = {child.get("link") for joint in joints for child in joint.iter("child")}
    roots = sorted(name for name in links if name not in children)
    if len(roots) != 1:
        raise UrdfError(f"URDF {path} needs one root link (the body), found {roots or 'none'}")
    for name, link in links.items():
        _check_mass(path, name, link)
    return UrdfStructure(
        path,
        xml_text,
        roots[0],
        tuple(links),
        {str(joint.get("name")): joint.get("type", "") for joint in joints},
    )


def _check_mass(path: Path, name: str, link: ET.Element) -> None:
    """A link's mass must be a finite number >= 0 (0 for a frame)."""
    mass = link.find("inertial/mass")
    if mass is None:
        return
    text = mass.get("value", "")
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise UrdfError(f"link {name} in {path} has mass {text!r}; allowed: a finite value >= 0")
