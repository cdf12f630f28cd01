"""The full rigid-body model: a wheeled biped's URDF in Pinocchio with a free flyer.

Which joint plays which role (body, per leg hip, knee, wheel; the IMU) comes
from :mod:`~wbr_dyn.model.robot_description`; everything else is read off
the Pinocchio model, whatever the joints' frames and axes: the legs' link
lengths and lateral offsets, the wheel radius (from the wheel's collision
cylinder, unless stated), each joint's sign and zero offset against the
paper's angles, which way each wheel drives, the masses and the limits.
The legs must move in the body's x-z plane (hip, knee and wheel axes along
the body's y) and mirror each other (the same lengths and lateral offsets); each
leg's zero pose may differ (its own offsets), and the joint ranges are the
two legs' common range in the paper's angles.

Configuration layout: the free flyer (position, quaternion xyzw / linear,
angular velocity in the body frame), then the legs' joints in the URDF's
order (a continuous wheel as (cos, sin) in q, one rate in v). Which index is
which is read off the model into :class:`LegIndices`. Frames the toolkit
adds to the model: ``wbr_body`` (the body, the root joint's frame),
``wbr_<side>_hip`` (the paper's {O}: at the hip axis, the body's axes),
``wbr_<side>_wheel_center`` (the axle, fixed to the shank: it does not spin)
and ``wbr_<side>_wheel`` (the axle, turning with the wheel).
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..exceptions import ParameterError, UrdfError
from ..paths import default_urdf_path
from .planar_leg import PlanarLeg
from .robot_description import RobotDescription, joint_axis, load_description
from .robot_parameters import RobotParameters
from .urdf_structure import LEG_SIDES, UrdfStructure, read_urdf_structure

# Geometry read off the model must agree to this [m, rad] where the planar model
# needs it (axes along y, the left and right legs mirrored).
GEOMETRY_TOLERANCE = 1e-9
# [rad] the knees' working range keeps this far from the straight and the folded
# leg, where the leg Jacobian is singular and the planar force estimate blows up.
KNEE_MARGIN = 0.3


@dataclass(frozen=True)
class LegIndices:
    """Where one leg lives in the Pinocchio model, and how its joints map to the paper's."""

    side: str
    hip_frame_id: int  # the paper's base frame {O}
    wheel_center_frame_id: int  # the axle, fixed to the shank
    wheel_frame_id: int  # the axle, turning with the wheel
    hip_joint_id: int
    knee_joint_id: int
    wheel_joint_id: int
    hip_q_index: int
    knee_q_index: int
    wheel_q_index: int  # a continuous wheel: cos; sin follows
    hip_v_index: int
    knee_v_index: int
    wheel_v_index: int
    hip_sign: float  # paper q1 = hip_sign * URDF hip angle + hip_offset (torques: sign only)
    knee_sign: float  # paper q2 = knee_sign * URDF knee angle + knee_offset
    hip_offset: float = 0.0  # [rad] the paper's q1 at the URDF's zero
    knee_offset: float = 0.0  # [rad] the paper's q2 at the URDF's zero
    wheel_sign: float = 1.0  # +1 when a positive wheel angle rolls the robot forward (+x)


@dataclass(frozen=True)
class RobotModel:
    """A loaded robot: Pinocchio model, leg indices, parameters, planar leg."""

    urdf_path: Path
    model: pin.Model
    legs: dict[str, LegIndices]
    imu_frame_id: int
    body_frame_id: int
    parameters: RobotParameters
    planar_leg: PlanarLeg
    description: RobotDescription
    # figures derived from the model once, by the modules that compute them
    # (``standing_range``); not part of the model's identity, and a copy made by
    # dataclasses.replace starts empty
    derived: dict[str, object] = field(default_factory=dict, init=False, compare=False, repr=False)

    @property
    def name(self) -> str:
        """The robot's name, from its description ("diablo", "upkie")."""
        return self.description.name

    def leg_configuration(self, q: np.ndarray, side: str) -> tuple[float, float]:
        """The paper's (q1, q2) [rad] of one leg from a Pinocchio configuration."""
        leg = self.legs[side]
        return (
            leg.hip_sign * float(q[leg.hip_q_index]) + leg.hip_offset,
            leg.knee_sign * float(q[leg.knee_q_index]) + leg.knee_offset,
        )

    def set_leg_configuration(self, q: np.ndarray, side: str, q1: float, q2: float) -> None:
        """Write the paper's (q1, q2) [rad] of one leg into ``q`` in place."""
        leg = self.legs[side]
        q[leg.hip_q_index] = leg.hip_sign * (q1 - leg.hip_offset)
        q[leg.knee_q_index] = leg.knee_sign * (q2 - leg.knee_offset)

    def leg_velocity(self, v: np.ndarray, side: str) -> tuple[float, float]:
        """The paper's (dq1, dq2) [rad/s] of one leg from a Pinocchio velocity."""
        leg = self.legs[side]
        return (
            leg.hip_sign * float(v[leg.hip_v_index]),
            leg.knee_sign * float(v[leg.knee_v_index]),
        )

    def set_leg_velocity(self, v: np.ndarray, side: str, dq1: float, dq2: float) -> None:
        """Write the paper's (dq1, dq2) [rad/s] of one leg into ``v`` in place."""
        leg = self.legs[side]
        v[leg.hip_v_index] = leg.hip_sign * dq1
        v[leg.knee_v_index] = leg.knee_sign * dq2

    def joint_names(self) -> list[str]:
        """Names of the actuated joints, in Pinocchio's order."""
        return list(self.model.names[2:])

    def columns(self, side: str) -> tuple[int, int, int]:
        """(hip, knee, wheel) columns of one leg in the actuated joints (logs' channels)."""
        leg = self.legs[side]
        return leg.hip_v_index - 6, leg.knee_v_index - 6, leg.wheel_v_index - 6

    def wheel_columns(self) -> tuple[int, int]:
        """(left, right) wheels' columns in the actuated joints (logs' joint channels)."""
        return self.columns("left")[2], self.columns("right")[2]

    def knee_angles(self, joint_positions: np.ndarray) -> np.ndarray:
        """(n, 2) paper q2 [rad] of both legs from logged joint positions (n, joints)."""
        return np.column_stack(
            [
                self.legs[side].knee_sign * joint_positions[:, self.columns(side)[1]]
                + self.legs[side].knee_offset
                for side in LEG_SIDES
            ]
        )

    def knee_range(self) -> tuple[float, float]:
        """[rad] the knee's working range.

        Its joint range on the standing branch, at least ``KNEE_MARGIN`` from the straight and the
        folded leg.
        """
        leg, params = self.planar_leg, self.parameters
        if leg.knee_sign > 0:
            low = max(params.knee_lower, KNEE_MARGIN)
            high = min(params.knee_upper, math.pi - KNEE_MARGIN)
        else:
            low = max(params.knee_lower, KNEE_MARGIN - math.pi)
            high = min(params.knee_upper, -KNEE_MARGIN)
        if not low < high:
            raise ParameterError(
                f"the knee range [{params.knee_lower:.3f}, {params.knee_upper:.3f}] rad leaves "
                f"no working range on the {'+' if leg.knee_sign > 0 else '-'} branch"
            )
        return low, high

    def leg_length_range(self) -> tuple[float, float]:
        """(shortest, longest) leg [m] over the knee's working range.

        With the hip's range as well: :func:`~wbr_dyn.model.standing_range.standing_leg_range`.
        """
        lengths = [self.planar_leg.leg_length(q2) for q2 in self.knee_range()]
        return min(lengths), max(lengths)

    def body_corners(self) -> np.ndarray:
        """(n, 3) [m] corners of the body's collision shapes in the body frame.

        Every collision shape rigidly attached to the body (boxes by their
        corners, cylinders and spheres by those of their bounding boxes): a
        fall shows as one of these below the ground.
        """
        xml = self.urdf_path.read_text(encoding="utf-8")
        try:
            geometry = pin.buildGeomFromUrdfString(self.model, xml, pin.COLLISION)
        except (ValueError, RuntimeError) as exc:
            raise UrdfError(
                f"{self.urdf_path}: cannot read the collision shapes for the body's box "
                f"({exc}); put the mesh where the URDF names it"
            ) from None
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        corners = []
        for item in geometry.geometryObjects:
            shape = item.geometry
            kind = type(shape).__name__
            if item.parentJoint != 1:
                continue
            if kind == "Box":
                half = np.asarray(shape.halfSide)
            elif kind == "Cylinder":
                half = np.array([shape.radius, shape.radius, shape.halfLength])
            elif kind == "Sphere":
                half = np.full(3, shape.radius)
            else:
                continue
            placement = item.placement
            corners.append((signs * half) @ placement.rotation.T + placement.translation)
        if not corners:
            raise UrdfError(
                f"{self.urdf_path}: the body has no collision box, cylinder or sphere, which "
                "the fall check needs"
            )
        return np.vstack(corners)

    def hips_in_body(self) -> np.ndarray:
        """[m] the midpoint of the two hips' {O} in the body frame.

        The origin of the planar legs' plane (the ``wbr_<side>_hip`` frames are fixed to the body).
        """
        return np.mean(
            [
                self.model.frames[leg.hip_frame_id].placement.translation
                for leg in self.legs.values()
            ],
            axis=0,
        )

    def nominal_leg_length(self) -> float:
        """[m] the leg at a right-angle knee, clipped to the knee's range.

        There its Jacobian is best conditioned (|sin q2| = 1).
        """
        shortest, longest = self.leg_length_range()
        return min(max(self.planar_leg.leg_length(0.5 * math.pi), shortest), longest)


def load_robot_model(
    urdf_path: Path | str | None = None, description_path: Path | str | None = None
) -> RobotModel:
    """Load a wheeled biped's URDF into Pinocchio with a free-flyer root.

    ``description_path``: the roles' TOML file (default: beside the URDF when
    there is one, else found from the tree). A missing or malformed file, or
    one that is not a serial-leg wheeled biped, raises
    :class:`~wbr_dyn.exceptions.UrdfError` naming the path and what was wrong.
    """
    path = Path(urdf_path) if urdf_path is not None else default_urdf_path()
    structure = read_urdf_structure(path)
    try:
        model = pin.buildModelFromXML(structure.xml_text, pin.JointModelFreeFlyer())
    except (ValueError, RuntimeError) as exc:
        raise UrdfError(f"Pinocchio could not build a model from {path}: {exc}") from None
    description = load_description(
        structure, model, Path(description_path) if description_path else None
    )
    body_frame = model.addFrame(
        pin.Frame("wbr_body", 1, pin.SE3.Identity(), pin.FrameType.OP_FRAME)
    )
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    legs = {side: _leg(model, data, description, side, path) for side in LEG_SIDES}
    try:
        parameters = _read_parameters(model, data, structure, description, legs)
    except ParameterError as exc:
        raise UrdfError(f"URDF {path}: {exc}") from None
    branch = description.knee_branch or _knee_branch(parameters)
    return RobotModel(
        urdf_path=path,
        model=model,
        legs=legs,
        imu_frame_id=model.getFrameId(description.imu),
        body_frame_id=body_frame,
        parameters=parameters,
        planar_leg=PlanarLeg(parameters.thigh_length, parameters.shank_length, branch),
        description=description,
    )


def _knee_branch(params: RobotParameters) -> int:
    """The sign of the knee range's middle; +1 when the range is symmetric."""
    return -1 if params.knee_lower + params.knee_upper < 0.0 else 1


def _pitch_sign(model: pin.Model, data: pin.Data, joint: int, path: Path) -> float:
    """-1 or +1 with the paper's angle = sign * the joint's: its axis along +y or -y."""
    axis = joint_axis(model, data, joint)
    if abs(abs(axis[1]) - 1.0) > GEOMETRY_TOLERANCE:
        raise UrdfError(
            f"{path}: joint {model.names[joint]} has axis {np.round(axis, 6).tolist()} in the "
            "body frame; the planar leg needs a pitch axis, along the body's y"
        )
    return -1.0 if axis[1] > 0.0 else 1.0


def _leg(
    model: pin.Model, data: pin.Data, description: RobotDescription, side: str, path: Path
) -> LegIndices:
    roles = description.legs[side]
    hip, knee, wheel = (model.getJointId(name) for name in (roles.hip, roles.knee, roles.wheel))
    hip_point = data.oMi[hip].translation
    knee_point = data.oMi[knee].translation
    wheel_point = data.oMi[wheel].translation
    hip_frame = model.addFrame(
        pin.Frame(
            f"wbr_{side}_hip", 1, pin.SE3(np.eye(3), hip_point.copy()), pin.FrameType.OP_FRAME
        )
    )
    wheel_frame = model.addFrame(
        pin.Frame(f"wbr_{side}_wheel", wheel, pin.SE3.Identity(), pin.FrameType.OP_FRAME)
    )
    centre_frame = model.addFrame(
        pin.Frame(
            f"wbr_{side}_wheel_center",
            knee,
            model.jointPlacements[wheel],
            pin.FrameType.OP_FRAME,
        )
    )
    thigh, shank = knee_point - hip_point, wheel_point - knee_point
    # The paper's angles from -z, counter-clockwise seen with x right and z up.
    thigh_angle = math.atan2(thigh[0], -thigh[2])
    shank_angle = math.atan2(shank[0], -shank[2])
    # A positive wheel rotation about +y rolls the wheel forward.
    wheel_sign = -_pitch_sign(model, data, wheel, path)
    return LegIndices(
        side=side,
        hip_frame_id=hip_frame,
        wheel_center_frame_id=centre_frame,
        wheel_frame_id=wheel_frame,
        hip_joint_id=hip,
        knee_joint_id=knee,
        wheel_joint_id=wheel,
        hip_q_index=model.joints[hip].idx_q,
        knee_q_index=model.joints[knee].idx_q,
        wheel_q_index=model.joints[wheel].idx_q,
        hip_v_index=model.joints[hip].idx_v,
        knee_v_index=model.joints[knee].idx_v,
        wheel_v_index=model.joints[wheel].idx_v,
        hip_sign=_pitch_sign(model, data, hip, path),
        knee_sign=_pitch_sign(model, data, knee, path),
        hip_offset=thigh_angle,
        knee_offset=math.remainder(shank_angle - thigh_angle, math.tau),
        wheel_sign=wheel_sign,
    )


def _leg_geometry(data: pin.Data, leg: LegIndices) -> tuple[float, float, float, float]:
    """(thigh, shank, |hip y|, |wheel y| - |hip y|) [m] of one leg, in the body frame."""
    hip = data.oMi[leg.hip_joint_id].translation
    knee = data.oMi[leg.knee_joint_id].translation
    wheel = data.oMi[leg.wheel_joint_id].translation
    thigh = float(np.hypot(*(knee - hip)[[0, 2]]))
    shank = float(np.hypot(*(wheel - knee)[[0, 2]]))
    return thigh, shank, float(abs(hip[1])), float(abs(wheel[1]) - abs(hip[1]))


def _local_axis(data: pin.Data, joint: int) -> np.ndarray:
    """A revolute joint's unit axis in its own frame."""
    angular = np.asarray(data.joints[joint].S).reshape(6, -1)[3:, 0]
    return angular / np.linalg.norm(angular)


def _wheel_radius(
    model: pin.Model, data: pin.Data, structure: UrdfStructure, leg: LegIndices
) -> float:
    """[m] the radius of the wheel's collision cylinder.

    The largest cylinder that moves with the wheel joint about its own axis (the joint's axis).
    """
    try:
        geometry = pin.buildGeomFromUrdfString(model, structure.xml_text, pin.COLLISION)
    except (ValueError, RuntimeError) as exc:
        raise UrdfError(
            f"{structure.path}: cannot read the collision shapes for the wheel radius ({exc}); "
            "put the mesh where the URDF names it, or state wheel_radius in the robot "
            "description"
        ) from None
    axis = _local_axis(data, leg.wheel_joint_id)
    radii = [
        float(item.geometry.radius)
        for item in geometry.geometryObjects
        if item.parentJoint == leg.wheel_joint_id
        and type(item.geometry).__name__ == "Cylinder"
        and abs(abs(float(item.placement.rotation[:, 2] @ axis)) - 1.0) < 1e-6
    ]
    if not radii:
        raise UrdfError(
            f"{structure.path}: no collision cylinder turns with the wheel joint "
            f"{model.names[leg.wheel_joint_id]} about its axis; state wheel_radius in the "
            "robot description"
        )
    return max(radii)


def _read_parameters(
    model: pin.Model,
    data: pin.Data,
    structure: UrdfStructure,
    description: RobotDescription,
    legs: dict[str, LegIndices],
) -> RobotParameters:
    path = structure.path
    geometry = {side: _leg_geometry(data, leg) for side, leg in legs.items()}
    if any(
        abs(a - b) > GEOMETRY_TOLERANCE
        for a, b in zip(geometry["left"], geometry["right"], strict=True)
    ):
        raise UrdfError(
            f"{path}: left and right legs differ (thigh, shank, hip y, wheel offset): "
            f"{geometry['left']} vs {geometry['right']} m"
        )
    left, right = legs["left"], legs["right"]
    thigh, shank, hip_y, wheel_offset = geometry["left"]

    def paper_range(sign: float, offset: float, index: int) -> list[float]:
        return sorted(
            sign * limit + offset
            for limit in (model.lowerPositionLimit[index], model.upperPositionLimit[index])
        )

    ranges = {
        leg.side: (
            paper_range(leg.hip_sign, leg.hip_offset, leg.hip_q_index),
            paper_range(leg.knee_sign, leg.knee_offset, leg.knee_q_index),
        )
        for leg in (left, right)
    }
    # Both legs within their ranges: the intersection, in the paper's angles.
    hip_limits, knee_limits = (
        [max(ranges["left"][j][0], ranges["right"][j][0]),
         min(ranges["left"][j][1], ranges["right"][j][1])]
        for j in (0, 1)
    )  # fmt: skip
    wheel_inertia = model.inertias[left.wheel_joint_id]
    axis = _local_axis(data, left.wheel_joint_id)
    radius = description.wheel_radius or _wheel_radius(model, data, structure, left)
    return RobotParameters(
        thigh_length=thigh,
        shank_length=shank,
        wheel_radius=radius,
        head_mass=float(model.inertias[1].mass),
        leg_mass=float(
            model.inertias[left.hip_joint_id].mass + model.inertias[left.knee_joint_id].mass
        ),
        wheel_mass=float(wheel_inertia.mass),
        total_mass=float(pin.computeTotalMass(model)),
        wheel_axial_inertia=float(axis @ wheel_inertia.inertia @ axis),
        hip_lateral_offset=hip_y,
        wheel_lateral_offset=wheel_offset,
        hip_lower=float(hip_limits[0]),
        hip_upper=float(hip_limits[1]),
        knee_lower=float(knee_limits[0]),
        knee_upper=float(knee_limits[1]),
        hip_effort_limit=float(model.effortLimit[left.hip_v_index]),
        knee_effort_limit=float(model.effortLimit[left.knee_v_index]),
        wheel_effort_limit=float(model.effortLimit[left.wheel_v_index]),
        hip_velocity_limit=float(model.velocityLimit[left.hip_v_index]),
        knee_velocity_limit=float(model.velocityLimit[left.knee_v_index]),
        wheel_velocity_limit=float(model.velocityLimit[left.wheel_v_index]),
        gravity=float(math.hypot(*model.gravity.linear)),
    )
