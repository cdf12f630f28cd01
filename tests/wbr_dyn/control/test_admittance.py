"""The discrete admittance (eqs. 13-15) against the continuous law (10) in scipy."""

import itertools
import math

import numpy as np
import pytest
from scipy import signal

from wbr_dyn import ParameterError
from wbr_dyn.control.admittance import AdmittanceParameters, DiscreteAdmittance

WIDE = {"min_leg_length": 0.01, "max_leg_length": 10.0}
NOMINAL = 1.0


def step_response(params, force, samples):
    admittance = DiscreteAdmittance(params)
    return np.array([admittance.step(force, NOMINAL) - NOMINAL for _ in range(samples)])


def test_coefficients_are_eq_15():
    params = AdmittanceParameters(stiffness=700.0, damping=45.0, inertia=3.0, sampling_time=0.002)
    t = 0.002
    assert params.coefficients == (3.0 + 45.0 * t + 700.0 * t * t, -(2 * 3.0 + 45.0 * t), 3.0)


def test_recursion_is_eq_14():
    params = AdmittanceParameters(**WIDE)
    a0, a1, a2 = params.coefficients
    forces = np.random.default_rng(0).normal(0.0, 50.0, 200)
    admittance = DiscreteAdmittance(params)
    history = [0.0, 0.0]
    for force in forces:
        admittance.step(force, NOMINAL)
        delta = admittance.delta
        assert a0 * delta + a1 * history[-1] + a2 * history[-2] == pytest.approx(
            params.gain * params.sampling_time**2 * force, abs=1e-15
        )
        history.append(delta)


def test_step_response_settles_to_static_gain():
    params = AdmittanceParameters(gain=1.5, **WIDE)
    response = step_response(params, -40.0, 5000)
    assert response[-1] == pytest.approx(1.5 * -40.0 / params.stiffness, rel=1e-9)


@pytest.mark.parametrize(
    "gains",
    [
        {},  # the defaults
        {"stiffness": 400.0, "damping": 60.0, "inertia": 4.0},
        {"stiffness": 1000.0, "damping": 200.0, "inertia": 4.0},  # overdamped
    ],
)
def test_step_response_matches_scipy_continuous_within_1_percent(gains):
    params = AdmittanceParameters(sampling_time=0.001, **gains, **WIDE)
    force = -50.0
    samples = 3000
    discrete = step_response(params, force, samples)
    times = np.arange(1, samples + 1) * params.sampling_time
    system = signal.lti([params.gain * force], [params.inertia, params.damping, params.stiffness])
    _, continuous = signal.step(system, T=times)
    static = abs(params.gain * force / params.stiffness)
    assert np.max(np.abs(discrete - continuous)) <= 0.01 * static


def test_sine_response_matches_scipy_lsim():
    params = AdmittanceParameters(**WIDE)
    times = np.arange(1, 4001) * params.sampling_time
    force = 30.0 * np.sin(2 * math.pi * 1.5 * times)
    admittance = DiscreteAdmittance(params)
    discrete = np.array([admittance.step(f, NOMINAL) - NOMINAL for f in force])
    system = signal.lti([params.gain], [params.inertia, params.damping, params.stiffness])
    _, continuous, _ = signal.lsim(system, force, times)
    assert np.max(np.abs(discrete - continuous)) <= 0.01 * np.max(np.abs(continuous))


def test_stable_for_any_positive_gains():
    """Eq. (15)'s characteristic polynomial A0 z^2 + A1 z + A2, over eight decades of
    every gain: Jury's conditions by hand, and its roots inside the unit circle.

    Stable iff A0 + A1 + A2 > 0, A0 - A1 + A2 > 0 and A0 > |A2|. For eq. (15)
    these are K T^2, 4 M + 2 B T + K T^2 and B T + K T^2, all positive; the
    test checks the computed coefficients have them (to rounding of A0), and
    numpy's roots of the computed polynomial where they are well conditioned (the
    slowest root is 1 - O(K T^2 / A0)).
    """
    rng = np.random.default_rng(3)
    rooted = 0
    for _ in range(2000):
        k, b, m = 10 ** rng.uniform(-2, 6, 3)
        t = 10 ** rng.uniform(-5, 0)
        a0, a1, a2 = AdmittanceParameters(
            stiffness=k, damping=b, inertia=m, sampling_time=t, **WIDE
        ).coefficients
        rounding = 1e-15 * a0
        assert a0 + a1 + a2 == pytest.approx(k * t * t, abs=4 * rounding)
        assert a0 - a1 + a2 == pytest.approx(4 * m + 2 * b * t + k * t * t, rel=1e-12)
        assert a0 - a2 == pytest.approx(b * t + k * t * t, abs=2 * rounding, rel=1e-9)
        if k * t * t > 1e-6 * a0:
            assert np.max(np.abs(np.roots([a0, a1, a2]))) < 1.0
            rooted += 1
    assert rooted > 200


def test_impulse_response_decays():
    rng = np.random.default_rng(4)
    for _ in range(50):
        k, b, m = 10 ** rng.uniform([2, 1, -1], [4, 3, 1])
        params = AdmittanceParameters(stiffness=k, damping=b, inertia=m, **WIDE)
        slowest_decay = min(-np.roots([m, b, k]).real)  # [1/s]
        admittance = DiscreteAdmittance(params)
        admittance.step(1e4, NOMINAL)
        peak = 0.0
        for _ in range(int(12.0 / (slowest_decay * params.sampling_time))):
            admittance.step(0.0, NOMINAL)
            peak = max(peak, abs(admittance.delta))
        assert abs(admittance.delta) < 1e-3 * peak


@pytest.mark.parametrize(("force", "limit"), [(-5000.0, 0.15), (5000.0, 0.25)])
def test_saturation_keeps_the_reference_in_range_without_windup(force, limit):
    """A force far past what the legs can follow, pulling (shorter) or pushing
    (longer): the reference sits at that side's limit and, released, leaves it at once
    (no integrator wound up behind it)."""
    params = AdmittanceParameters(min_leg_length=0.15, max_leg_length=0.25)
    admittance = DiscreteAdmittance(params)
    references = [admittance.step(force, 0.2) for _ in range(2000)]
    reached = min(references) if force < 0 else max(references)
    assert reached == pytest.approx(limit)
    assert all(0.15 - 1e-12 <= r <= 0.25 + 1e-12 for r in references)
    released = [admittance.step(0.0, 0.2) for _ in range(5)]
    inward = -1.0 if force > 0 else 1.0  # back towards the nominal 0.2 m
    assert inward * (released[0] - limit) > 0.0
    assert all(inward * (later - earlier) >= 0 for earlier, later in itertools.pairwise(released))


def test_rate_and_acceleration_are_the_backward_differences():
    params = AdmittanceParameters(**WIDE)
    admittance = DiscreteAdmittance(params)
    deltas = [0.0, 0.0]
    for _ in range(20):
        deltas.append(admittance.step(-30.0, NOMINAL) - NOMINAL)
    t = params.sampling_time
    assert admittance.rate == pytest.approx((deltas[-1] - deltas[-2]) / t, rel=1e-9)
    assert admittance.acceleration == pytest.approx(
        (deltas[-1] - 2 * deltas[-2] + deltas[-3]) / t**2, rel=1e-6
    )


def test_reset_forgets_the_past_and_starts_at_rest():
    admittance = DiscreteAdmittance(AdmittanceParameters(**WIDE))
    fresh = [admittance.step(f, NOMINAL) for f in (10.0, -5.0, 3.0)]
    admittance.reset()
    state = (admittance.delta, admittance.delta_previous, admittance.rate)
    assert (*state, admittance.acceleration) == (0.0, 0.0, 0.0, 0.0)
    assert [admittance.step(f, NOMINAL) for f in (10.0, -5.0, 3.0)] == fresh
    admittance.reset()
    admittance.step(10.0, NOMINAL)  # eqs. (11)-(12) from Delta L = 0 at rest
    period = admittance.parameters.sampling_time
    assert admittance.rate == pytest.approx(admittance.delta / period, rel=1e-12)
    assert admittance.acceleration == pytest.approx(admittance.delta / period**2, rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"stiffness": 0.0}, "stiffness K must be > 0, got 0.0"),
        ({"damping": -1.0}, "damping B must be > 0, got -1.0"),
        ({"inertia": math.nan}, "inertia M must be a finite number, got nan"),
        ({"sampling_time": 0.0}, "sampling_time T must be > 0, got 0.0"),
        ({"gain": math.inf}, "gain k_ad must be a finite number, got inf"),
        (
            {"min_leg_length": 0.3, "max_leg_length": 0.2},
            r"min_leg_length must be below max_leg_length, got \[0.3, 0.2\]",
        ),
        ({"min_leg_length": -0.1}, "min_leg_length must be > 0, got -0.1"),
        ({"min_leg_length": 0.0}, "min_leg_length must be > 0, got 0.0"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        AdmittanceParameters(**kwargs)
