"""The target filter's design against the closed-form Wiener filter and ISO 8608's formula."""

import dataclasses
import math

import numpy as np
import pytest
from scipy import signal

from wbr_dyn.control.wiener_target import (
    NOMINAL_SPATIAL_FREQUENCY,
    LegServo,
    TargetDesign,
    TerrainSpectrum,
    balanced_velocity_weight,
    design_taps,
    target_response,
)
from wbr_dyn.exceptions import ParameterError

# A leg servo far faster than the terrain (T = 1 below 10 Hz within 1e-4).
IDEAL_SERVO = LegServo(mass=1e-6, stiffness=1.0, damping=2e-3)


def _causal_part_of_the_reference(cutoff: float, frequency: np.ndarray) -> np.ndarray:
    """P(j omega): the partial fractions of B(s) B(-s) at its left-half-plane poles, with
    B the second-order Butterworth of ``cutoff`` [Hz] (the zero-phase reference R)."""
    omega = 2.0 * math.pi * cutoff
    butterworth = np.array([1.0, math.sqrt(2.0) * omega, omega * omega])
    mirrored = butterworth * np.array([1.0, -1.0, 1.0])
    residues, poles, _ = signal.residue([omega**4], np.polymul(butterworth, mirrored))
    s = 2j * math.pi * frequency
    return sum(r / (s - p) for r, p in zip(residues, poles, strict=True) if p.real < 0.0)


def test_white_slope_design_is_the_closed_form_wiener_filter():
    """For a random walk (white V), a perfect servo and estimator and the height error
    alone, the best causal estimate of the zero-phase low-passed path is its kernel's
    causal half plus the future's half lumped at now (E[w(t + tau) | past] = w(t)):
    Z / W = 1/2 + P(j omega)."""
    design = TargetDesign(
        spectrum=TerrainSpectrum(lowest=1e-6, highest=1e6),
        velocity_weight=0.0,
        washout_time=1e4,
        memory=8.0,
        sampling_time=0.002,
        velocity_noise=1e-7,
    )
    frequency = np.linspace(0.05, 3.0, 60)
    expected = 0.5 + _causal_part_of_the_reference(design.reference_cutoff, frequency)
    found = target_response(design, IDEAL_SERVO, design_taps(design, IDEAL_SERVO), frequency)
    # Discretisation: half a 2 ms sample of phase at 3 Hz is about 0.01.
    assert np.max(np.abs(found - expected)) < 0.015


def test_the_design_follows_slow_terrain_and_amplifies_no_fast_terrain():
    design = TargetDesign.balanced()
    servo = LegServo(7.7, 2994.0, 200.0)
    taps = design_taps(design, servo)
    slow = target_response(design, servo, taps, [0.02])
    assert abs(slow[0]) == pytest.approx(1.0, abs=0.02)
    # Above the reference's cutoff no terrain frequency is amplified: the design
    # sees terrain at every frequency, so it leaves none to grow.
    fast = target_response(design, servo, taps, np.linspace(design.reference_cutoff, 100.0, 996))
    assert np.max(np.abs(fast)) < 1.0


def test_velocity_spectrum_is_iso_8608s_inside_its_band_by_hand():
    spectrum = TerrainSpectrum(roughness=64e-6, waviness=2.0, speeds=(0.5,))
    frequency = np.array([0.1, 0.5, 1.0])  # [Hz] spatial 0.2, 1, 2 cycles/m
    spatial = frequency / 0.5
    profile = 64e-6 * (spatial / NOMINAL_SPATIAL_FREQUENCY) ** -2.0 / 0.5  # G_d(f/u)/u
    expected = (2.0 * math.pi * frequency) ** 2 * profile
    np.testing.assert_allclose(spectrum.velocity_spectrum(frequency), expected, rtol=1e-12)
    # Above the band the wheel's envelope: (highest / n)^2 on top of ISO's n^-2
    # profile, so V's spectrum falls as n^-2 (twice the frequency, a quarter).
    above = spectrum.velocity_spectrum(np.array([2.0 * 0.5 * spectrum.highest]))
    at_edge = spectrum.velocity_spectrum(np.array([0.5 * spectrum.highest]))
    assert above[0] == pytest.approx(at_edge[0] / 4.0, rel=1e-9)


def test_balanced_weight_does_not_depend_on_the_roughness_class():
    """The class G_d(n_0) scales both errors alike, so their ratio does not see it."""
    low = balanced_velocity_weight(TerrainSpectrum(roughness=16e-6))
    high = balanced_velocity_weight(TerrainSpectrum(roughness=1024e-6))
    assert low == pytest.approx(high, rel=1e-12)
    assert TargetDesign.balanced().velocity_weight == pytest.approx(
        balanced_velocity_weight(TerrainSpectrum())
    )


def test_taps_are_cached_and_read_only():
    design, servo = TargetDesign(), LegServo(7.7, 2994.0, 200.0)
    taps = design_taps(design, servo)
    assert design_taps(design, servo) is taps
    assert len(taps) == design.taps == 2000
    with pytest.raises(ValueError):
        taps[0] = 1.0


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: TerrainSpectrum(highest=0.001), "highest spatial frequency must be > lowest"),
        (lambda: TerrainSpectrum(speeds=()), "speeds must name at least one speed"),
        (lambda: TerrainSpectrum(speeds=(0.5, -1.0)), "speed must be > 0"),
        (lambda: TargetDesign(memory=0.001), "memory must cover at least two samples"),
        (lambda: TargetDesign(velocity_noise=0.0), "velocity_noise must be > 0"),
        (lambda: LegServo(0.0, 1.0, 1.0), "servo mass must be > 0"),
        (lambda: LegServo(1.0, 0.0, 1.0), r"^servo stiffness must be > 0, got 0.0$"),
        (lambda: LegServo(1.0, 1.0, -1.0), r"^servo damping must be >= 0, got -1.0$"),
        (lambda: TerrainSpectrum(lowest=0.5, highest=0.5), "highest spatial frequency"),
        (lambda: TerrainSpectrum(speeds=()), r"^speeds must name at least one speed \[m/s\]$"),
        (
            lambda: TargetDesign(memory=0.0015),
            r"^memory must cover at least two samples \(0.002 s\)",
        ),
        (lambda: dataclasses.replace(TargetDesign(), washout_time=-1.0), "washout_time"),
        (
            lambda: balanced_velocity_weight(TerrainSpectrum(), 0.0),
            r"^reference_cutoff must be > 0, got 0.0$",
        ),
    ],
)
def test_bad_design_parameters_say_what_is_allowed(make, message):
    with pytest.raises(ParameterError, match=message):
        make()


def test_a_grade_adds_an_n_to_the_minus_4_profile_by_hand():
    """G_d = G_d(n_0) (n / n_0)^-2 + G_g (n / n_0)^-4 inside ISO's band, one speed."""
    spectrum = TerrainSpectrum(roughness=64e-6, waviness=2.0, grade=1e-3, speeds=(0.5,))
    frequency = np.array([0.1, 0.5, 1.0])  # [Hz] spatial 0.2, 1, 2 cycles/m
    relative = frequency / 0.5 / NOMINAL_SPATIAL_FREQUENCY
    profile = (64e-6 * relative**-2.0 + 1e-3 * relative**-4.0) / 0.5
    expected = (2.0 * math.pi * frequency) ** 2 * profile
    np.testing.assert_allclose(spectrum.velocity_spectrum(frequency), expected, rtol=1e-12)
    with pytest.raises(ParameterError, match="grade"):
        TerrainSpectrum(grade=-1.0)


def test_the_designs_reference_and_washout_are_scipys_filters():
    """R is a second-order Butterworth at f_c run forwards and backwards, |H|^2 (scipy);
    E is two first-order washouts of time constant tau, (tau s / (tau s + 1))^2 (scipy)."""
    design = TargetDesign.balanced(TerrainSpectrum())
    frequency = np.logspace(-2, 1.5, 60)  # [Hz]
    w = 2 * np.pi * frequency
    cutoff = 2 * np.pi * design.reference_cutoff
    _, butter = signal.freqs(*signal.butter(2, cutoff, analog=True), worN=w)
    np.testing.assert_allclose(design.reference_response(frequency), np.abs(butter) ** 2, rtol=1e-9)
    tau = design.washout_time
    _, washout = signal.freqs([tau, 0.0], [tau, 1.0], worN=w)
    np.testing.assert_allclose(design.washout_response(frequency), washout**2, rtol=1e-9)


def test_the_balanced_weight_is_the_ratio_of_the_rigid_robots_errors_by_scipy():
    """lambda^2 = int |1 - R|^2 S_V / omega^2 df / int |1 - R|^2 S_V df from 1e-3 f_c to
    1e3 f_c, R the fourth-order reference: the same by scipy's adaptive quadrature
    (in log frequency, split at the band's edges), on the written spectrum and on one
    at 2 m/s alone at f_c = 1.5 Hz, and on the written one at f_c = 0.01 Hz, within 1e-6
    (the trapezoid on 20001 log-spaced points agrees with the quadrature to 3e-8)."""
    from scipy import integrate

    from wbr_dyn.control.wiener_target import TerrainSpectrum, balanced_velocity_weight

    cases = [(TerrainSpectrum(), 1.5), (TerrainSpectrum(speeds=(2.0,)), 1.5)]
    cases.append((TerrainSpectrum(), 0.01))  # [Hz] where 1e3 f_c is inside the terrain's band
    for spectrum, cutoff in cases:

        def error(log_f: float, weighed: bool, spectrum=spectrum, cutoff=cutoff) -> float:
            f = math.exp(log_f)
            rigid = (1.0 - 1.0 / (1.0 + (f / cutoff) ** 4)) ** 2
            value = rigid * float(spectrum.velocity_spectrum(np.array([f]))[0]) * f
            return value / (2.0 * math.pi * f) ** 2 if weighed else value

        bounds = (math.log(1e-3 * cutoff), math.log(1e3 * cutoff))
        edges = [n * u for n in (spectrum.lowest, spectrum.highest) for u in spectrum.speeds]
        kinks = [math.log(f) for f in edges if bounds[0] < math.log(f) < bounds[1]]
        height = integrate.quad(error, *bounds, args=(True,), points=kinks, limit=500)[0]
        velocity = integrate.quad(error, *bounds, args=(False,), points=kinks, limit=500)[0]
        expected = math.sqrt(height / velocity)
        assert balanced_velocity_weight(spectrum, cutoff) == pytest.approx(expected, rel=1e-6)


def test_two_samples_of_memory_are_enough_and_speeds_are_averaged():
    """A memory of exactly two samples is a design; the spectrum over two speeds is the
    mean of each speed's alone."""
    assert TargetDesign(memory=0.002).taps == 2
    frequency = np.array([0.1, 0.5, 1.0, 3.0])  # [Hz]
    both = TerrainSpectrum(speeds=(0.5, 1.0)).velocity_spectrum(frequency)
    alone = [TerrainSpectrum(speeds=(v,)).velocity_spectrum(frequency) for v in (0.5, 1.0)]
    np.testing.assert_allclose(both, 0.5 * (alone[0] + alone[1]), rtol=1e-12)


def test_a_balanced_design_weighs_at_its_own_reference_cutoff():
    """The lambda of a balanced design with its own cutoff is the balanced weight at that
    cutoff, and the design keeps the spectrum and the fields given."""
    spectrum = TerrainSpectrum(roughness=256e-6, speeds=(0.5,))
    design = TargetDesign.balanced(spectrum, reference_cutoff=2.0, memory=1.0)
    assert design.velocity_weight == pytest.approx(balanced_velocity_weight(spectrum, 2.0))
    assert design.velocity_weight != pytest.approx(balanced_velocity_weight(spectrum))
    assert (design.spectrum, design.reference_cutoff, design.memory) == (spectrum, 2.0, 1.0)


def test_the_servo_response_is_its_transfer_function_by_scipy():
    """T(j omega) = (k_d s + k_p) / (m s^2 + k_d s + k_p) at s = j 2 pi f, by scipy's freqs
    on the servo's own numerator and denominator, and on the figures written out."""
    servo = LegServo(mass=7.7, stiffness=2994.0, damping=200.0)
    frequency = np.logspace(-2, 2, 50)  # [Hz]
    omega = 2.0 * math.pi * frequency
    _, expected = signal.freqs([200.0, 2994.0], [7.7, 200.0, 2994.0], worN=omega)
    np.testing.assert_allclose(servo.response(frequency), expected, rtol=1e-12)
    assert servo.transfer_function() == ([200.0, 2994.0], [7.7, 200.0, 2994.0])
