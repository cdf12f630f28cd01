"""The joint torques that hold up a leg's own links: what the paper's massless leg leaves out.

A leg's hip and knee carry, besides the force at the axle, the weight of
the thigh and the shank (the wheel's weight arrives through the axle). With
the first moment of those links in {O}, M c_leg(q) (``carried_com``: the
per-leg terms of the carried CoM, linear in the leg's Jacobian entries,
times the carried mass), their potential energy in gravity
g_O = -g (R_zx, R_zz) along {O}'s x and z is

    V(q) = M g (R_zx c_x(q) + R_zz c_z(q)),

and the torques that hold them still are tau_g = dV/dq (paper convention):

    tau_g,hip  = M g (R_zx dc_x/dq1 + R_zz dc_z/dq1)
    tau_g,knee = M g (R_zx dc_x/dq2 + R_zz dc_z/dq2),

with R_zx, R_zz the world-z components of the body's x and z axes (the
IMU's), exact for any pitch. The Jacobian's entries turn with the angles as
dj11/dq1 = -j21, dj11/dq2 = dj12/dq1 = dj12/dq2 = -j22, dj21/dq1 = j11,
dj21/dq2 = dj22/dq1 = dj22/dq2 = j12. The estimator subtracts tau_g when
asked (``ForceEstimatorParameters.leg_weight``): the heavier a robot's legs,
the more the paper's massless legs miss.
"""

from .carried_com import CarriedCom
from .robot_model import RobotModel

SIDES = ("left", "right")


class LegWeight:
    """tau_g of one leg's links; see the module doc."""

    __slots__ = ("_coefficients", "_leg", "_weight")

    def __init__(self, robot: RobotModel, side: str, carried: CarriedCom | None = None) -> None:
        carried = carried or CarriedCom(robot)
        leg = SIDES.index(side)
        rows = carried.coefficients[1 + 4 * leg : 5 + 4 * leg]  # p11, p12, p21, p22 as (x, z)
        self._coefficients = tuple(tuple(map(float, row)) for row in rows)
        self._leg = robot.planar_leg
        self._weight = carried.mass * robot.parameters.gravity  # M g [N]

    def torques(
        self, q1: float, q2: float, body_x_axis_z: float, body_z_axis_z: float
    ) -> tuple[float, float]:
        """(hip, knee) [N m] that hold the leg's links still at (q1, q2) [rad]."""
        return self.torques_at(self._leg.jacobian(q1, q2), body_x_axis_z, body_z_axis_z)

    def torques_at(self, jacobian, body_x_axis_z, body_z_axis_z):  # floats or arrays alike
        """:meth:`torques` from the leg's Jacobian (j11, j12, j21, j22), eq. (3).

        Plain floats, or arrays of samples.
        """
        (p11x, p11z), (p12x, p12z), (p21x, p21z), (p22x, p22z) = self._coefficients
        j11, j12, j21, j22 = jacobian
        # dc/dq1 and dc/dq2 through the Jacobian's own derivatives (module doc).
        hip_x = -p11x * j21 - p12x * j22 + p21x * j11 + p22x * j12
        hip_z = -p11z * j21 - p12z * j22 + p21z * j11 + p22z * j12
        knee_x = -(p11x + p12x) * j22 + (p21x + p22x) * j12
        knee_z = -(p11z + p12z) * j22 + (p21z + p22z) * j12
        weight = self._weight
        return (
            weight * (body_x_axis_z * hip_x + body_z_axis_z * hip_z),
            weight * (body_x_axis_z * knee_x + body_z_axis_z * knee_z),
        )
