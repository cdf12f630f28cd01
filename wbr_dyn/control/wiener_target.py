"""The head's height target: the best causal filter of the wheels' path for a terrain spectrum.

A stabilizer without terrain preview knows the wheels' path w only up to
now. The head's reference r is w through a zero-phase low-pass R (the
primary reference: follow slow terrain, reject fast), so the best head any
causal controller can give is a causal filter of w, and the bound of
``analysis/bounds/causal_bound.py`` is that filter fitted to given runs. Here the
filter is designed instead, for terrain given by its spectrum, as a Wiener
(H2) problem that includes the legs and the estimator:

    head       Z = T (W + L_d),       L_d = G E V,     V = j omega W,
    minimise   integral |Z / W - R|^2 (1 + lambda^2 omega^2) S_W d omega

over the causal finite impulse responses G with ``memory`` seconds of
past, where

- T = (k_d s + k_p) / (m s^2 + k_d s + k_p) is the leg servo (DIABLO's
  height controller, eqs. 16-17, on the mass a leg carries) that makes the
  leg length follow L_d,
- E = (tau s / (tau s + 1))^2 is what the wheels' vertical velocity V
  reaches the filter through (:class:`~wbr_dyn.estimation.wheel_path_velocity.WheelPathVelocity`:
  two washouts, so that an accelerometer bias leaves no offset),
- R = 1 / (1 + (f / f_c)^4) is the reference's low-pass (a second-order
  Butterworth run forwards and backwards),
- lambda [s] weighs the head's velocity error against its height error,
- S_W is the terrain's spectrum as the wheels meet it (:class:`TerrainSpectrum`).

With C = (R - T) / (j omega) the cost is integral |T E G - C|^2 (1 +
lambda^2 omega^2) S_V d omega, S_V = omega^2 S_W the spectrum of V, whose
minimiser solves the Toeplitz normal equations

    sum_k g_k rho[j - k] = gamma[j],   j = 0..N-1,

with rho the autocovariance of the weighted input |T E|^2 S_V (1 +
lambda^2 omega^2) and gamma its cross-covariance with the target, the inverse
FFT of C conj(T E) S_V (1 + lambda^2 omega^2). The design sees no terrain but the
spectrum, so it carries over to terrain of the same family and not to a
single sine of the reference's own frequency, which a filter fitted to that
sine predicts.
"""

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg

from ..exceptions import ParameterError
from ..validation import require_nonnegative, require_positive

REFERENCE_CUTOFF = 0.5  # [Hz] the primary reference's low-pass (analysis.measure.references)
NOMINAL_SPATIAL_FREQUENCY = 0.1  # n_0 [cycles/m] of ISO 8608
BRIDGED_ROLL_OFF = 2.0  # [-] the wheel path's extra fall above ISO 8608's band
_FFT_OVERSAMPLING = 32  # FFT length over the filter's taps, for the covariances


@dataclass(frozen=True)
class TerrainSpectrum:
    """ISO 8608 road profiles, as the wheels meet them at the robot's speeds.

    G_d(n) = G_d(n_0) (n / n_0)^-w + G_g (n / n_0)^-4 [m^3] over spatial
    frequencies n [cycles/m] between ``lowest`` and ``highest``, n_0 = 0.1
    cycles/m: ISO's profile and, with ``grade`` G_g > 0, grades that persist
    (ramps: the road's slope a random walk, not white). At speed u the
    wheels' path has the one-sided temporal spectrum G_d(f / u) / u [m^2/Hz],
    its vertical velocity (2 pi f)^2 times that; ``speeds`` are equally
    likely. The default roughness is ISO 8608's class B (its geometric mean).
    """

    roughness: float = 64e-6  # G_d(n_0) [m^3]
    waviness: float = 2.0  # w [-]; 2: the road's slope is white noise
    grade: float = 0.0  # G_g [m^3] of the persisting grades; 0: ISO's profile alone
    lowest: float = 0.011  # [cycles/m] ISO 8608's lowest
    highest: float = 2.83  # [cycles/m] ISO 8608's highest
    speeds: tuple[float, ...] = (0.2, 0.5, 0.8, 1.0)  # [m/s]

    def __post_init__(self) -> None:
        require_positive("roughness", self.roughness)
        require_positive("waviness", self.waviness)
        require_nonnegative("grade", self.grade)
        require_positive("lowest spatial frequency", self.lowest)
        if not self.highest > self.lowest:
            raise ParameterError(
                f"highest spatial frequency must be > lowest ({self.lowest!r} cycles/m), "
                f"got {self.highest!r}"
            )
        if not self.speeds:
            raise ParameterError("speeds must name at least one speed [m/s]")
        for speed in self.speeds:
            require_positive("speed", speed)

    def velocity_spectrum(self, frequency: np.ndarray) -> np.ndarray:
        """S_V [m^2/s^2/Hz] at ``frequency`` [Hz], one-sided, averaged over the speeds.

        Outside ISO 8608's band the profile is held at the band's edge below
        ``lowest``; above ``highest`` it falls by (highest / n)^BRIDGED_ROLL_OFF
        more: the wheels' path is the envelope of a rolling wheel, whose slope
        is continuous even over a curb, so its slope's spectrum falls as n^-2.
        No frequency is left without terrain, so the design amplifies none.
        """
        frequency = np.asarray(frequency, dtype=float)
        total = np.zeros_like(frequency)
        for speed in self.speeds:
            spatial = np.maximum(frequency / speed, self.lowest)
            relative = spatial / NOMINAL_SPATIAL_FREQUENCY
            profile = self.roughness * relative ** (-self.waviness)
            if self.grade > 0.0:
                profile = profile + self.grade * relative**-4.0
            bridged = np.minimum(self.highest / spatial, 1.0) ** BRIDGED_ROLL_OFF
            total += (2.0 * math.pi * frequency) ** 2 * profile * bridged / speed
        return total / len(self.speeds)


@dataclass(frozen=True)
class LegServo:
    """The leg-length servo T(s) of one leg: its carried mass and PD gains."""

    mass: float  # m [kg]
    stiffness: float  # k_p [N/m]
    damping: float  # k_d [N s/m]

    def __post_init__(self) -> None:
        require_positive("servo mass", self.mass)
        require_positive("servo stiffness", self.stiffness)
        require_nonnegative("servo damping", self.damping)

    def response(self, frequency: np.ndarray) -> np.ndarray:
        """T(j omega), complex."""
        s = 2j * math.pi * np.asarray(frequency, dtype=float)
        return (self.damping * s + self.stiffness) / (
            self.mass * s * s + self.damping * s + self.stiffness
        )

    def transfer_function(self) -> tuple[list[float], list[float]]:
        """Numerator and denominator of T, highest power of s first."""
        return [self.damping, self.stiffness], [self.mass, self.damping, self.stiffness]


@dataclass(frozen=True)
class TargetDesign:
    """What the target filter is designed for (module doc)."""

    spectrum: TerrainSpectrum = field(default_factory=TerrainSpectrum)
    reference_cutoff: float = REFERENCE_CUTOFF  # f_c [Hz]
    # lambda [s]; :meth:`balanced` sets it by the rule of balanced_velocity_weight
    velocity_weight: float = 0.1
    washout_time: float = 2.0  # tau [s] of the estimator's two washouts
    # [m/s] standard deviation of V_hat's white noise per sample: the legs' rate from
    # joint velocities noisy by 5e-3 rad/s through a 0.2 m lever
    velocity_noise: float = 1e-3
    memory: float = 2.0  # [s] of the wheels' past the filter uses
    sampling_time: float = 0.001  # [s] the control period the taps are for

    def __post_init__(self) -> None:
        require_positive("reference_cutoff", self.reference_cutoff)
        require_nonnegative("velocity_weight", self.velocity_weight)
        require_positive("washout_time", self.washout_time)
        require_positive("velocity_noise", self.velocity_noise)
        require_positive("sampling_time", self.sampling_time)
        if not self.memory >= 2.0 * self.sampling_time:
            raise ParameterError(
                f"memory must cover at least two samples ({2.0 * self.sampling_time:g} s), "
                f"got {self.memory!r} s"
            )

    @classmethod
    def balanced(cls, spectrum: TerrainSpectrum | None = None, **fields: object) -> "TargetDesign":
        """The design whose lambda is :func:`balanced_velocity_weight` of its spectrum."""
        spectrum = spectrum or TerrainSpectrum()
        cutoff = float(fields.get("reference_cutoff", REFERENCE_CUTOFF))  # type: ignore[arg-type]
        weight = balanced_velocity_weight(spectrum, cutoff)
        return cls(spectrum=spectrum, velocity_weight=weight, **fields)  # type: ignore[arg-type]

    @property
    def taps(self) -> int:
        """N, the filter's length in samples."""
        return max(2, round(self.memory / self.sampling_time))

    def reference_response(self, frequency: np.ndarray) -> np.ndarray:
        """R(f) = 1 / (1 + (f / f_c)^4), real."""
        return 1.0 / (1.0 + (np.asarray(frequency, dtype=float) / self.reference_cutoff) ** 4)

    def washout_response(self, frequency: np.ndarray) -> np.ndarray:
        """E(j omega) = (tau s / (tau s + 1))^2, complex."""
        s_tau = 2j * math.pi * self.washout_time * np.asarray(frequency, dtype=float)
        return (s_tau / (s_tau + 1.0)) ** 2


def balanced_velocity_weight(spectrum: TerrainSpectrum, cutoff: float = REFERENCE_CUTOFF) -> float:
    """lambda [s] that makes both errors count relative to the rigid robot's.

    lambda^2 = integral |1 - R|^2 S_W / integral |1 - R|^2 omega^2 S_W: the
    rigid legs' (the baseline's) height error over its velocity error on the
    spectrum, so that the cost weighs each error by the baseline's, as the
    improvement targets do. Integrated from 1e-3 f_c to 1e3 f_c.
    """
    require_positive("reference_cutoff", cutoff)
    frequency = np.geomspace(1e-3 * cutoff, 1e3 * cutoff, 20001)
    velocity = spectrum.velocity_spectrum(frequency)
    error = (1.0 - 1.0 / (1.0 + (frequency / cutoff) ** 4)) ** 2 * velocity
    omega_squared = (2.0 * math.pi * frequency) ** 2
    return math.sqrt(
        float(np.trapezoid(error / omega_squared, frequency) / np.trapezoid(error, frequency))
    )


@functools.lru_cache(maxsize=16)
def design_taps(design: TargetDesign, servo: LegServo) -> np.ndarray:
    """The taps g_0..g_{N-1} [s] of G (module doc), read-only; L_d[n] = sum g_k V_hat[n-k]."""
    count = design.taps
    size = 1 << math.ceil(math.log2(_FFT_OVERSAMPLING * count))
    frequency = np.fft.rfftfreq(size, design.sampling_time)
    omega = 2.0 * math.pi * frequency
    servo_response = servo.response(frequency)
    plant = servo_response * design.washout_response(frequency)
    terrain = design.spectrum.velocity_spectrum(frequency)
    weight = 1.0 + (design.velocity_weight * omega) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        target = np.where(
            omega > 0.0,
            (design.reference_response(frequency) - servo_response) / (1j * omega),
            0.0,
        )
    # The noise reaches the filter beside E V: one-sided 2 sigma^2 T_s, white.
    noise = 2.0 * design.velocity_noise**2 * design.sampling_time
    power = (np.abs(plant) ** 2 * terrain + np.abs(servo_response) ** 2 * noise) * weight
    rho = np.fft.irfft(power, size)[:count]
    gamma = np.fft.irfft(target * np.conj(plant) * terrain * weight, size)[:count]
    taps = linalg.solve_toeplitz(rho, gamma)
    taps.setflags(write=False)
    return taps


def target_response(
    design: TargetDesign, servo: LegServo, taps: np.ndarray, frequency: np.ndarray
) -> np.ndarray:
    """The model's head over terrain Z / W = T (1 + j omega E G) at ``frequency`` [Hz]."""
    # scipy.signal takes a second to import: only here, so that a run of any other
    # controller does not wait for it
    from scipy import signal

    frequency = np.asarray(frequency, dtype=float)
    omega = 2.0 * math.pi * frequency
    filter_ = signal.freqz(taps, worN=omega * design.sampling_time)[1]
    return servo.response(frequency) * (
        1.0 + 1j * omega * design.washout_response(frequency) * filter_
    )
