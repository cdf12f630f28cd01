"""The roles a wheeled biped's URDF must fill, from a TOML file beside it or its tree.

wbr-dyn needs to know, of any serial-leg wheeled biped: its body (the URDF's
root link, the floating base), the frame of its IMU, and per leg (left,
right) the hip, knee and wheel joints. They are given in a small TOML file
(by default ``<urdf stem>.toml`` beside the URDF)::

    name = "upkie"
    imu = "imu"              # a link or frame of the URDF
    wheel_radius = 0.05      # [m] optional: else the wheel's collision cylinder
    knee_branch = 1          # optional: +1 stands with q2 > 0, -1 with q2 < 0

    [left]
    hip = "left_hip"
    knee = "left_knee"
    wheel = "left_wheel"

    [right]
    hip = "right_hip"
    knee = "right_knee"
    wheel = "right_wheel"

    [actuators]                    # optional: the motors (wbr_dyn.model.actuators)
    torque_speed = true            # torque falls to 0 at the URDF's velocity limit
    leg_continuous_torque = 53.0   # [N m] hips and knees; else their URDF effort
    wheel_continuous_torque = 10.0 # [N m] wheels; else their URDF effort
    wheel_stator = "thigh"         # the wheel motor turns with: "shank" (default), "thigh"

or, without the file, found from the kinematic tree when it is unambiguous:
exactly two chains of three movable joints from the body (hip, knee,
wheel, in that order), the left one the chain whose hip lies at positive y
in the body frame, the IMU the frame named ``imu`` (else the body). A URDF
that is not a serial-leg wheeled biped gets an error naming the role that
could not be found.
"""

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from ..exceptions import UrdfError
from .urdf_structure import LEG_SIDES, MOVABLE_TYPES, UrdfStructure

LEG_ROLES = ("hip", "knee", "wheel")
TREE = "the kinematic tree"  # the source of roles found without a file
_KEYS = {"name", "imu", "wheel_radius", "knee_branch", "actuators", *LEG_SIDES}
_ACTUATOR_KEYS = (
    "torque_speed",
    "leg_continuous_torque",
    "wheel_continuous_torque",
    "wheel_stator",
)


@dataclass(frozen=True)
class LegRoles:
    """One leg's joints, by name."""

    hip: str
    knee: str
    wheel: str


@dataclass(frozen=True)
class RobotDescription:
    """The roles of a wheeled biped's URDF (see the module doc)."""

    name: str
    body: str  # the root link
    imu: str  # a frame of the model
    legs: dict[str, LegRoles]  # "left", "right"
    wheel_radius: float = 0.0  # [m] 0: read off the wheel's collision cylinder
    knee_branch: int = 0  # +1 or -1; 0: the sign of the knee range's middle, +1 if 0
    source: str = TREE  # where the roles came from: a file's path, or TREE
    torque_speed: bool = False  # the motors' torque falls to 0 at the URDF's velocity limit
    leg_continuous_torque: float = 0.0  # [N m] hips and knees; 0: their URDF effort
    wheel_continuous_torque: float = 0.0  # [N m] wheels; 0: their URDF effort
    wheel_stator: str = "shank"  # the link the wheel motor turns with: "shank" or "thigh"


def description_path(urdf_path: Path) -> Path:
    """Where a URDF's description file is looked for: beside it, ``.toml``."""
    return Path(urdf_path).with_suffix(".toml")


def load_description(
    structure: UrdfStructure, model: pin.Model, path: Path | None = None
) -> RobotDescription:
    """The roles from ``path`` (default.

    :func:`description_path`, when it exists), else from the kinematic tree; every role checked
    against the model.
    """
    chosen = Path(path) if path is not None else description_path(structure.path)
    if path is not None and not chosen.is_file():
        raise UrdfError(f"robot description not found: {chosen}")
    description = (
        _read_file(chosen, structure) if chosen.is_file() else infer_description(structure, model)
    )
    _check(description, structure, model)
    return description


def infer_description(structure: UrdfStructure, model: pin.Model) -> RobotDescription:
    """The roles from the tree: two chains hip -> knee -> wheel below the body."""
    where = f"URDF {structure.path}"
    children: dict[int, list[int]] = {j: [] for j in range(model.njoints)}
    for joint in range(2, model.njoints):
        children[model.parents[joint]].append(joint)
    wheels = [j for j in range(2, model.njoints) if not children[j]]
    chains = []
    for wheel in wheels:
        chain = [wheel]
        while model.parents[chain[-1]] != 1:
            chain.append(model.parents[chain[-1]])
        chains.append(chain[::-1])
    legs = [chain for chain in chains if len(chain) == 3]
    if len(chains) != 2 or len(legs) != 2:
        found = [[model.names[j] for j in chain] for chain in chains]
        raise UrdfError(
            f"{where} is not a serial-leg wheeled biped: the roles hip, knee and wheel need "
            f"two chains of three movable joints from the body, found {found}; name them "
            f"in {description_path(structure.path)} (wbr_dyn.model.robot_description)"
        )
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    by_side = {}
    for chain in legs:
        side = "left" if data.oMi[chain[0]].translation[1] > 0.0 else "right"
        if side in by_side:
            raise UrdfError(
                f"{where}: both legs' hips are on the {side} (y of the same sign in the "
                f"body frame); name the legs in {description_path(structure.path)}"
            )
        by_side[side] = LegRoles(*(model.names[j] for j in chain))
    imu = "imu" if model.existFrame("imu") else structure.root_link
    return RobotDescription(structure.path.stem, structure.root_link, imu, by_side)


def _read_file(path: Path, structure: UrdfStructure) -> RobotDescription:
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, OSError) as exc:
        raise UrdfError(f"malformed robot description {path}: {exc}") from None
    unknown = sorted(set(table) - _KEYS)
    if unknown:
        raise UrdfError(
            f"robot description {path} has unknown keys {unknown}; allowed: {sorted(_KEYS)}"
        )
    legs = {}
    for side in LEG_SIDES:
        roles = table.get(side)
        if not isinstance(roles, dict):
            raise UrdfError(f"robot description {path} lacks the [{side}] table of the {side} leg")
        missing = [role for role in LEG_ROLES if not isinstance(roles.get(role), str)]
        extra = sorted(set(roles) - set(LEG_ROLES))
        if missing or extra:
            raise UrdfError(
                f"robot description {path}: [{side}] needs the joints {list(LEG_ROLES)} by "
                f"name; missing {missing}, unknown {extra}"
            )
        legs[side] = LegRoles(*(roles[role] for role in LEG_ROLES))
    radius = table.get("wheel_radius", 0.0)
    branch = table.get("knee_branch", 0)
    if not isinstance(radius, int | float) or isinstance(radius, bool) or not radius >= 0.0:
        raise UrdfError(f"robot description {path}: wheel_radius must be >= 0 m, got {radius!r}")
    if branch not in (-1, 0, 1) or isinstance(branch, bool):
        raise UrdfError(f"robot description {path}: knee_branch must be -1, 0 or 1, got {branch!r}")
    return RobotDescription(
        name=str(table.get("name", structure.path.stem)),
        body=structure.root_link,
        imu=str(table.get("imu", "imu")),
        legs=legs,
        wheel_radius=float(radius),
        knee_branch=int(branch),
        source=str(path),
        **_actuators(table.get("actuators", {}), path),
    )


def _actuators(table: object, path: Path) -> dict[str, Any]:
    """The ``[actuators]`` table's settings, checked."""
    if not isinstance(table, dict):
        raise UrdfError(f"robot description {path}: [actuators] must be a table, got {table!r}")
    unknown = sorted(set(table) - set(_ACTUATOR_KEYS))
    if unknown:
        raise UrdfError(
            f"robot description {path}: [actuators] has unknown keys {unknown}; "
            f"allowed: {list(_ACTUATOR_KEYS)}"
        )
    settings: dict[str, Any] = {}
    if "torque_speed" in table:
        if not isinstance(table["torque_speed"], bool):
            raise UrdfError(
                f"robot description {path}: [actuators] torque_speed must be true or false, "
                f"got {table['torque_speed']!r}"
            )
        settings["torque_speed"] = table["torque_speed"]
    if "wheel_stator" in table:
        if table["wheel_stator"] not in ("shank", "thigh"):
            raise UrdfError(
                f"robot description {path}: [actuators] wheel_stator must be 'shank' or "
                f"'thigh', got {table['wheel_stator']!r}"
            )
        settings["wheel_stator"] = table["wheel_stator"]
    for key in ("leg_continuous_torque", "wheel_continuous_torque"):
        if key not in table:
            continue
        value = table[key]
        if not isinstance(value, int | float) or isinstance(value, bool) or not value > 0.0:
            raise UrdfError(
                f"robot description {path}: [actuators] {key} must be > 0 N m, got {value!r}"
            )
        settings[key] = float(value)
    return settings


def _check(description: RobotDescription, structure: UrdfStructure, model: pin.Model) -> None:
    """Every named role exists, with the type it needs."""
    where = f"URDF {structure.path} (roles from {description.source})"
    for side, roles in description.legs.items():
        for role in LEG_ROLES:
            name = getattr(roles, role)
            kind = structure.joint_types.get(name)
            if kind is None:
                raise UrdfError(
                    f"{where} lacks the {side} {role} joint {name!r}; found joints "
                    f"{sorted(structure.joint_types)}"
                )
            if kind not in MOVABLE_TYPES:
                raise UrdfError(
                    f"{where}: the {side} {role} joint {name} is of type {kind!r}; "
                    f"expected one of {MOVABLE_TYPES}"
                )
        chain = [model.getJointId(getattr(roles, role)) for role in LEG_ROLES]
        parents = [model.parents[j] for j in chain]
        if parents != [1, chain[0], chain[1]]:
            raise UrdfError(
                f"{where}: the {side} leg must be a chain body -> {roles.hip} -> {roles.knee} "
                f"-> {roles.wheel}, each joint's parent the one before"
            )
    if not model.existFrame(description.imu):
        raise UrdfError(f"{where} lacks the IMU frame {description.imu!r}")


def joint_axis(model: pin.Model, data: pin.Data, joint: int) -> np.ndarray:
    """The unit axis of a revolute joint in the world frame, at the configuration of ``data``.

    From the motion subspace: the joint's angular velocity for a unit rate,
    turned into the world (any revolute joint type, aligned or not).
    """
    subspace = np.asarray(data.joints[joint].S).reshape(6, -1)
    linear, angular = subspace[:3, 0], subspace[3:, 0]
    revolute = subspace.shape[1] == 1 and np.linalg.norm(linear) < 1e-12
    if not (revolute and np.linalg.norm(angular) > 0.0):
        kind = model.joints[joint].shortname()
        raise UrdfError(f"joint {model.names[joint]} is not a revolute joint ({kind})")
    return data.oMi[joint].rotation @ (angular / np.linalg.norm(angular))
