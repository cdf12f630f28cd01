"""A study's trials against the paper's claims: hand-computed improvements."""

import math

import pytest

from analysis.studies.study_claims import claim_rows, meets_claims, trial_improvements


def _rows(key, terrain, values, status="completed"):
    """A run's rows: ``values`` (z MAE, RMSE, P2P) in every reference frame."""
    return [
        {
            "key": key,
            "terrain": terrain,
            "outcome": "ok",
            "status": status,
            "quantity": "z",
            "metric": metric,
            "reference": reference,
            "value": value,
        }
        for reference in ("world", "lowpass", "terrain")
        for metric, value in zip(("MAE", "RMSE", "P2P"), values, strict=True)
    ]


def _trial(label, runs, objective, controller="admittance"):
    return {
        "set": "train",
        "label": label,
        "controller": controller,
        "objective": objective,
        "parameters": {},
        "number": 0,
        "runs": [{"key": key, "reference": base, "value": 0.0} for key, base in runs],
    }


def test_improvements_are_one_minus_the_ratio_averaged_over_seeds():
    rows = (
        _rows("b0", "sine", (0.010, 0.020, 0.040))
        + _rows("b1", "sine", (0.010, 0.020, 0.040))
        + _rows("a0", "sine", (0.005, 0.010, 0.020))  # 50% better
        + _rows("a1", "sine", (0.004, 0.012, 0.028))  # 60%, 40%, 30% better
    )
    trial = _trial("default", [("a0", "b0"), ("a1", "b1")], 0.5)
    found = trial_improvements(trial, rows)["sine"]["world"]
    assert found[("z", "MAE")] == pytest.approx(55.0)
    assert found[("z", "RMSE")] == pytest.approx(45.0)
    assert found[("z", "P2P")] == pytest.approx(40.0)
    assert not meets_claims(found)  # RMSE 45% < 49%
    assert meets_claims({("z", "MAE"): 49.0, ("z", "RMSE"): 50.0, ("z", "P2P"): 35.0})


def test_a_run_that_fell_meets_no_claim():
    rows = _rows("b0", "step", (0.01, 0.01, 0.01)) + _rows("a0", "step", (0, 0, 0), "fell")
    found = trial_improvements(_trial("default", [("a0", "b0")], math.inf), rows)
    assert math.isnan(found["step"]["world"][("z", "MAE")])
    assert not meets_claims(found["step"]["world"])


def test_the_rows_show_the_default_and_the_best_in_the_world_and_primary_frames():
    rows = _rows("b0", "sine", (0.01, 0.02, 0.04)) + _rows("a0", "sine", (0.005, 0.01, 0.02))
    rows += _rows("a1", "sine", (0.002, 0.004, 0.008))
    trials = [
        _trial("default", [("a0", "b0")], 0.5),
        _trial("7", [("a1", "b0")], 0.2),
        _trial("8", [("a1", "b0")], 0.9),
    ]
    table = claim_rows(trials, rows, "admittance")
    assert [(row[1], row[3]) for row in table] == [
        ("default", "world"),
        ("default", "lowpass"),
        ("best (7)", "world"),
        ("best (7)", "lowpass"),
    ]
    assert table[2][4:] == ("+80.0%", "+80.0%", "+80.0%", "met")
    assert table[0][-1] == "met"  # 50% in each: at or above every threshold
