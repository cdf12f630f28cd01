"""The paper's 2-DoF planar leg model (Section II-A, eqs. 1-4).

Frame and signs (the paper's, and ours):

- The base frame {O} sits at the hip joint, fixed to the body: x forward,
  z up, y = z x x to the robot's left. The leg moves in the x-z plane.
- Angles are positive counter-clockwise when the plane is seen with x to the
  right and z up, i.e. positive about the -y axis.
- ``q1`` is the angle from the -z axis to the first serial link, ``q2`` the
  angle from the first to the second link (the paper's links OD and OB of the
  parallelogram; see ``urdf/README.md`` for their serial twins).
- Both links have the same length L.

The per-step functions take and return plain floats: for 2x2 math the
overhead of numpy arrays is ten times the arithmetic. Angles in [rad], rates
in [rad/s], lengths in [m], torques in [N m], forces in [N].
"""

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError, SingularLegError
from ..validation import require_finite, require_positive

# Default singularity threshold on |sin q2| = |det J| / L^2: below it the
# force solve refuses (|sin q2| = 0.05 is 2.9 deg from straight or folded,
# where the force along the leg is amplified 20x over the best pose).
DEFAULT_MIN_SINGULARITY_MEASURE = 0.05


@dataclass(frozen=True)
class PlanarLeg:
    """A 2-link planar leg with equal links of length ``link_length`` [m]."""

    link_length: float  # [m]

    def __post_init__(self) -> None:
        require_positive("link_length", self.link_length)

    def wheel_position(self, q1: float, q2: float) -> tuple[float, float]:
        """Wheel centre (x, z) in {O} [m], eqs. (1)-(2).

        x = L sin q1 + L sin(q1 + q2),  z = -L cos q1 - L cos(q1 + q2).
        """
        length = self.link_length
        q12 = q1 + q2
        return (
            length * (math.sin(q1) + math.sin(q12)),
            -length * (math.cos(q1) + math.cos(q12)),
        )

    def jacobian(self, q1: float, q2: float) -> tuple[float, float, float, float]:
        """Jacobian (j11, j12, j21, j22), row-major, [m/rad], eq. (3).

        [xd, zd] = J [q1d, q2d] with
        J = L [[cos q1 + cos(q1+q2), cos(q1+q2)],
               [sin q1 + sin(q1+q2), sin(q1+q2)]].

        Its first column is the wheel position turned by 90 degrees (turning
        the whole leg about O): (j11, j21) = (-z, x), so one call gives both.
        """
        length = self.link_length
        c1, s1 = math.cos(q1), math.sin(q1)
        c12, s12 = math.cos(q1 + q2), math.sin(q1 + q2)
        return (length * (c1 + c12), length * c12, length * (s1 + s12), length * s12)

    def jacobian_matrix(self, q1: float, q2: float) -> np.ndarray:
        """The Jacobian of eq. (3) as a 2x2 array [m/rad]."""
        return np.array(self.jacobian(q1, q2)).reshape(2, 2)

    def jacobian_derivative(
        self, q1: float, q2: float, dq1: float, dq2: float
    ) -> tuple[float, float, float, float]:
        """Time derivative of J along (dq1, dq2), row-major [m/(rad s)].

        Jd = L [[-s1 dq1 - s12 dq12, -s12 dq12],
                [ c1 dq1 + c12 dq12,  c12 dq12]],  dq12 = dq1 + dq2.
        """
        return _jacobian_derivative(self.jacobian(q1, q2), dq1, dq2)

    def wheel_velocity(self, q1: float, q2: float, dq1: float, dq2: float) -> tuple[float, float]:
        """Wheel-centre velocity (xd, zd) in {O} [m/s]: v = J(q) qd."""
        j11, j12, j21, j22 = self.jacobian(q1, q2)
        return (j11 * dq1 + j12 * dq2, j21 * dq1 + j22 * dq2)

    def wheel_acceleration(
        self, q1: float, q2: float, dq1: float, dq2: float, ddq1: float, ddq2: float
    ) -> tuple[float, float]:
        """Wheel-centre acceleration (a_x, a_z) in {O} [m/s^2], eq. (4).

        a = Jd(q, qd) qd + J(q) qdd.
        """
        jacobian = self.jacobian(q1, q2)
        j11, j12, j21, j22 = jacobian
        d11, d12, d21, d22 = _jacobian_derivative(jacobian, dq1, dq2)
        return (
            d11 * dq1 + d12 * dq2 + j11 * ddq1 + j12 * ddq2,
            d21 * dq1 + d22 * dq2 + j21 * ddq1 + j22 * ddq2,
        )

    def leg_length(self, q2: float) -> float:
        """Hip-to-wheel distance |OC| [m] = 2 L |cos(q2 / 2)|."""
        return 2.0 * self.link_length * abs(math.cos(0.5 * q2))

    def leg_length_rate(self, q2: float, dq2: float) -> float:
        """d|OC|/dt [m/s] = -L sin(q2 / 2) dq2, for |q2| < pi."""
        return -self.link_length * math.sin(0.5 * q2) * dq2

    @staticmethod
    def leg_angle(q1: float, q2: float) -> float:
        """Angle from -z to OC [rad], counter-clockwise: q1 + q2 / 2 (|q2| < pi).

        With equal links, OC = 2 L cos(q2/2) (sin(q1 + q2/2), -cos(q1 + q2/2)).
        """
        return q1 + 0.5 * q2

    @staticmethod
    def leg_angle_rate(dq1: float, dq2: float) -> float:
        """Rate of :meth:`leg_angle` [rad/s]: dq1 + dq2 / 2."""
        return dq1 + 0.5 * dq2

    def inverse_kinematics(
        self, leg_length: float, leg_angle: float, knee_sign: int = 1
    ) -> tuple[float, float]:
        """Joint angles (q1, q2) [rad] for a leg length [m] and leg angle [rad].

        q2 = knee_sign * 2 acos(|OC| / (2 L)),  q1 = leg_angle - q2 / 2.
        ``knee_sign`` picks the branch: +1 gives q2 > 0 (the URDF's range),
        -1 gives the mirror pose with q2 < 0.
        """
        require_finite("leg_length", leg_length)
        require_finite("leg_angle", leg_angle)
        if knee_sign not in (1, -1):
            raise ParameterError(f"knee_sign must be +1 or -1, got {knee_sign!r}")
        reach = 2.0 * self.link_length
        if not 0.0 < leg_length <= reach:
            raise ParameterError(
                f"leg_length {leg_length!r} m is out of reach; allowed (0, {reach}] m"
            )
        q2 = knee_sign * 2.0 * math.acos(leg_length / reach)
        return (leg_angle - 0.5 * q2, q2)

    @staticmethod
    def singularity_measure(q2: float) -> float:
        """|det J| / L^2 = |sin q2|, in [0, 1].

        1 at a right-angle knee (best conditioned), 0 at the straight leg
        (q2 = 0, the wheel at full reach) and the folded leg (q2 = pi, the wheel
        on the hip axis). Near 0, a force along the leg makes no joint torque,
        so it cannot be recovered from torques.
        """
        return abs(math.sin(q2))

    def solve_jacobian_transpose(
        self,
        q1: float,
        q2: float,
        tau1: float,
        tau2: float,
        min_singularity_measure: float = DEFAULT_MIN_SINGULARITY_MEASURE,
    ) -> tuple[float, float]:
        """Force (f_x, f_z) [N] in {O} with J(q)^T f = tau, the solve of eq. (8).

        f = (J^T)^-1 tau, by the closed-form 2x2 inverse, det J = L^2 sin q2.
        Raises :class:`SingularLegError` when ``singularity_measure(q2)`` is
        below ``min_singularity_measure``.
        """
        measure = abs(math.sin(q2))
        if not measure >= min_singularity_measure:
            raise SingularLegError(
                f"leg Jacobian near singular at q2 = {q2!r} rad: |sin q2| = "
                f"{measure:.3g} < {min_singularity_measure} (straight or folded leg)"
            )
        j11, j12, j21, j22 = self.jacobian(q1, q2)
        det = j11 * j22 - j12 * j21
        return ((j22 * tau1 - j21 * tau2) / det, (j11 * tau2 - j12 * tau1) / det)


def _jacobian_derivative(
    jacobian: tuple[float, float, float, float], dq1: float, dq2: float
) -> tuple[float, float, float, float]:
    """Jd from J's entries: L c12 = j12, L s12 = j22, L c1 = j11 - j12, L s1 = j21 - j22."""
    j11, j12, j21, j22 = jacobian
    dq12 = dq1 + dq2
    return (
        -(j21 - j22) * dq1 - j22 * dq12,
        -j22 * dq12,
        (j11 - j12) * dq1 + j12 * dq12,
        j12 * dq12,
    )
