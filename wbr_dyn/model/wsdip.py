"""The wheeled spring-damper inverted pendulum, vertically (Section II-B).

The robot as a point mass m at the hip on massless legs whose length the
height controller (eqs. 16-17) holds like a spring kp and damper kd (both
legs together), with the wheels following the terrain height z_g rigidly.
With the admittance (eqs. 10-15) in the loop, the legs' reference moves by
Delta L driven by the estimated force F_z of eq. (9). For massless legs F_z
is, about equilibrium, -(m - m_e) zdd_h with m_e the estimator's mass: the
admittance feeds back the head's acceleration with the gain
c = k_ad (m - m_e).

Deviations from equilibrium, state x = [z_h, zd_h, Delta_L, Delta_Ld],
input u = [z_g, zd_g]:

    m zdd_h       = kp (Delta_L - z_h + z_g) + kd (Delta_Ld - zd_h + zd_g) + m_ff Delta_Ldd
    M Delta_Ldd   = -B Delta_Ld - K Delta_L - c zdd_h

and from terrain height to head height, P = kp + kd s, A = M s^2 + B s + K,

    Z_h / Z_g = P A / ((m s^2 + P) A + c s^2 (P + m_ff s^2)),

which is P / (m s^2 + P) without the admittance (c = 0). Its gain is 1 at low
frequency (the head follows slow terrain) and falls at high frequency.
"""

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..validation import require_finite, require_nonnegative, require_positive

if TYPE_CHECKING:  # the controller's parameters, read by attribute (no import cycle)
    from ..control.admittance import AdmittanceParameters
    from ..control.head_stabilizer import HeadStabilizerParameters


def second_order_mode(mass: float, stiffness: float, damping: float) -> tuple[float, float]:
    """Natural frequency [rad/s] and damping ratio of m xdd + b xd + k x = 0."""
    require_positive("mass", mass)
    require_positive("stiffness", stiffness)
    return math.sqrt(stiffness / mass), damping / (2.0 * math.sqrt(stiffness * mass))


@dataclass(frozen=True)
class WsdipModel:
    """Vertical W-SDIP of one leg, with or without the admittance."""

    mass: float  # m [kg] carried by the legs
    leg_stiffness: float  # kp [N/m] of the legs together
    leg_damping: float  # kd [N s/m]
    feedforward_mass: float = 0.0  # m_ff [kg]
    admittance: "AdmittanceParameters | None" = None
    estimator_mass: float = 0.0  # m_e [kg] of eq. (9)

    def __post_init__(self) -> None:
        require_positive("mass", self.mass)
        require_positive("leg_stiffness", self.leg_stiffness)
        require_nonnegative("leg_damping", self.leg_damping)
        require_nonnegative("feedforward_mass", self.feedforward_mass)
        require_finite("estimator_mass", self.estimator_mass)

    @classmethod
    def for_stabilizer(
        cls, parameters: "HeadStabilizerParameters", carried_mass: float
    ) -> "WsdipModel":
        """The robot carrying ``carried_mass`` [kg] with these controller settings.

        Two legs: twice one leg's height gains and feedforward mass. The
        admittance is in the loop when it is enabled in ``parameters``.
        """
        height = parameters.height
        return cls(
            mass=carried_mass,
            leg_stiffness=2.0 * height.stiffness,
            leg_damping=2.0 * height.damping,
            feedforward_mass=2.0 * height.feedforward_mass,
            admittance=parameters.admittance if parameters.admittance_enabled else None,
            estimator_mass=parameters.estimator.mass,
        )

    @property
    def acceleration_feedback(self) -> float:
        """c = k_ad (m - m_e) [kg]: the admittance's gain on the head's acceleration."""
        if self.admittance is None:
            return 0.0
        return self.admittance.gain * (self.mass - self.estimator_mass)

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D) of xd = A x + B u, z_h = C x + D u (module doc)."""
        m, kp, kd = self.mass, self.leg_stiffness, self.leg_damping
        if self.admittance is None:
            a = np.array([[0.0, 1.0], [-kp / m, -kd / m]])
            b = np.array([[0.0, 0.0], [kp / m, kd / m]])
            return a, b, np.array([[1.0, 0.0]]), np.zeros((1, 2))
        big_m, big_b, big_k = (
            self.admittance.inertia,
            self.admittance.damping,
            self.admittance.stiffness,
        )
        c, m_ff = self.acceleration_feedback, self.feedforward_mass
        det = m * big_m + c * m_ff
        if det <= 0.0:
            raise ValueError(f"m M + c m_ff must be > 0 for a proper model, got {det}")
        leg_row = np.array([-kp, -kd, kp, kd])  # R = kp (d - z_h) + kd (dd - zd_h) + input
        admittance_row = np.array([0.0, 0.0, -big_k, -big_b])  # S = -K d - B dd
        a = np.zeros((4, 4))
        a[0, 1] = a[2, 3] = 1.0
        a[1] = (big_m * leg_row + m_ff * admittance_row) / det
        a[3] = (-c * leg_row + m * admittance_row) / det
        b = np.zeros((4, 2))
        b[1] = big_m * np.array([kp, kd]) / det
        b[3] = -c * np.array([kp, kd]) / det
        return a, b, np.array([[1.0, 0.0, 0.0, 0.0]]), np.zeros((1, 2))

    def transfer_function(self) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of Z_h / Z_g, highest power first."""
        p = np.array([self.leg_damping, self.leg_stiffness])
        body = np.array([self.mass, 0.0, 0.0])
        if self.admittance is None:
            return p, np.polyadd(body, p)
        adm = self.admittance
        a = np.array([adm.inertia, adm.damping, adm.stiffness])
        s2 = np.array([1.0, 0.0, 0.0])
        numerator = np.polymul(p, a)
        feedforward = np.polyadd(p, self.feedforward_mass * s2)
        denominator = np.polyadd(
            np.polymul(np.polyadd(body, p), a),
            self.acceleration_feedback * np.polymul(s2, feedforward),
        )
        return numerator, denominator

    def frequency_response(self, frequencies: np.ndarray) -> np.ndarray:
        """Z_h / Z_g at ``frequencies`` [Hz], complex, from :meth:`transfer_function`."""
        from scipy import signal  # a second to import: not on a run's way to its first step

        omega = 2.0 * math.pi * np.atleast_1d(np.asarray(frequencies, dtype=float))
        return signal.freqs(*self.transfer_function(), worN=omega)[1]

    def modes(self) -> list[tuple[float, float]]:
        """(natural frequency [rad/s], damping ratio) of each closed-loop mode.

        One entry per complex pair or real pole, slowest first.
        """
        poles = np.linalg.eigvals(self.state_space()[0])
        kept = [pole for pole in poles if pole.imag >= 0.0]
        modes = [(float(abs(pole)), float(-pole.real / abs(pole))) for pole in kept]
        return sorted(modes)
