"""The causal bound against hand-derived cases."""

import numpy as np
import pytest

from analysis.bounds.causal_bound import BoundSignals, causal_bounds
from wbr_dyn import ParameterError

RATE = 100.0


def _signals(name, wheel, reference):
    time = np.arange(len(wheel)) / RATE
    window = np.zeros(len(wheel), bool)
    window[300:-300] = True
    return BoundSignals(name, time, wheel, reference, window)


def test_a_delayed_reference_is_reached_exactly():
    wheel = np.random.default_rng(0).normal(size=3000)
    delayed = np.concatenate([np.zeros(25), wheel[:-25]])  # 0.25 s late: causal
    (bound,) = causal_bounds([_signals("late", wheel, delayed)], memory=0.5, rate=RATE)
    assert bound.joint_rmse < 1e-9 * bound.baseline_rmse
    assert bound.joint_improvement == pytest.approx(100.0)


def test_an_advanced_white_reference_cannot_be_predicted():
    # r[n] = w[n + d] for white w: the best causal estimate is 0, so the error is
    # rms(w), against the baseline's rms(w[n] - w[n + d]) = sqrt(2) rms(w):
    # improvement 1 - 1 / sqrt(2) = 29.3 %.
    wheel = np.random.default_rng(1).normal(size=20000)
    advanced = np.concatenate([wheel[10:], np.zeros(10)])
    (bound,) = causal_bounds([_signals("early", wheel, advanced)], memory=0.3, rate=RATE)
    assert bound.own_improvement == pytest.approx(100 * (1 - 2**-0.5), abs=1.5)


def test_one_filter_for_two_runs_is_no_better_than_one_each():
    rng = np.random.default_rng(2)
    wheel = rng.normal(size=4000)
    smooth = np.convolve(wheel, np.ones(30) / 30, mode="same")  # zero phase: not causal
    other = np.concatenate([wheel[5:], np.zeros(5)])
    bounds = causal_bounds(
        [_signals("a", wheel, smooth), _signals("b", wheel, other)], memory=1.0, rate=RATE
    )
    for bound in bounds:
        assert bound.own_rmse <= bound.joint_rmse + 1e-12
        assert 0.0 < bound.own_improvement < 100.0


def test_held_out_recovers_a_law_the_other_run_shares():
    rng = np.random.default_rng(3)
    runs = []
    for name in ("a", "b"):
        wheel = rng.normal(size=3000)
        runs.append(_signals(name, wheel, np.concatenate([np.zeros(25), wheel[:-25]])))
    for bound in causal_bounds(runs, memory=0.5, rate=RATE):
        assert bound.held_out_rmse < 1e-9 * bound.baseline_rmse


def test_held_out_applies_the_other_runs_law_by_hand():
    # run a: r = w 0.25 s late, run b: r = -w, white w of unit variance. Each run's
    # filter fitted alone is its law, so held out, run a gets -w[n] against w[n - 25]
    # and run b w[n - 25] against -w[n]: both errors rms(w[n] + w[n - 25]) = sqrt(2).
    rng = np.random.default_rng(4)
    first, second = rng.normal(size=20000), rng.normal(size=20000)
    late = np.concatenate([np.zeros(25), first[:-25]])
    runs = [_signals("a", first, late), _signals("b", second, -second)]
    bounds = causal_bounds(runs, memory=0.5, rate=RATE)
    for bound in bounds:
        assert bound.own_rmse < 1e-9
        assert bound.held_out_rmse == pytest.approx(2**0.5, rel=0.03)
    (alone,) = causal_bounds(runs[:1], memory=0.5, rate=RATE)
    assert np.isnan(alone.held_out_rmse)


def test_bad_input():
    wheel = np.zeros(100)
    with pytest.raises(ParameterError, match="taps"):
        causal_bounds([_signals("short", np.arange(700.0), np.ones(700))], memory=5.0)
    with pytest.raises(ParameterError, match="already meets"):
        causal_bounds([_signals("same", np.arange(700.0), np.arange(700.0))], memory=0.1)
    with pytest.raises(ParameterError, match="at least one run"):
        causal_bounds([])
    with pytest.raises(ParameterError, match=r"memory and rate must be > 0, got -1.0 s"):
        causal_bounds([_signals("x", wheel, wheel)], memory=-1.0)
