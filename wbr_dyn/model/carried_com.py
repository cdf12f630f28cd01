"""The CoM of what the legs carry, in the legs' base frame {O}, at any leg configuration.

{O} here: the body's axes, its origin midway between the two hips' {O}
(``wbr_<side>_hip``), where the planar leg model puts the axle at
(j21, -j11); for a robot whose body frame is not at the hips (Upkie's is
16 cm above them) the body frame's origin would be the wrong one.

Everything but the wheels: the body and both legs' thighs and shanks. The
legs are planar chains turning about parallel axes, so with the paper's
angles (q1, q2) of each leg the CoM is, exactly,

    c(q) = c0 + sum over legs of (a1 cos q1 + b1 sin q1
                                  + a2 cos(q1 + q2) + b2 sin(q1 + q2)),

each coefficient a constant (x, z) vector: the thigh's CoM turns with q1,
the shank's with q1 + q2, the knee's offset and the wheel's own parts
with them. The coefficients are fitted to Pinocchio's CoM on sampled
configurations, and the fit's residual is checked: a leg that is not such a
chain (a link off the plane's rotation) is refused rather than approximated.

A heavy leg moves this CoM in the body as it swings; the balance
controller's lean is measured to it (``balance_controller``).
"""

import math

import numpy as np
import pinocchio as pin

from ..exceptions import UrdfError
from .robot_model import RobotModel

SIDES = ("left", "right")
# Configurations the fit samples, and the largest residual it accepts [m].
FIT_SAMPLES = 40
FIT_TOLERANCE = 1e-9


def _carried_com(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """(x, z) [m] in {O} of everything but the wheels at configuration ``q``."""
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    legs = robot.legs.values()
    wheels = {leg.wheel_joint_id for leg in legs}
    total = pin.Inertia.Zero()
    for joint in range(1, model.njoints):
        if joint not in wheels:
            total += data.oMi[joint].act(model.inertias[joint])
    body = data.oMf[robot.body_frame_id]
    hips = np.mean([body.actInv(data.oMf[leg.hip_frame_id].translation) for leg in legs], axis=0)
    local = body.actInv(total.lever) - hips
    return np.array([local[0], local[2]])


def _basis(angles: tuple[float, ...]) -> list[float]:
    row = [1.0]
    for q1, q2 in (angles[0:2], angles[2:4]):
        row += [math.cos(q1), math.sin(q1), math.cos(q1 + q2), math.sin(q1 + q2)]
    return row


class CarriedCom:
    """c(q) and its rate in {O}; see the module doc."""

    def __init__(self, robot: RobotModel) -> None:
        rng = np.random.default_rng(0)
        low, high = robot.knee_range()
        rows, targets = [], []
        for _ in range(FIT_SAMPLES):
            q = pin.neutral(robot.model)
            angles = []
            for side in SIDES:
                q1, q2 = float(rng.uniform(-1.0, 1.0)), float(rng.uniform(low, high))
                robot.set_leg_configuration(q, side, q1, q2)
                angles += [q1, q2]
            rows.append(_basis(tuple(angles)))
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
        self.coefficients = coefficients  # (9, 2): c0, then per leg a1, b1, a2, b2
        self.residual = residual  # [m]
        self._x = tuple(map(float, coefficients[:, 0]))
        self._z = tuple(map(float, coefficients[:, 1]))

    def at(
        self,
        angles: tuple[float, float, float, float],
        rates: tuple[float, float, float, float],
    ) -> tuple[float, float, float, float]:
        """(x, z, xd, zd) [m, m/s] from (q1, q2) of the left then the right leg and
        their rates [rad, rad/s]."""
        x, z = self._x, self._z
        com_x, com_z, rate_x, rate_z = x[0], z[0], 0.0, 0.0
        for leg in (0, 1):
            q1, q2 = angles[2 * leg], angles[2 * leg + 1]
            dq1, dq12 = rates[2 * leg], rates[2 * leg] + rates[2 * leg + 1]
            c1, s1 = math.cos(q1), math.sin(q1)
            c2, s2 = math.cos(q1 + q2), math.sin(q1 + q2)
            k = 1 + 4 * leg
            com_x += x[k] * c1 + x[k + 1] * s1 + x[k + 2] * c2 + x[k + 3] * s2
            com_z += z[k] * c1 + z[k + 1] * s1 + z[k + 2] * c2 + z[k + 3] * s2
            rate_x += (x[k + 1] * c1 - x[k] * s1) * dq1 + (x[k + 3] * c2 - x[k + 2] * s2) * dq12
            rate_z += (z[k + 1] * c1 - z[k] * s1) * dq1 + (z[k + 3] * c2 - z[k + 2] * s2) * dq12
        return com_x, com_z, rate_x, rate_z
