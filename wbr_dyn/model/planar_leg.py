"""The paper's 2-DoF planar leg model (Section II-A, eqs. 1-4).

Frame and signs (the paper's, and ours):

- The base frame {O} sits at the hip joint, fixed to the body: x forward,
  z up, y = z x x to the robot's left. The leg moves in the x-z plane.
- Angles are positive counter-clockwise when the plane is seen with x to the
  right and z up, i.e. positive about the -y axis.
- ``q1`` is the angle from the -z axis to the first serial link, ``q2`` the
  angle from the first to the second link (the paper's links OD and OB of the
  parallelogram; see ``urdf/README.md`` for their serial twins).
- The first link (thigh) has length L1, the second (shank) L2; the paper's
  DIABLO has L1 = L2 = L, other wheeled bipeds do not.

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
    """A 2-link planar leg: thigh ``thigh_length`` [m], shank ``shank_length`` [m].

    ``shank_length`` 0 means equal links (the paper's). ``knee_sign`` is the
    branch the robot stands on (+1: q2 > 0), the default of
    :meth:`inverse_kinematics`.
    """

    thigh_length: float  # [m] L1, the thigh
    shank_length: float = 0.0  # [m] L2; 0: equal to the thigh
    knee_sign: int = 1

    def __post_init__(self) -> None:
        require_positive("thigh_length", self.thigh_length)
        if self.shank_length == 0.0:
            object.__setattr__(self, "shank_length", self.thigh_length)
        require_positive("shank_length", self.shank_length)
        if self.knee_sign not in (1, -1):
            raise ParameterError(f"knee_sign must be +1 or -1, got {self.knee_sign!r}")

    @property
    def reach(self) -> float:
        """Hip-to-wheel distance of the straight leg, L1 + L2 [m]."""
        return self.thigh_length + self.shank_length

    def wheel_position(self, q1: float, q2: float) -> tuple[float, float]:
        """Wheel centre (x, z) in {O} [m], eqs. (1)-(2).

        x = L1 sin q1 + L2 sin(q1 + q2),  z = -L1 cos q1 - L2 cos(q1 + q2).
        """
        thigh, shank = self.thigh_length, self.shank_length
        q12 = q1 + q2
        return (
            thigh * math.sin(q1) + shank * math.sin(q12),
            -thigh * math.cos(q1) - shank * math.cos(q12),
        )

    def jacobian(self, q1: float, q2: float) -> tuple[float, float, float, float]:
        """Jacobian (j11, j12, j21, j22), row-major, [m/rad], eq. (3).

        [xd, zd] = J [q1d, q2d] with
        J = [[L1 cos q1 + L2 cos(q1+q2), L2 cos(q1+q2)],
             [L1 sin q1 + L2 sin(q1+q2), L2 sin(q1+q2)]].

        Its first column is the wheel position turned by 90 degrees (turning
        the whole leg about O): (j11, j21) = (-z, x), so one call gives both.
        """
        thigh, shank = self.thigh_length, self.shank_length
        q12 = q1 + q2
        c12, s12 = shank * math.cos(q12), shank * math.sin(q12)
        return (thigh * math.cos(q1) + c12, c12, thigh * math.sin(q1) + s12, s12)

    def jacobian_matrix(self, q1: float, q2: float) -> np.ndarray:
        """The Jacobian of eq. (3) as a 2x2 array [m/rad]."""
        return np.array(self.jacobian(q1, q2)).reshape(2, 2)

    def jacobian_derivative(
        self, q1: float, q2: float, dq1: float, dq2: float
    ) -> tuple[float, float, float, float]:
        """Time derivative of J along (dq1, dq2), row-major [m/(rad s)].

        Jd = [[-L1 s1 dq1 - L2 s12 dq12, -L2 s12 dq12],
              [ L1 c1 dq1 + L2 c12 dq12,  L2 c12 dq12]],  dq12 = dq1 + dq2.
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
        """Hip-to-wheel distance |OC| [m] = sqrt(L1^2 + L2^2 + 2 L1 L2 cos q2)."""
        thigh, shank = self.thigh_length, self.shank_length
        return math.sqrt(
            max(thigh * thigh + shank * shank + 2.0 * thigh * shank * math.cos(q2), 0.0)
        )

    def leg_length_rate(self, q2: float, dq2: float) -> float:
        """d|OC|/dt [m/s] = -L1 L2 sin(q2) dq2 / |OC| (0 at a folded leg of equal links)."""
        return self.leg_length_and_rate(q2, dq2)[1]

    def leg_length_and_rate(self, q2: float, dq2: float) -> tuple[float, float]:
        """(|OC| [m], d|OC|/dt [m/s]) of :meth:`leg_length` and :meth:`leg_length_rate`.

        The length is computed once.
        """
        length = self.leg_length(q2)
        if length == 0.0:
            return length, 0.0
        return length, -self.thigh_length * self.shank_length * math.sin(q2) * dq2 / length

    def leg_angle(self, q1: float, q2: float) -> float:
        """Angle from -z to OC [rad], counter-clockwise: q1 + atan2(L2 sin q2, L1 + L2 cos q2).

        With equal links, q1 + q2 / 2 (|q2| < pi).
        """
        shank = self.shank_length
        return q1 + math.atan2(shank * math.sin(q2), self.thigh_length + shank * math.cos(q2))

    def leg_angle_rate(self, q2: float, dq1: float, dq2: float) -> float:
        """Rate of :meth:`leg_angle` [rad/s]: dq1 + dq2 (L2^2 + L1 L2 cos q2) / |OC|^2."""
        thigh, shank = self.thigh_length, self.shank_length
        square = thigh * thigh + shank * shank + 2.0 * thigh * shank * math.cos(q2)
        return dq1 + dq2 * (shank * shank + thigh * shank * math.cos(q2)) / square

    def inverse_kinematics(
        self, leg_length: float, leg_angle: float, knee_sign: int | None = None
    ) -> tuple[float, float]:
        """Joint angles (q1, q2) [rad] for a leg length [m] and leg angle [rad].

        cos q2 = (|OC|^2 - L1^2 - L2^2) / (2 L1 L2), q2 = knee_sign acos(.),
        q1 = leg_angle - atan2(L2 sin q2, L1 + L2 cos q2). ``knee_sign`` picks
        the branch (default: the leg's own): +1 gives q2 > 0, -1 the mirror
        pose with q2 < 0.
        """
        require_finite("leg_length", leg_length)
        require_finite("leg_angle", leg_angle)
        knee_sign = self.knee_sign if knee_sign is None else knee_sign
        if knee_sign not in (1, -1):
            raise ParameterError(f"knee_sign must be +1 or -1, got {knee_sign!r}")
        thigh, shank = self.thigh_length, self.shank_length
        shortest = abs(thigh - shank)
        if not shortest < leg_length <= self.reach:
            raise ParameterError(
                f"leg_length {leg_length!r} m is out of reach; allowed ({shortest:g}, "
                f"{self.reach:g}] m"
            )
        cosine = (leg_length * leg_length - thigh * thigh - shank * shank) / (2.0 * thigh * shank)
        q2 = knee_sign * math.acos(min(max(cosine, -1.0), 1.0))
        return (leg_angle - self.leg_angle(0.0, q2), q2)

    @staticmethod
    def singularity_measure(q2: float) -> float:
        """|det J| / (L1 L2) = |sin q2|, in [0, 1].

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

        f = (J^T)^-1 tau, by the closed-form 2x2 inverse, det J = L1 L2 sin q2.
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
    """Jd from J's entries: L2 c12 = j12, L2 s12 = j22, L1 c1 = j11 - j12, L1 s1 = j21 - j22."""
    j11, j12, j21, j22 = jacobian
    dq12 = dq1 + dq2
    return (
        -(j21 - j22) * dq1 - j22 * dq12,
        -j22 * dq12,
        (j11 - j12) * dq1 + j12 * dq12,
        j12 * dq12,
    )
