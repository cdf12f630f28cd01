"""Karnopp's skyhook: the suspension's gains from a spring frequency and a damping ratio.

The law of :mod:`~wbr_dyn.suspension` with, for the mass m the legs carry,

    k = m (2 pi f_s)^2,  k_i = k / T_i,  c_sky = 2 zeta_sky m (2 pi f_s),

and a small passive damper c_p. For rigid tyres and a perfect velocity
estimate the terrain-to-head response is then

    Z_h / Z_g = (c_p s + k + k_i / s) / (m s^2 + (c_p + c_sky) s + k + k_i / s),

low-pass with corner f_s: the head follows terrain slower than that and
rides over faster terrain; the integral brings a resonance near
1 / (2 pi T_i) when it is fast against the spring (see ``wbr transmissibility``).
"""

import math
from dataclasses import dataclass, field

from .suspension import SuspensionLaw, SuspensionSettings
from .validation import require_nonnegative, require_positive


@dataclass(frozen=True)
class SkyhookParameters:
    """Design of the skyhook suspension (ours; see the module doc)."""

    spring_frequency: float = 1.0  # [Hz] f_s of the soft leg spring
    integral_time: float = 0.5  # [s] T_i of the leg-length integral
    sky_damping_ratio: float = 1.0  # [-] zeta_sky of the skyhook damper
    passive_damping: float = 30.0  # [N s/m] c_p, both legs
    settings: SuspensionSettings = field(default_factory=SuspensionSettings)

    def __post_init__(self) -> None:
        require_positive("spring_frequency", self.spring_frequency)
        require_positive("integral_time", self.integral_time)
        require_nonnegative("sky_damping_ratio", self.sky_damping_ratio)
        require_nonnegative("passive_damping", self.passive_damping)

    def law(self, carried_mass: float) -> SuspensionLaw:
        """The gains for a robot whose legs carry ``carried_mass`` [kg]."""
        require_positive("carried_mass", carried_mass)
        omega = 2.0 * math.pi * self.spring_frequency
        spring = carried_mass * omega * omega
        return SuspensionLaw(
            spring=spring,
            integral=spring / self.integral_time,
            passive_damping=self.passive_damping,
            sky_damping=2.0 * self.sky_damping_ratio * carried_mass * omega,
            settings=self.settings,
        )
