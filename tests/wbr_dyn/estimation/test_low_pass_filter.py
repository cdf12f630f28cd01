"""The first-order low-pass filter against its backward-Euler recursion by hand and the
continuous filter's step response."""

import math

import pytest

from wbr_dyn import ParameterError
from wbr_dyn.estimation.low_pass_filter import LowPassFilter


def test_a_zero_cutoff_passes_every_sample_through():
    bypass = LowPassFilter(0.0)
    assert [bypass.update(x, 0.001) for x in (1.0, -3.0, 7.5)] == [1.0, -3.0, 7.5]


def test_the_first_sample_initialises_the_output_then_the_recursion_runs():
    """f_c = 1 Hz: tau = 1 / (2 pi) s; at dt = 0.01 s, alpha = dt / (tau + dt)."""
    lowpass = LowPassFilter(1.0)
    tau, dt = 1.0 / (2.0 * math.pi), 0.01
    alpha = dt / (tau + dt)
    assert lowpass.update(2.0, dt) == 2.0
    assert lowpass.update(0.0, dt) == pytest.approx(2.0 - 2.0 * alpha, rel=1e-12)
    assert lowpass.update(0.0, dt) == pytest.approx(2.0 * (1.0 - alpha) ** 2, rel=1e-12)


def test_the_step_response_follows_the_continuous_filter_at_a_fine_period():
    """tau dy/dt = x - y from rest: y(t) = 1 - exp(-t / tau), to the first order in dt."""
    lowpass = LowPassFilter(2.0)
    tau, dt = 1.0 / (4.0 * math.pi), 1e-5
    lowpass.update(0.0, dt)
    for _ in range(round(tau / dt)):
        value = lowpass.update(1.0, dt)
    assert value == pytest.approx(1.0 - math.exp(-1.0), abs=1e-3)


def test_reset_forgets_the_past():
    lowpass = LowPassFilter(1.0)
    lowpass.update(5.0, 0.01)
    lowpass.update(0.0, 0.01)
    lowpass.reset()
    assert lowpass.value is None
    assert lowpass.update(-1.0, 0.01) == -1.0


def test_a_negative_cutoff_is_refused_by_its_name():
    with pytest.raises(ParameterError, match=r"^cutoff_frequency \[Hz\] must be >= 0"):
        LowPassFilter(-1.0)


def test_a_one_second_time_constant_filters_too():
    """f_c = 1 / (2 pi) Hz, tau = 1 s: alpha = dt / (1 + dt), no pass-through."""
    lowpass = LowPassFilter(1.0 / (2.0 * math.pi))
    lowpass.update(2.0, 0.1)
    assert lowpass.update(0.0, 0.1) == pytest.approx(2.0 - 2.0 * 0.1 / 1.1, rel=1e-12)
