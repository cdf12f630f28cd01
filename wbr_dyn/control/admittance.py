"""Discrete admittance on the desired leg length (Section III-B, eqs. 10-15).

The continuous law (10),

    K (L' - L) + B (L'd - Ld) + M (L'dd - Ldd) = k_ad F_z,

is, with Delta L = L' - L (the adjusted minus the nominal desired length), a
mass-spring-damper driven by the force:

    M Delta_Ldd + B Delta_Ld + K Delta_L = k_ad F_z.

Backward differences (eqs. 11-12), Delta_Ld[k] = (Delta_L[k] - Delta_L[k-1]) / T
and Delta_Ldd[k] = (Delta_Ld[k] - Delta_Ld[k-1]) / T, turn it, after
multiplying by T^2, into the paper's difference equation (14):

    A0 Delta_L[k] + A1 Delta_L[k-1] + A2 Delta_L[k-2] = k_ad T^2 F_z[k],
    A0 = M + B T + K T^2,  A1 = -(2 M + B T),  A2 = M,

and L'[k] = L[k] + Delta_L[k] (eq. 13). Backward Euler is A-stable: the
recursion is stable for every positive K, B, M and T, and its static gain is
k_ad / K, as the continuous law's. With the sign of F_z of
``contact_force_estimator`` and k_ad > 0, a bump (F_z < 0) shortens the leg.

Delta L is saturated so that L' stays within the leg-length limits; the
saturated value is what the recursion remembers, so no wind-up.
"""

from dataclasses import dataclass

from ..exceptions import ParameterError
from ..validation import require_finite, require_interval, require_positive


@dataclass(frozen=True)
class AdmittanceParameters:
    """Gains of eq. (10) and the sampling time of eq. (14).

    For the whole head (the pair's F_z). Defaults (ours; the paper gives
    none): static compliance k_ad / K = 0.5 mm/N, natural frequency
    sqrt(K / M) = 15.8 rad/s (2.5 Hz), damping ratio
    B / (2 sqrt(K M)) = 0.71. At T = 1 ms the backward-difference step
    response then stays within 0.8% of the continuous one (the error grows
    about as omega T / 2).
    """

    stiffness: float = 2000.0  # K [N/m]
    damping: float = 180.0  # B [N s/m]
    inertia: float = 8.0  # M [kg]
    gain: float = 1.0  # k_ad [-]
    sampling_time: float = 0.001  # T [s]
    min_leg_length: float = 0.08  # [m] L' is kept within these limits
    max_leg_length: float = 0.27  # [m]

    def __post_init__(self) -> None:
        require_positive("stiffness K", self.stiffness)
        require_positive("damping B", self.damping)
        require_positive("inertia M", self.inertia)
        require_finite("gain k_ad", self.gain)
        require_positive("sampling_time T", self.sampling_time)
        require_interval(
            "min_leg_length", self.min_leg_length, "max_leg_length", self.max_leg_length
        )
        if self.min_leg_length <= 0.0:
            raise ParameterError(f"min_leg_length must be > 0, got {self.min_leg_length!r}")

    @property
    def coefficients(self) -> tuple[float, float, float]:
        """(A0, A1, A2) of eq. (15)."""
        m, b, k, t = self.inertia, self.damping, self.stiffness, self.sampling_time
        return (m + b * t + k * t * t, -(2.0 * m + b * t), m)


class DiscreteAdmittance:
    """Eq. (14) for one leg: F_z [N] in, adjusted desired leg length [m] out."""

    __slots__ = (
        "_a0",
        "_a1",
        "_a2",
        "_input_gain",
        "acceleration",
        "delta",
        "delta_previous",
        "parameters",
        "rate",
    )

    def __init__(self, parameters: AdmittanceParameters | None = None) -> None:
        self.parameters = parameters = parameters or AdmittanceParameters()
        self._a0, self._a1, self._a2 = parameters.coefficients
        self._input_gain = parameters.gain * parameters.sampling_time**2
        self.reset()

    def reset(self) -> None:
        """Delta L[k-1] = Delta L[k-2] = 0."""
        self.delta = 0.0  # [m] Delta L[k] after a step
        self.delta_previous = 0.0  # [m] Delta L[k-1] after a step
        self.rate = 0.0  # [m/s] backward difference of Delta L, eq. (11)
        self.acceleration = 0.0  # [m/s^2] second backward difference, eq. (12)

    def step(self, contact_force_z: float, nominal_leg_length: float) -> float:
        """One sample of eqs. (13)-(14): the adjusted desired leg length L' [m].

        The sampling time is the parameter T: call it once per period T.
        """
        delta = (
            self._input_gain * contact_force_z
            - self._a1 * self.delta
            - self._a2 * self.delta_previous
        ) / self._a0
        params = self.parameters
        low = params.min_leg_length - nominal_leg_length
        high = params.max_leg_length - nominal_leg_length
        delta = min(max(delta, low), high)
        period = params.sampling_time
        rate = (delta - self.delta) / period
        self.acceleration = (rate - self.rate) / period
        self.rate = rate
        self.delta_previous = self.delta
        self.delta = delta
        return nominal_leg_length + delta
