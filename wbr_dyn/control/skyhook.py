"""Karnopp's skyhook: the suspension's gains from a spring frequency and a damping ratio.

The law of :mod:`~wbr_dyn.control.suspension` with, for the mass m the legs carry,

    k = m (2 pi f_s)^2,  k_i = k / T_i,  c_sky = 2 zeta_sky m (2 pi f_s),

and a small passive damper c_p. For rigid tyres and a perfect velocity
estimate the terrain-to-head response is then

    Z_h / Z_g = (c_p s + k + k_i / s) / (m s^2 + (c_p + c_sky) s + k + k_i / s),

low-pass with corner f_s: the head follows terrain slower than that and
rides over faster terrain; the integral brings a resonance near
1 / (2 pi T_i) when it is fast against the spring (see ``wbr transmissibility``).

Between the spring's corner and (c_p + c_sky) / (2 pi m) the response
tends to c_p / (c_p + c_sky), with little phase: the passive damper drags
the head along with the wheels, the skyhook damper holds it in the world,
and their ratio sets the fraction of the terrain the head follows.
Karnopp's skyhook (the defaults: c_p small) holds the head still (0.58 at
1 Hz, 90 degrees behind), which a reference that follows the terrain at
0.5 Hz punishes; :meth:`SkyhookParameters.hybrid` (the ``hybrid-suspension``
controller) follows most of it with little lag (0.72 at 0.5 Hz, 0.65 at
1 Hz, 0.62 at 2 Hz, 0.57 at 5 Hz; 14-27 degrees behind).
"""

import math
from dataclasses import dataclass, field

from ..validation import require_nonnegative, require_positive
from .suspension import SuspensionLaw, SuspensionSettings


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

    @classmethod
    def hybrid(cls, settings: SuspensionSettings | None = None) -> "SkyhookParameters":
        """A hybrid of passive and skyhook damping: the head follows ~0.6 of the terrain.

        c_p = 650 N s/m against c_sky = 406 N s/m (zeta_sky 1.5 for the
        15.4 kg the shipped robot's legs carry): c_p / (c_p + c_sky) = 0.62,
        a 1.4 Hz spring, the leg's integral much slower than the spring
        (12 s). The best of ``studies/hybrid_gains.toml``: a grid in closed
        loop on the three paper terrains, scored by the mean of the head's z
        and v_z RMSE against the primary reference, each relative to the
        baseline's; fitted to those terrains (the study reports held-out ones
        beside). The best lies on the grid's edge in T_i, zeta_sky and c_p
        (docs/studies.md).
        """
        return cls(
            spring_frequency=1.4,
            integral_time=12.0,
            sky_damping_ratio=1.5,
            passive_damping=650.0,
            settings=settings or SuspensionSettings(),
        )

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
