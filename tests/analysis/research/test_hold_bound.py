"""The hold's floor against a Monte Carlo of the noise and hand-derived limits."""

import math

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.research.hold_bound import hold_fit
from sim.cli import main

RATE = 20.0  # [Hz] a small grid, so that the whole-past filter stays small


def _path() -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """A 2 cm bump and a 1 cm rise over 6 s, the window after 1 s, the drive from 0.5 s."""
    time = np.arange(0.0, 6.0, 0.01)
    path = 0.02 * np.exp(-(((time - 2.5) / 0.4) ** 2)) + 0.01 / (1.0 + np.exp(-(time - 4.0) * 4))
    return time, path, time >= 1.0, 50


@pytest.mark.parametrize("bias", [0.0, 0.01])
def test_the_floors_expected_error_is_a_monte_carlo_of_its_filter_on_noisy_samples(bias):
    """The taps applied to the acceleration plus white noise of sigma_s per sample and
    a constant bias drawn with sigma_b, over 3000 draws: the mean squared error over
    the window is the floor's squared, within 3% (the noise weights c_k count only the
    window's samples a tap reaches; the bias passes through the taps' running sum)."""
    time, path, window, start = _path()
    noise = 0.02
    fit = hold_fit(time, path, window, start, noise, RATE, bias)
    rng = np.random.default_rng(5)
    count = len(fit.rise)
    squared = []
    for _ in range(3000):
        offset = bias * rng.normal()
        measured = fit.acceleration + offset + noise * rng.normal(size=count)
        estimate = np.convolve(measured, fit.taps)[:count]
        squared.append(np.mean((fit.rise - estimate)[fit.inside] ** 2))
    assert np.mean(squared) == pytest.approx(fit.rmse**2, rel=0.03)


def test_without_noise_the_floor_vanishes_and_with_overwhelming_noise_it_is_the_rise():
    """Noise-free, the acceleration's double sum recovers the rise (floor under 1% of its
    RMS); under noise a million times the signal the best filter is zero and the floor
    is the rise's RMS over the window."""
    time, path, window, start = _path()
    clean = hold_fit(time, path, window, start, 0.0, RATE)
    rise = math.sqrt(np.mean(clean.rise[clean.inside] ** 2))
    assert clean.rmse < 0.01 * rise
    swamped = hold_fit(time, path, window, start, 1e6, RATE)
    assert swamped.rmse == pytest.approx(rise, rel=1e-6)


def test_the_floor_rises_with_the_noise_and_with_the_bias_left_unknown():
    time, path, window, start = _path()
    floors = [hold_fit(time, path, window, start, n, RATE).rmse for n in (0.005, 0.02, 0.08)]
    assert floors[0] < floors[1] < floors[2]
    biased = [hold_fit(time, path, window, start, 0.02, RATE, b).rmse for b in (0.0, 0.01)]
    assert biased[0] < biased[1]


def test_the_command_answers_a_missing_log_in_one_line(tmp_path):
    result = CliRunner().invoke(main, ["research", "hold-bound", str(tmp_path / "none.npz")])
    assert result.exit_code != 0
    assert "none.npz" in result.output
