"""DIABLO's leg-length (height) controller (Section III-C, eqs. 16-17).

Per leg, with L the leg length |OC| of the planar model:

    dF  = m_ff Ldd_d + kp (L_d - L) + kd (Ld_d - Ld)                 (eq. 16)
    tau = J(q)^T (dF + m_g g) u,   u = OC / |OC|                     (eq. 17)

- The paper writes Ldd_d alone in eq. (16); a force needs a mass, so the
  feedforward is m_ff Ldd_d with m_ff the mass a leg carries.
- (dF + m_g g) is the force the leg exerts on the wheel axle along u (away
  from the hip), the direction in which the leg length acts. J^T maps it onto
  both joints; the hip part is zero, because J's first column (rotating the
  whole leg about O) is perpendicular to OC. So in the paper's coordinates a
  force along the leg is indeed carried by the knee alone; a vertical force
  would load the hip too.
- m_g g compensates the carried weight (the paper's m_H g).
- The knee's torque is saturated at its motor's limit. The hip's is J's first
  column against a force along u, zero up to rounding, so no limit can act on
  it and it has none.
- A NaN or infinite input holds the last finite torques (zero before the
  first), so a bad sample never reaches the motors.
- A leg folded to within ``FOLDED_LENGTH`` of its hip (equal links, q2 near
  pi) has no direction to push along (u is rounding noise there): no torque,
  and no length rate.

L_d, Ld_d, Ldd_d come from the caller: the nominal reference for the
baseline, the admittance's adjusted reference for the proposed method.
"""

import math
from dataclasses import dataclass

from ..model.planar_leg import PlanarLeg
from ..validation import require_nonnegative, require_positive

FOLDED_LENGTH = 1e-6  # [m] |OC| below which the leg's direction u is not defined


@dataclass(frozen=True)
class HeightControllerParameters:
    """PD gains, feedforward masses and limits of eqs. (16)-(17), per leg.

    Default gains (ours; the paper gives none): for the 7.7 kg a leg of the
    shipped robot carries, kp = 3000 N/m and kd = 200 N s/m place the leg's
    vertical mode at 19.7 rad/s (3.1 Hz) with damping ratio 0.66.
    """

    feedforward_mass: float  # m_ff [kg] per leg
    gravity_compensation_mass: float  # m_g [kg] per leg
    stiffness: float = 3000.0  # kp [N/m]
    damping: float = 200.0  # kd [N s/m]
    knee_effort_limit: float = 90.0  # [N m]
    gravity: float = 9.81  # [m/s^2]

    def __post_init__(self) -> None:
        require_nonnegative("feedforward_mass", self.feedforward_mass)
        require_nonnegative("gravity_compensation_mass", self.gravity_compensation_mass)
        require_positive("stiffness kp", self.stiffness)
        require_nonnegative("damping kd", self.damping)
        require_positive("knee_effort_limit", self.knee_effort_limit)
        require_positive("gravity", self.gravity)


class HeightController:
    """Eqs. (16)-(17) for one leg, in plain floats."""

    __slots__ = ("_leg", "last_torques", "leg_force", "parameters")

    def __init__(self, leg: PlanarLeg, parameters: HeightControllerParameters) -> None:
        self._leg = leg
        self.parameters = parameters
        self.reset()

    def reset(self) -> None:
        """The controller has no state but its last output."""
        self.leg_force = 0.0
        self.last_torques = (0.0, 0.0)

    def step(
        self,
        q1: float,
        q2: float,
        dq1: float,
        dq2: float,
        length_desired: float,
        rate_desired: float = 0.0,
        acceleration_desired: float = 0.0,
        extra_force: float = 0.0,
    ) -> tuple[float, float]:
        """(tau_hip, tau_knee) [N m] tracking L_d [m], Ld_d [m/s], Ldd_d [m/s^2].

        ``extra_force`` [N] is added to dF along the leg (a suspension law's
        own term, e.g. a skyhook's).
        """
        # One isfinite on the sum: NaN and inf propagate through addition.
        if not math.isfinite(
            q1 + q2 + dq1 + dq2 + length_desired + rate_desired + acceleration_desired + extra_force
        ):
            return self.last_torques
        params = self.parameters
        # One Jacobian gives the wheel's position too, (x, z) = (j21, -j11), so
        # |OC| = hypot(x, z) and d|OC|/dt = (x j12 + z j22) dq2 / |OC| (the q1
        # column is perpendicular to OC).
        j11, j12, j21, j22 = self._leg.jacobian(q1, q2)
        x, z = j21, -j11
        length = math.hypot(x, z)
        rate = (x * j12 + z * j22) * dq2 / length if length > FOLDED_LENGTH else 0.0
        force = (
            params.feedforward_mass * acceleration_desired
            + params.stiffness * (length_desired - length)
            + params.damping * (rate_desired - rate)
            + params.gravity_compensation_mass * params.gravity
            + extra_force
        )
        self.leg_force = force  # [N] dF + m_g g, along u
        scale = force / length if length > FOLDED_LENGTH else 0.0
        f_x, f_z = x * scale, z * scale
        knee_limit = params.knee_effort_limit
        tau_knee = j12 * f_x + j22 * f_z
        self.last_torques = (
            j11 * f_x + j21 * f_z,  # zero up to rounding (module doc)
            min(max(tau_knee, -knee_limit), knee_limit),
        )
        return self.last_torques
