"""The CoM of what the legs carry, in the legs' base frame {O}, at any leg configuration.

{O} here: the body's axes, its origin midway between the two hips' {O}
(``wbr_<side>_hip``), where the planar leg model puts the axle at
(j21, -j11); for a robot whose body frame is not at the hips (Upkie's is
16 cm above them) the body frame's origin would be the wrong one.

Everything but the wheels: the body and both legs' thighs and shanks. The
legs are planar chains turning about parallel axes: the thigh's CoM turns
with q1, the shank's with q1 + q2 (the paper's angles), so the CoM is
linear in (cos q1, sin q1, cos(q1 + q2), sin(q1 + q2)) of each leg, and
therefore, exactly, in the entries of each leg's Jacobian (eq. 3), which
are those four scaled and summed (j12 = L2 cos(q1 + q2), j11 - j12 = L1 cos q1,
and the same with sines):

    c(q) = c0 + sum over legs of (p11 j11 + p12 j12 + p21 j21 + p22 j22),

each p a constant (x, z) vector, and its rate follows from the Jacobian's
own, Jd11 = -(j21 dq1 + j22 dq2), Jd12 = -j22 dq12, Jd21 = j11 dq1 + j12 dq2,
Jd22 = j12 dq12 (dq12 = dq1 + dq2), with no trigonometry beyond the
Jacobian's. The coefficients are fitted to Pinocchio's CoM on sampled
configurations, and the fit's residual is checked: a leg that is not such a
chain (a link off the plane's rotation) is refused rather than approximated.

A heavy leg moves this CoM in the body as it swings; the balance
controller's lean is measured to it (``balance_controller``), from the
Jacobians it has already computed.
"""

import numpy as np
import pinocchio as pin

from ..exceptions import UrdfError
from .robot_model import RobotModel

SIDES = ("left", "right")
# Configurations the fit samples, and the largest residual it accepts [m].
FIT_SAMPLES = 40
FIT_TOLERANCE = 1e-9


def carried_inertia(robot: RobotModel, data: pin.Data) -> pin.Inertia:
    """Everything but the wheels, in the world frame of ``data``'s placements."""
    wheels = {leg.wheel_joint_id for leg in robot.legs.values()}
    total = pin.Inertia.Zero()
    for joint in range(1, robot.model.njoints):
        if joint not in wheels:
            total += data.oMi[joint].act(robot.model.inertias[joint])
    return total


def _carried_com(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """(x, z) [m] in {O} of everything but the wheels at configuration ``q``."""
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    body = data.oMf[robot.body_frame_id]
    local = body.actInv(carried_inertia(robot, data).lever) - robot.hips_in_body()
    return np.array([local[0], local[2]])


def _basis(jacobians: tuple[tuple[float, ...], tuple[float, ...]]) -> list[float]:
    return [1.0, *jacobians[0], *jacobians[1]]


class CarriedCom:
    """c(q) and its rate in {O}; see the module doc."""

    def __init__(self, robot: RobotModel) -> None:
        rng = np.random.default_rng(0)
        low, high = robot.knee_range()
        leg = robot.planar_leg
        rows, targets = [], []
        for _ in range(FIT_SAMPLES):
            q = pin.neutral(robot.model)
            jacobians = []
            for side in SIDES:
                q1, q2 = float(rng.uniform(-1.0, 1.0)), float(rng.uniform(low, high))
                robot.set_leg_configuration(q, side, q1, q2)
                jacobians.append(leg.jacobian(q1, q2))
            rows.append(_basis((jacobians[0], jacobians[1])))
            targets.append(_carried_com(robot, q))
        basis, com = np.array(rows), np.array(targets)
        coefficients, *_ = np.linalg.lstsq(basis, com, rcond=None)
        residual = float(np.abs(basis @ coefficients - com).max())
        if residual > FIT_TOLERANCE:
            raise UrdfError(
                f"the carried CoM of {robot.name!r} is not that of planar legs: the fit "
                f"misses it by {residual:.3g} m (at most {FIT_TOLERANCE:g} m allowed); "
                "are the hip and knee axes parallel?"
            )
        self.leg = leg
        self.mass = robot.parameters.supported_mass  # [kg]
        self.coefficients = coefficients  # (9, 2): c0, then per leg p11, p12, p21, p22
        self.residual = residual  # [m]
        self._x = tuple(map(float, coefficients[:, 0]))
        self._z = tuple(map(float, coefficients[:, 1]))

    def at(
        self,
        left_q1: float,
        left_q2: float,
        right_q1: float,
        right_q2: float,
        left_dq1: float,
        left_dq2: float,
        right_dq1: float,
        right_dq2: float,
    ) -> tuple[float, float, float, float]:
        """(x, z, xd, zd) [m, m/s] from each leg's (q1, q2) [rad] and rates [rad/s]."""
        return self.from_jacobians(
            self.leg.jacobian(left_q1, left_q2),
            self.leg.jacobian(right_q1, right_q2),
            left_dq1,
            left_dq2,
            right_dq1,
            right_dq2,
        )

    def from_jacobians(
        self,
        left: tuple[float, float, float, float],
        right: tuple[float, float, float, float],
        left_dq1: float,
        left_dq2: float,
        right_dq1: float,
        right_dq2: float,
    ) -> tuple[float, float, float, float]:
        """:meth:`at` from each leg's Jacobian (eq. 3, row-major) and joint rates.

        Unrolled: the balance calls it every control period.
        """
        x0, xa, xb, xc, xd, xe, xf, xg, xh = self._x
        z0, za, zb, zc, zd, ze, zf, zg, zh = self._z
        a11, a12, a21, a22 = left
        b11, b12, b21, b22 = right
        left12, right12 = left_dq1 + left_dq2, right_dq1 + right_dq2
        # The Jacobians' rates (module doc).
        da11, da12 = -(a21 * left_dq1 + a22 * left_dq2), -a22 * left12
        da21, da22 = a11 * left_dq1 + a12 * left_dq2, a12 * left12
        db11, db12 = -(b21 * right_dq1 + b22 * right_dq2), -b22 * right12
        db21, db22 = b11 * right_dq1 + b12 * right_dq2, b12 * right12
        return (
            x0
            + xa * a11
            + xb * a12
            + xc * a21
            + xd * a22
            + xe * b11
            + xf * b12
            + xg * b21
            + xh * b22,
            z0
            + za * a11
            + zb * a12
            + zc * a21
            + zd * a22
            + ze * b11
            + zf * b12
            + zg * b21
            + zh * b22,
            xa * da11
            + xb * da12
            + xc * da21
            + xd * da22
            + xe * db11
            + xf * db12
            + xg * db21
            + xh * db22,
            za * da11
            + zb * da12
            + zc * da21
            + zd * da22
            + ze * db11
            + zf * db12
            + zg * db21
            + zh * db22,
        )
