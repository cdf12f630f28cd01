"""The robot standing still on flat ground, solved with the full rigid-body model.

For a leg length (and optionally a horizontal push on the body), find the
leg angle at which the robot balances with its body at a given pitch, then
solve Pinocchio's static equations of motion with the wheel contacts,

    g(q) = S^T tau + J_c(q)^T lambda + J_b(q)^T f_push,

for the joint torques tau and the contact forces lambda (least squares; the
lateral squeeze between the wheels is the one free internal force, and the
minimum-norm solution sets it to zero). J_c is the Jacobian of the wheel's
material point at the ground contact, r below the wheel centre, so rolling
enters through the wheel joint; J_b that of the body frame's origin, where
the push acts. This is the truth the planar estimator is checked against.
"""

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy import optimize

from ..estimation.contact_force_estimator import (
    ForceEstimatorParameters,
    LegForceEstimator,
    analytic_wheel_coupling,
)
from ..exceptions import ParameterError
from ..validation import require_finite
from .leg_weight import LegWeight
from .robot_model import RobotModel
from .urdf_structure import LEG_SIDES

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_BALANCE_TOLERANCE = 1e-10  # [N m] pitch moment left at the balanced leg angle
_BELOW_HIPS = 1e-3  # [rad] the legs at least this far below horizontal in a balanced stance


@dataclass(frozen=True)
class StaticStance:
    """A balanced standing pose and the forces that hold it."""

    leg_length: float  # [m]
    leg_angle: float  # [rad] paper convention, both legs
    q: np.ndarray  # Pinocchio configuration
    joint_torques: dict[str, tuple[float, float, float]]  # (hip, knee, wheel) [N m], paper signs
    contact_forces: dict[str, np.ndarray]  # ground on wheel, world frame [N]
    residual: float  # [N, N m] norm of the least-squares residual


def _skew(vector: np.ndarray) -> np.ndarray:
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _pose(robot: RobotModel, leg_length: float, leg_angle: float, pitch: float) -> np.ndarray:
    """Configuration with both legs at (length, angle) and the wheels on z = 0."""
    model, data = robot.model, robot.model.createData()
    q = pin.neutral(model)
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, pitch, 0.0)).coeffs()
    q1, q2 = robot.planar_leg.inverse_kinematics(leg_length, leg_angle)
    for side in LEG_SIDES:
        robot.set_leg_configuration(q, side, q1, q2)
    pin.framesForwardKinematics(model, data, q)
    lowest = data.oMf[robot.legs["left"].wheel_center_frame_id].translation[2]
    q[2] = robot.parameters.wheel_radius - lowest
    return q


def _pitch_moment(robot: RobotModel, q: np.ndarray, push: float) -> float:
    """Moment [N m] about the wheels' contact line of gravity and the push."""
    model, data = robot.model, robot.model.createData()
    com = pin.centerOfMass(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    contact_x = data.oMf[robot.legs["left"].wheel_center_frame_id].translation[0]
    body_height = data.oMf[robot.body_frame_id].translation[2]
    weight = robot.parameters.total_mass * robot.parameters.gravity
    return weight * (com[0] - contact_x) + body_height * push


def balanced_stance(
    robot: RobotModel, leg_length: float, horizontal_push: float = 0.0, pitch: float = 0.0
) -> StaticStance:
    """Solve the static stance at ``leg_length`` [m].

    ``horizontal_push`` [N] acts forward on the body frame's origin;
    ``pitch`` [rad] is the body's pitch about the world y axis. The leg angle
    that balances the pitch moment is found by the secant method from upright
    legs; where that ends elsewhere than with the legs below the hips (it can
    wander to a root with the legs up), by scipy's brentq over those angles.

    Raises:
        ParameterError: an input is not finite, or no leg angle with the legs below the
            hips balances the pitch moment (a push the legs cannot lean into).
    """
    for name, value in (
        ("leg_length", leg_length),
        ("horizontal_push", horizontal_push),
        ("pitch", pitch),
    ):
        require_finite(name, value)

    def moment(angle: float) -> float:
        return _pitch_moment(robot, _pose(robot, leg_length, angle, pitch), horizontal_push)

    a, b = -pitch, -pitch + 0.05
    fa, fb = moment(a), moment(b)
    for _ in range(50):
        if abs(fb) < _BALANCE_TOLERANCE or fb == fa:
            break
        a, b, fa = b, b - fb * (b - a) / (fb - fa), fb
        fb = moment(b)
    # The legs below the hips: the secant can wander to a root with the legs up.
    lowest, highest = -0.5 * math.pi + pitch + _BELOW_HIPS, 0.5 * math.pi + pitch - _BELOW_HIPS
    if not (abs(fb) < 1e-6 and lowest < b < highest):
        if not moment(lowest) * moment(highest) < 0.0:
            raise ParameterError(
                f"no balanced stance with the legs below the hips for leg_length {leg_length} m, "
                f"push {horizontal_push} N, pitch {pitch} rad: the pitch moment keeps its sign "
                "over every leg angle from horizontal back to horizontal forward"
            )
        b = optimize.brentq(moment, lowest, highest, xtol=1e-12)
    q = _pose(robot, leg_length, b, pitch)
    return _solve_forces(robot, q, leg_length, b, horizontal_push)


def _solve_forces(
    robot: RobotModel, q: np.ndarray, leg_length: float, leg_angle: float, push: float
) -> StaticStance:
    model, data = robot.model, robot.model.createData()
    gravity = pin.computeGeneralizedGravity(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    down = np.array([0.0, 0.0, -robot.parameters.wheel_radius])
    contact_jacobians = []
    for side in LEG_SIDES:
        wheel = pin.getFrameJacobian(model, data, robot.legs[side].wheel_frame_id, _LWA)
        contact_jacobians.append(wheel[:3] - _skew(down) @ wheel[3:])
    body = pin.getFrameJacobian(model, data, robot.body_frame_id, _LWA)[:3]
    actuated = np.zeros((model.nv, model.nv - 6))
    actuated[6:, :] = np.eye(model.nv - 6)
    system = np.hstack([actuated, *(jac.T for jac in contact_jacobians)])
    rhs = gravity - body.T @ np.array([push, 0.0, 0.0])
    solution, *_ = np.linalg.lstsq(system, rhs, rcond=None)
    residual = float(np.linalg.norm(system @ solution - rhs))
    torques_v = solution[: model.nv - 6]
    joint_torques = {}
    contact_forces = {}
    for index, (side, leg) in enumerate(robot.legs.items()):
        tau = np.zeros(model.nv)
        tau[6:] = torques_v
        joint_torques[side] = (
            leg.hip_sign * float(tau[leg.hip_v_index]),
            leg.knee_sign * float(tau[leg.knee_v_index]),
            leg.wheel_sign * float(tau[leg.wheel_v_index]),
        )
        offset = model.nv - 6 + 3 * index
        contact_forces[side] = solution[offset : offset + 3].copy()
    if not math.isfinite(residual):
        raise ParameterError(f"static stance solve failed at leg_length {leg_length} m")
    return StaticStance(leg_length, leg_angle, q, joint_torques, contact_forces, residual)


@dataclass(frozen=True)
class StaticForceComparison:
    """The planar estimate (eqs. 5-9) against the full model, one stance, left leg."""

    leg_length: float  # [m]
    horizontal_push: float  # [N]
    wheel_torque: float  # [N m]
    contact_force_z: float  # [N] ground on wheel, full model
    through_leg_force_z: float  # [N] contact force minus the wheel's weight
    estimate_z: float  # [N] support through the leg, k1 = k2 analytic
    estimate_uncoupled_z: float  # [N] the same with k1 = k2 = 0
    estimate_leg_weight_z: float  # [N] k analytic, the leg links' weight subtracted
    tolerance: float  # [N] the leg links' weight

    @property
    def error(self) -> float:
        """Estimate minus the force through the leg [N] (k analytic)."""
        return self.estimate_z - self.through_leg_force_z

    @property
    def uncoupled_error(self) -> float:
        """The same with k1 = k2 = 0 [N]."""
        return self.estimate_uncoupled_z - self.through_leg_force_z

    @property
    def leg_weight_error(self) -> float:
        """The same with the leg links' weight subtracted [N]: the statics exactly."""
        return self.estimate_leg_weight_z - self.through_leg_force_z

    @property
    def passed(self) -> bool:
        """Both estimates agree with the full model.

        The massless-leg one within the links' weight, the one that subtracts it
        to ``EXACT_TOLERANCE``.
        """
        return abs(self.error) <= self.tolerance and abs(self.leg_weight_error) <= EXACT_TOLERANCE


# [N] the estimate with the legs' weight subtracted is the statics, to rounding.
EXACT_TOLERANCE = 1e-6
# The stances compared by default: leg lengths across the knees' working range,
# and a push of this share of the robot's weight (30 N for DIABLO).
STANCE_COUNT = 5
PUSH_SHARE = 0.144


def compare_static_estimates(
    robot: RobotModel,
    leg_lengths: tuple[float, ...] | None = None,
    pushes: tuple[float, ...] | None = None,
) -> list[StaticForceComparison]:
    """Estimate vs full-model contact force on flat ground, per stance.

    The planar, massless leg sees the contact force minus the wheel's weight;
    what it misses beyond that is the leg links' own weight, which is the
    tolerance; with that weight subtracted (``leg_weight``) it is exact.
    Defaults: ``STANCE_COUNT`` leg lengths evenly inside the knees'
    working range (its ends left out), to the millimetre, no push and a push
    of ``PUSH_SHARE`` of the weight, to 0.1 N.
    """
    params = robot.parameters
    if leg_lengths is None:
        shortest, longest = robot.leg_length_range()
        inside = np.linspace(shortest, longest, STANCE_COUNT + 2)[1:-1]
        leg_lengths = tuple(round(float(length), 3) for length in inside)
    if pushes is None:
        pushes = (0.0, round(PUSH_SHARE * params.weight, 1))
    k_analytic = analytic_wheel_coupling(robot)
    weight = LegWeight(robot, "left")
    rows = []
    for leg_length in leg_lengths:
        for push in pushes:
            stance = balanced_stance(robot, leg_length, horizontal_push=push)
            rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
            q1, q2 = robot.leg_configuration(stance.q, "left")
            tau_hip, tau_knee, tau_wheel = stance.joint_torques["left"]
            estimates = []
            for (k1, k2), leg_weight in (
                (k_analytic, False),
                ((0.0, 0.0), False),
                (k_analytic, True),
            ):
                estimator = LegForceEstimator(
                    robot.planar_leg,
                    ForceEstimatorParameters(
                        mass=params.head_mass, k1=k1, k2=k2, leg_weight=leg_weight
                    ),
                    weight,
                )
                estimator.step(
                    q1,
                    q2,
                    tau_hip,
                    tau_knee,
                    tau_wheel,
                    rotation[2, 0],
                    rotation[2, 2],
                    params.gravity,
                )
                estimates.append(estimator.support_force_z)
            contact = float(stance.contact_forces["left"][2])
            rows.append(
                StaticForceComparison(
                    leg_length=leg_length,
                    horizontal_push=push,
                    wheel_torque=tau_wheel,
                    contact_force_z=contact,
                    through_leg_force_z=contact - params.wheel_mass * params.gravity,
                    estimate_z=estimates[0],
                    estimate_uncoupled_z=estimates[1],
                    estimate_leg_weight_z=estimates[2],
                    tolerance=params.leg_mass * params.gravity,
                )
            )
    return rows
