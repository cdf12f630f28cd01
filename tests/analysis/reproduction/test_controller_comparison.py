"""The controllers' comparison against their targets (``controller_comparison``), on hand-built
results: the gains are 100 (1 - ours / theirs) of hand-set RMSEs."""

import math

import pytest

from analysis.measure.metrics import HeadMetrics
from analysis.measure.references import PRIMARY_REFERENCE
from analysis.reproduction.controller_comparison import TARGETS, target_rows, targets_verdict
from analysis.reproduction.reproduction_results import ExperimentResult, RunRecord


def _metrics(z_rmse, v_rmse):
    values = {"MAE": 0.0, "RMSE": z_rmse, "P2P": 0.0}
    return {
        PRIMARY_REFERENCE: HeadMetrics(
            PRIMARY_REFERENCE, (1.0, 5.0), values, {**values, "RMSE": v_rmse}
        )
    }


def _result(statuses, ours=(0.004, 0.06)):
    """Baseline z 10 mm, v_z 0.1 m/s; admittance z 8 mm; skyhook ``ours``."""
    metrics = {
        "sine/baseline": _metrics(0.010, 0.10),
        "sine/admittance": _metrics(0.008, 0.10),
        "sine/skyhook": _metrics(*ours),
    }
    full = {key: "completed" for key in metrics} | statuses
    return ExperimentResult("sine", metrics, full)


def _record(key, axle_x_end):
    nan = math.nan
    return RunRecord(key, "", 10.0, True, *([nan] * 11), axle_x_end)


def test_the_gains_are_against_the_baseline_and_the_admittance():
    # z: 1 - 4/10 = 60% vs the baseline, 1 - 4/8 = 50% vs the admittance;
    # v_z: 1 - 0.06/0.1 = 40%
    (row,) = target_rows({"sine": _result({})}, [])
    assert row[:3] == ("sine", "skyhook", "completed")
    assert row[3:6] == ("+60.0% (>= 49%)", "+40.0% (>= 25%)", "+50.0% (>= 25%)")
    assert row[-1] == "met"
    assert [t[2] for t in TARGETS] == [49.0, 25.0, 25.0]


def test_a_gain_under_its_threshold_is_not_met():
    # z vs the baseline 1 - 5.2/10 = 48% < 49%
    (row,) = target_rows({"sine": _result({}, ours=(0.0052, 0.06))}, [])
    assert row[3] == "+48.0% (>= 49%)" and row[-1] == "NOT met"


def test_a_run_that_did_not_cross_never_meets_and_says_where_it_stopped():
    """Gains met, but the baseline stalled: the verdict names it and where its axle ended."""
    result = _result({"sine/baseline": "stalled"})
    runs = [_record("sine/baseline", 0.9412), _record("sine/skyhook", 3.0)]
    (row,) = target_rows({"sine": result}, runs)
    assert row[-1] == "NOT met: baseline stalled at x = 0.94 m"


@pytest.mark.parametrize(
    ("statuses", "verdict"),
    [
        ({"sine/skyhook": "fell"}, "NOT met: skyhook fell"),
        (
            {"sine/skyhook": "stopped-short", "sine/admittance": "stalled"},
            "NOT met: skyhook stopped-short, admittance stalled",
        ),
    ],
)
def test_without_where_it_ended_the_verdict_names_the_status(statuses, verdict):
    assert targets_verdict(_result(statuses), "skyhook", True) == verdict


def test_met_gains_with_every_run_across_are_met_and_unmet_gains_are_not():
    assert targets_verdict(_result({}), "skyhook", True) == "met"
    assert targets_verdict(_result({}), "skyhook", False) == "NOT met"
