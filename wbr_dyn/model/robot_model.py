"""The full rigid-body model: the URDF loaded into Pinocchio with a free flyer.

Configuration layout (nq = 15, nv = 12 for the DIABLO URDF): the free flyer
(position, quaternion xyzw / linear, angular velocity in the body frame),
then per leg the hip and knee angles and the wheel as (cos, sin) in q and one
rate in v. Which index is which is read off the model into :class:`LegIndices`.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..exceptions import ParameterError, UrdfError
from ..paths import default_urdf_path
from .planar_leg import PlanarLeg
from .robot_parameters import RobotParameters
from .urdf_structure import LEG_SIDES, UrdfStructure, read_urdf_structure

# Lengths read off the model must agree to this [m] where the planar model
# assumes they are equal (the two links, the left and right legs).
GEOMETRY_TOLERANCE = 1e-9


@dataclass(frozen=True)
class LegIndices:
    """Where one leg lives in the Pinocchio model."""

    side: str
    hip_frame_id: int  # the paper's base frame {O}
    wheel_center_frame_id: int
    hip_joint_id: int
    knee_joint_id: int
    wheel_joint_id: int
    hip_q_index: int
    knee_q_index: int
    wheel_q_index: int  # cos; sin follows
    hip_v_index: int
    knee_v_index: int
    wheel_v_index: int
    hip_sign: float  # paper q1 = hip_sign * URDF hip angle (same for torques)
    knee_sign: float  # paper q2 = knee_sign * URDF knee angle


@dataclass(frozen=True)
class RobotModel:
    """A loaded robot: Pinocchio model, leg indices, parameters, planar leg."""

    urdf_path: Path
    model: pin.Model
    legs: dict[str, LegIndices]
    imu_frame_id: int
    wheel_axis: tuple[float, float, float]  # unit axis of the wheel joints
    parameters: RobotParameters
    planar_leg: PlanarLeg

    def leg_configuration(self, q: np.ndarray, side: str) -> tuple[float, float]:
        """The paper's (q1, q2) [rad] of one leg from a Pinocchio configuration."""
        leg = self.legs[side]
        return (
            leg.hip_sign * float(q[leg.hip_q_index]),
            leg.knee_sign * float(q[leg.knee_q_index]),
        )

    def set_leg_configuration(self, q: np.ndarray, side: str, q1: float, q2: float) -> None:
        """Write the paper's (q1, q2) [rad] of one leg into ``q`` in place."""
        leg = self.legs[side]
        q[leg.hip_q_index] = leg.hip_sign * q1
        q[leg.knee_q_index] = leg.knee_sign * q2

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

    def wheel_columns(self) -> tuple[int, int]:
        """(left, right) wheels' columns in the actuated joints (logs' joint channels)."""
        names = self.joint_names()
        return names.index("left_wheel_joint"), names.index("right_wheel_joint")


def load_robot_model(urdf_path: Path | str | None = None) -> RobotModel:
    """Load a DIABLO-class URDF into Pinocchio with a free-flyer root.

    A missing or malformed file, or one without the expected joints and frames,
    raises :class:`~wbr_dyn.exceptions.UrdfError` naming the path and what
    was wrong.
    """
    path = Path(urdf_path) if urdf_path is not None else default_urdf_path()
    structure = read_urdf_structure(path)
    try:
        model = pin.buildModelFromXML(structure.xml_text, pin.JointModelFreeFlyer())
    except (ValueError, RuntimeError) as exc:
        raise UrdfError(f"Pinocchio could not build a model from {path}: {exc}") from None
    legs = {side: _leg_indices(model, structure, side) for side in LEG_SIDES}
    try:
        parameters = _read_parameters(model, structure, legs)
    except ParameterError as exc:
        raise UrdfError(f"URDF {path}: {exc}") from None
    return RobotModel(
        urdf_path=path,
        model=model,
        legs=legs,
        imu_frame_id=model.getFrameId("imu"),
        wheel_axis=structure.wheel_axis,
        parameters=parameters,
        planar_leg=PlanarLeg(parameters.link_length),
    )


def _leg_indices(model: pin.Model, structure: UrdfStructure, side: str) -> LegIndices:
    hip, knee, wheel = (
        model.getJointId(f"{side}_{part}_joint") for part in ("hip", "knee", "wheel")
    )
    return LegIndices(
        side=side,
        hip_frame_id=model.getFrameId(f"{side}_hip"),
        wheel_center_frame_id=model.getFrameId(f"{side}_wheel_center"),
        hip_joint_id=hip,
        knee_joint_id=knee,
        wheel_joint_id=wheel,
        hip_q_index=model.joints[hip].idx_q,
        knee_q_index=model.joints[knee].idx_q,
        wheel_q_index=model.joints[wheel].idx_q,
        hip_v_index=model.joints[hip].idx_v,
        knee_v_index=model.joints[knee].idx_v,
        wheel_v_index=model.joints[wheel].idx_v,
        hip_sign=structure.pitch_signs[f"{side}_hip_joint"],
        knee_sign=structure.pitch_signs[f"{side}_knee_joint"],
    )


def _leg_geometry(model: pin.Model, leg: LegIndices, path: Path) -> tuple[float, float, float]:
    """(upper link length, lower link length, wheel lateral offset) [m] of one leg."""
    knee = model.jointPlacements[leg.knee_joint_id].translation
    wheel = model.frames[leg.wheel_center_frame_id]
    if wheel.parentJoint != leg.knee_joint_id:
        raise UrdfError(f"{path}: frame {leg.side}_wheel_center must be fixed to the shank")
    centre = wheel.placement.translation
    if abs(knee[0]) > GEOMETRY_TOLERANCE or abs(knee[1]) > GEOMETRY_TOLERANCE:
        raise UrdfError(
            f"{path}: {leg.side}_knee_joint origin {knee.tolist()} must lie on the thigh's "
            "-z axis (the planar leg hangs straight down at q = 0)"
        )
    if abs(centre[0]) > GEOMETRY_TOLERANCE:
        raise UrdfError(
            f"{path}: {leg.side}_wheel_center {centre.tolist()} must lie on the shank's -z axis"
        )
    return -knee[2], -centre[2], abs(centre[1])


def _read_parameters(
    model: pin.Model, structure: UrdfStructure, legs: dict[str, LegIndices]
) -> RobotParameters:
    path = structure.path
    geometry = {side: _leg_geometry(model, leg, path) for side, leg in legs.items()}
    upper, lower, wheel_offset = geometry["left"]
    if abs(upper - lower) > GEOMETRY_TOLERANCE:
        raise UrdfError(
            f"{path}: the planar leg model needs equal links, got {upper} m and {lower} m"
        )
    if any(
        abs(a - b) > GEOMETRY_TOLERANCE
        for a, b in zip(geometry["left"], geometry["right"], strict=False)
    ):
        raise UrdfError(
            f"{path}: left and right legs differ: {geometry['left']} vs {geometry['right']} m"
        )
    left = legs["left"]
    hip_y = [abs(model.frames[legs[s].hip_frame_id].placement.translation[1]) for s in LEG_SIDES]
    if abs(hip_y[0] - hip_y[1]) > GEOMETRY_TOLERANCE:
        raise UrdfError(f"{path}: hip lateral offsets differ: {hip_y} m")
    hip_limits = sorted(
        left.hip_sign * limit
        for limit in (
            model.lowerPositionLimit[left.hip_q_index],
            model.upperPositionLimit[left.hip_q_index],
        )
    )
    knee_limits = sorted(
        left.knee_sign * limit
        for limit in (
            model.lowerPositionLimit[left.knee_q_index],
            model.upperPositionLimit[left.knee_q_index],
        )
    )
    wheel_inertia = model.inertias[left.wheel_joint_id]
    axis = np.array(structure.wheel_axis)
    return RobotParameters(
        link_length=float(upper),
        wheel_radius=structure.wheel_radius,
        head_mass=float(model.inertias[1].mass),
        leg_mass=float(
            model.inertias[left.hip_joint_id].mass + model.inertias[left.knee_joint_id].mass
        ),
        wheel_mass=float(wheel_inertia.mass),
        total_mass=float(pin.computeTotalMass(model)),
        wheel_axial_inertia=float(axis @ wheel_inertia.inertia @ axis),
        hip_lateral_offset=float(hip_y[0]),
        wheel_lateral_offset=float(wheel_offset),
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
