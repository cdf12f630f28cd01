"""The planar leg model (eqs. 1-4) checked against the full Pinocchio model.

For random configurations within the joint limits (and a random floating-base
pose), the wheel centre is taken from Pinocchio's forward kinematics,
expressed in the hip frame {O}, and projected onto the leg plane (its x and z
rows). Joint angles enter the planar model through the sign convention of
:class:`~wbr_dyn.model.robot_model.LegIndices`: paper angle = sign * URDF angle.
"""

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..validation import require_positive
from .robot_model import LegIndices, RobotModel
from .urdf_structure import LEG_SIDES

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_PLANE_ROWS = [0, 2]  # x and z of {O}


@dataclass(frozen=True)
class LegValidationTolerances:
    """Pass thresholds, each on the largest element-wise error over all samples."""

    position: float = 1e-9  # [m]
    jacobian: float = 1e-9  # [m/rad]
    # Jd against central differences of Pinocchio's Jacobian with time step
    # ``finite_difference_step``: truncation error ~ step^2 L |qd|^3 / 6 and
    # round-off ~ 1e-16 L / step give about 1e-9 at the velocity limits; the
    # tolerance leaves three orders of margin.
    jacobian_derivative: float = 1e-6  # [m/(rad s)]
    acceleration: float = 1e-8  # [m/s^2] eq. (4) against Pinocchio
    finite_difference_step: float = 1e-6  # [s]

    def __post_init__(self) -> None:
        for name in ("position", "jacobian", "jacobian_derivative", "acceleration"):
            require_positive(name, getattr(self, name))
        require_positive("finite_difference_step", self.finite_difference_step)


@dataclass(frozen=True)
class LegValidationResult:
    """Largest errors of the planar model against Pinocchio, for one leg."""

    side: str
    samples: int
    position_error: float  # [m] wheel centre (x, z) in {O}
    lateral_offset_error: float  # [m] wheel-centre y in {O} against the model's offset
    jacobian_error: float  # [m/rad]
    jacobian_derivative_error: float  # [m/(rad s)] against finite differences
    acceleration_error: float  # [m/s^2] eq. (4) against Pinocchio

    def checks(self, tolerances: LegValidationTolerances) -> list[tuple[str, str, float, float]]:
        """Rows (quantity, unit, error, tolerance) of this leg's checks."""
        return [
            ("wheel position", "m", self.position_error, tolerances.position),
            ("wheel lateral offset", "m", self.lateral_offset_error, tolerances.position),
            ("Jacobian (eq. 3)", "m/rad", self.jacobian_error, tolerances.jacobian),
            (
                "Jd vs finite diff.",
                "m/(rad s)",
                self.jacobian_derivative_error,
                tolerances.jacobian_derivative,
            ),
            ("acceleration (eq. 4)", "m/s^2", self.acceleration_error, tolerances.acceleration),
        ]

    def passed(self, tolerances: LegValidationTolerances) -> bool:
        """True when every error is within its tolerance (NaN fails)."""
        return all(error <= tol for _, _, error, tol in self.checks(tolerances))


def random_configuration(robot: RobotModel, rng: np.random.Generator) -> np.ndarray:
    """A random Pinocchio configuration: any base pose, legs within their limits."""
    model = robot.model
    params = robot.parameters
    q = pin.neutral(model)
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    quaternion = rng.normal(size=4)
    q[3:7] = quaternion / np.linalg.norm(quaternion)
    for side, leg in robot.legs.items():
        robot.set_leg_configuration(
            q,
            side,
            rng.uniform(params.hip_lower, params.hip_upper),
            rng.uniform(params.knee_lower, params.knee_upper),
        )
        angle = rng.uniform(-np.pi, np.pi)
        if model.joints[leg.wheel_joint_id].nq == 2:  # continuous: (cos, sin)
            q[leg.wheel_q_index : leg.wheel_q_index + 2] = (np.cos(angle), np.sin(angle))
        else:
            q[leg.wheel_q_index] = angle
    return q


def random_state(
    robot: RobotModel, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A random configuration, velocity and acceleration (q, v, a) of the legs.

    The configuration is :func:`random_configuration`'s; each leg's hip and knee rates
    are uniform within their velocity limits and their accelerations within
    ±100 rad/s^2, the base and the wheels at rest.
    """
    q = random_configuration(robot, rng)
    v = np.zeros(robot.model.nv)
    a = np.zeros(robot.model.nv)
    params = robot.parameters
    velocity_limits = np.array([params.hip_velocity_limit, params.knee_velocity_limit])
    for side in LEG_SIDES:
        robot.set_leg_velocity(v, side, *rng.uniform(-1.0, 1.0, 2) * velocity_limits)
        robot.set_leg_velocity(a, side, *rng.uniform(-100.0, 100.0, 2))
    return q, v, a


def wheel_in_hip_frame(data: pin.Data, leg: LegIndices) -> np.ndarray:
    """Wheel-centre position in {O} [m] after ``pin.framesForwardKinematics``."""
    hip = data.oMf[leg.hip_frame_id]
    return hip.rotation.T @ (data.oMf[leg.wheel_center_frame_id].translation - hip.translation)


def planar_jacobian_from_pinocchio(
    robot: RobotModel, data: pin.Data, leg: LegIndices
) -> np.ndarray:
    """Pinocchio's 2x2 leg Jacobian in the paper's coordinates [m/rad].

    d(x, z)/d(q1, q2) of the wheel centre in {O}: the linear rows of the
    world-aligned frame Jacobian, rotated into {O}, restricted to the leg
    plane and to the hip and knee columns, times the joint signs. Needs
    ``pin.computeJointJacobians`` and ``pin.updateFramePlacements`` first.
    """
    jacobian = pin.getFrameJacobian(robot.model, data, leg.wheel_center_frame_id, _LWA)
    columns = jacobian[:3, [leg.hip_v_index, leg.knee_v_index]] * [leg.hip_sign, leg.knee_sign]
    return (data.oMf[leg.hip_frame_id].rotation.T @ columns)[_PLANE_ROWS]


def validate_planar_leg(
    robot: RobotModel,
    samples: int = 1000,
    seed: int = 0,
    tolerances: LegValidationTolerances | None = None,
) -> list[LegValidationResult]:
    """Compare the planar leg model with Pinocchio on ``samples`` random states.

    Per sample and leg: wheel position (eqs. 1-2) and lateral offset, the
    Jacobian (eq. 3), its time derivative against central finite differences
    of Pinocchio's Jacobian along q(t) = q + t qd, and the wheel acceleration
    a = Jd qd + J qdd (eq. 4) against Pinocchio's classical acceleration of the
    wheel-centre frame with the base at rest.
    """
    require_positive("samples", samples)
    tolerances = tolerances or LegValidationTolerances()
    model = robot.model
    data = model.createData()
    planar = robot.planar_leg
    params = robot.parameters
    rng = np.random.default_rng(seed)
    step = tolerances.finite_difference_step
    errors = {side: np.zeros(5) for side in LEG_SIDES}
    outward = {"left": 1.0, "right": -1.0}  # sign of the wheel's y offset in {O}

    for _ in range(samples):
        q, v, a = random_state(robot, rng)
        pin.forwardKinematics(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        measured = {}
        for side, leg in robot.legs.items():
            q1, q2 = robot.leg_configuration(q, side)
            dq1, dq2 = robot.leg_velocity(v, side)
            ddq1, ddq2 = robot.leg_velocity(a, side)
            position = wheel_in_hip_frame(data, leg)
            hip_rotation = data.oMf[leg.hip_frame_id].rotation
            acceleration = (
                hip_rotation.T
                @ pin.getFrameClassicalAcceleration(
                    model, data, leg.wheel_center_frame_id, _LWA
                ).linear
            )
            measured[side] = (
                np.abs(np.subtract(planar.wheel_position(q1, q2), position[_PLANE_ROWS])).max(),
                abs(position[1] - outward[side] * params.wheel_lateral_offset),
                np.abs(
                    planar.jacobian_matrix(q1, q2)
                    - planar_jacobian_from_pinocchio(robot, data, leg)
                ).max(),
                np.asarray(planar.jacobian_derivative(q1, q2, dq1, dq2)),
                np.abs(
                    np.subtract(
                        planar.wheel_acceleration(q1, q2, dq1, dq2, ddq1, ddq2),
                        acceleration[_PLANE_ROWS],
                    )
                ).max(),
            )
        finite_difference: dict[str, np.ndarray] = {}
        for sign in (1.0, -1.0):
            shifted = pin.integrate(model, q, sign * step * v)
            pin.computeJointJacobians(model, data, shifted)
            pin.updateFramePlacements(model, data)
            for side, leg in robot.legs.items():
                jac = planar_jacobian_from_pinocchio(robot, data, leg).ravel()
                finite_difference[side] = finite_difference.get(side, 0.0) + sign * jac / (
                    2.0 * step
                )
        for side in LEG_SIDES:
            pos_err, lat_err, jac_err, jdot, acc_err = measured[side]
            jdot_err = np.abs(jdot - finite_difference[side]).max()
            # np.maximum propagates NaN, so a NaN anywhere fails the check.
            errors[side] = np.maximum(errors[side], [pos_err, lat_err, jac_err, jdot_err, acc_err])
    return [LegValidationResult(side, samples, *map(float, errors[side])) for side in LEG_SIDES]
