"""The joint torques that hold up a leg's own links: what the paper's massless leg leaves out.

A leg's hip and knee carry, besides the force at the axle, the weight of
the thigh and the shank (the wheel's weight arrives through the axle). With
the first moment of those links in {O}, M c_leg(q) (``carried_com``: the
per-leg terms of the carried CoM times the carried mass), their potential
energy in gravity g_O = -g (R_zx, R_zz) along {O}'s x and z is

    V(q) = M g (R_zx c_x(q) + R_zz c_z(q)),

and the torques that hold them still are tau_g = dV/dq (paper convention):

    tau_g,hip  = M g (R_zx dc_x/dq1 + R_zz dc_z/dq1)
    tau_g,knee = M g (R_zx dc_x/dq2 + R_zz dc_z/dq2),

with R_zx, R_zz the world-z components of the body's x and z axes (the
IMU's), exact for any pitch. The estimator subtracts them when asked
(``ForceEstimatorParameters.leg_weight``); DIABLO's light legs leave a few
newtons, Upkie's heavy ones a third of the wheel's load.
"""

import math

import numpy as np

from .carried_com import CarriedCom
from .robot_model import RobotModel

SIDES = ("left", "right")


class LegWeight:
    """tau_g of one leg's links; see the module doc."""

    __slots__ = ("_coefficients", "_weight")

    def __init__(self, robot: RobotModel, side: str, carried: CarriedCom | None = None) -> None:
        carried = carried or CarriedCom(robot)
        leg = SIDES.index(side)
        rows = carried.coefficients[1 + 4 * leg : 5 + 4 * leg]  # a1, b1, a2, b2 as (x, z)
        self._coefficients = tuple(tuple(map(float, row)) for row in rows)
        self._weight = robot.parameters.supported_mass * robot.parameters.gravity  # M g [N]

    def torques(
        self, q1: float, q2: float, body_x_axis_z: float, body_z_axis_z: float
    ) -> tuple[float, float]:
        """(hip, knee) [N m] that hold the leg's links still at (q1, q2) [rad]."""
        trig = (math.cos(q1), math.sin(q1), math.cos(q1 + q2), math.sin(q1 + q2))
        return self._hold(trig, body_x_axis_z, body_z_axis_z)

    def torque_arrays(
        self,
        q1: np.ndarray,
        q2: np.ndarray,
        body_x_axis_z: np.ndarray,
        body_z_axis_z: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`torques` over arrays of samples."""
        trig = (np.cos(q1), np.sin(q1), np.cos(q1 + q2), np.sin(q1 + q2))
        return self._hold(trig, body_x_axis_z, body_z_axis_z)

    def _hold(self, trig, body_x_axis_z, body_z_axis_z):  # floats or arrays alike
        (a1x, a1z), (b1x, b1z), (a2x, a2z), (b2x, b2z) = self._coefficients
        c1, s1, c12, s12 = trig
        knee_x, knee_z = b2x * c12 - a2x * s12, b2z * c12 - a2z * s12
        hip_x, hip_z = b1x * c1 - a1x * s1 + knee_x, b1z * c1 - a1z * s1 + knee_z
        weight = self._weight
        return (
            weight * (body_x_axis_z * hip_x + body_z_axis_z * hip_z),
            weight * (body_x_axis_z * knee_x + body_z_axis_z * knee_z),
        )
