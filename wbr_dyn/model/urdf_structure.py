"""Reading and checking a URDF's structure before Pinocchio sees it.

Pinocchio's parser reports a bad file as "does not contain a valid URDF
model" and prints the details from C++; this module reads the XML first, so a
user learns which file, which line, and which joint or frame is wrong.
"""

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import UrdfError

LEG_SIDES = ("left", "right")

# Joint name -> URDF type the planar leg model needs.
REQUIRED_JOINTS = {
    f"{side}_{part}_joint": kind
    for side in LEG_SIDES
    for part, kind in (("hip", "revolute"), ("knee", "revolute"), ("wheel", "continuous"))
}
REQUIRED_LINKS = (
    "body",
    "imu",
    *tuple(f"{side}_{part}" for side in LEG_SIDES for part in ("hip", "wheel", "wheel_center")),
)


@dataclass(frozen=True)
class UrdfStructure:
    """What wbr-dyn reads from the XML itself."""

    path: Path
    xml_text: str
    # Joint name -> s with paper angle = s * URDF angle (s = -axis_y: the
    # paper's angles are positive about -y).
    pitch_signs: dict[str, float]
    wheel_axis: tuple[float, float, float]  # unit axis of left_wheel_joint
    wheel_radius: float  # [m] of the wheel's collision cylinder
    wheel_width: float  # [m]


def read_urdf_structure(path: Path) -> UrdfStructure:
    """Read ``path`` and check it has the joints and frames of a DIABLO-class robot."""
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

    joints = {j.get("name"): j for j in root.iter("joint") if j.get("name")}
    links = {link.get("name"): link for link in root.iter("link") if link.get("name")}
    missing_joints = [name for name in REQUIRED_JOINTS if name not in joints]
    if missing_joints:
        raise UrdfError(f"URDF {path} lacks joints {missing_joints}; found joints {sorted(joints)}")
    missing_links = [name for name in REQUIRED_LINKS if name not in links]
    if missing_links:
        raise UrdfError(f"URDF {path} lacks links {missing_links}; found links {sorted(links)}")
    for name, kind in REQUIRED_JOINTS.items():
        found = joints[name].get("type")
        if found != kind:
            raise UrdfError(f"joint {name} in {path} is of type {found!r}; expected {kind!r}")

    for name, link in links.items():
        _check_mass(path, name, link)
    pitch_signs = {
        name: _pitch_sign(path, name, joints[name])
        for name in REQUIRED_JOINTS
        if not name.endswith("wheel_joint")
    }
    wheel_axis = _axis(path, "left_wheel_joint", joints["left_wheel_joint"])
    radius, width = _wheel_cylinder(path, links["left_wheel"])
    return UrdfStructure(path, xml_text, pitch_signs, wheel_axis, radius, width)


def _axis(path: Path, name: str, joint: ET.Element) -> tuple[float, float, float]:
    """The unit axis of a joint (URDF's default is x)."""
    axis_element = joint.find("axis")
    text = axis_element.get("xyz", "1 0 0") if axis_element is not None else "1 0 0"
    try:
        x, y, z = (float(v) for v in text.split())
    except ValueError:
        raise UrdfError(f"joint {name} in {path} has a malformed axis {text!r}") from None
    norm = (x * x + y * y + z * z) ** 0.5
    if not norm > 0.0:
        raise UrdfError(f"joint {name} in {path} has a zero axis {text!r}")
    return (x / norm, y / norm, z / norm)


def _pitch_sign(path: Path, name: str, joint: ET.Element) -> float:
    """+1 for an axis along -y, -1 along +y; anything else is an error."""
    x, y, z = _axis(path, name, joint)
    if x != 0.0 or z != 0.0:
        raise UrdfError(
            f"joint {name} in {path} has axis {(x, y, z)}; the planar leg needs the "
            "pitch axis '0 1 0' or '0 -1 0'"
        )
    return -1.0 if y > 0.0 else 1.0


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


def _wheel_cylinder(path: Path, link: ET.Element) -> tuple[float, float]:
    """Radius and width [m] of the wheel's collision cylinder."""
    cylinder = link.find("collision/geometry/cylinder")
    if cylinder is None:
        raise UrdfError(
            f"link left_wheel in {path} needs a <collision> <cylinder> (the wheel shape)"
        )
    try:
        return float(cylinder.get("radius", "")), float(cylinder.get("length", ""))
    except ValueError:
        raise UrdfError(
            f"wheel cylinder in {path} has malformed radius {cylinder.get('radius')!r} "
            f"or length {cylinder.get('length')!r}"
        ) from None
