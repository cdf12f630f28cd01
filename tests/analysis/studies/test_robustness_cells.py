"""A stress matrix's cells against the baseline: ratios and shares computed by hand."""

import math

import pytest

from analysis.studies.robustness_cells import cell_summary_rows, study_cells
from analysis.studies.robustness_maps import plot_family_maps


def _run(key, controller, terrain, speed, seed, z, v_z, status="completed", travel=0.02):
    common = {"key": key, "controller": controller, "terrain": terrain, "speed": speed}
    common |= {"seed": seed, "status": status, "outcome": "ok", "role": "studied"}
    figures = [
        ("z", "RMSE", "lowpass", z),
        ("v_z", "RMSE", "lowpass", v_z),
        ("max_pitch", "value", "", 0.1),
        ("travel", "value", "", travel),
    ]
    return [
        {**common, "quantity": q, "metric": m, "reference": r, "value": v} for q, m, r, v in figures
    ]


CURB = "step[step_height=0.03]"


def _rows():
    return (
        _run("b0", "baseline", CURB, 0.5, 0, 0.010, 0.10)
        + _run("b1", "baseline", CURB, 0.5, 1, 0.020, 0.10)
        + _run("s0", "skyhook", CURB, 0.5, 0, 0.011, 0.05, travel=0.04)
        + _run("s1", "skyhook", CURB, 0.5, 1, 0.030, 0.08)
        + _run("b2", "baseline", CURB, 1.0, 0, 0.010, 0.10)
        + _run("s2", "skyhook", CURB, 1.0, 0, math.nan, math.nan, status="fell")
    )


def test_a_cell_is_the_mean_ratio_over_its_seeds():
    cells = {(c.controller, c.speed): c for c in study_cells(_rows())}
    slow = cells[("skyhook", 0.5)]
    assert (slow.family, slow.severity, slow.runs, slow.fell) == ("curb", 0.03, 2, 0)
    assert slow.z_ratio == pytest.approx((1.1 + 1.5) / 2)
    assert slow.v_z_ratio == pytest.approx((0.5 + 0.8) / 2)
    assert slow.travel == pytest.approx(0.04)
    fast = cells[("skyhook", 1.0)]
    assert fast.fell == 1 and math.isnan(fast.z_ratio)
    assert cells[("baseline", 0.5)].z_ratio == pytest.approx(1.0)


def test_the_summary_counts_falls_and_the_do_no_harm_shares():
    summary = {row[0]: row for row in cell_summary_rows(study_cells(_rows()))}
    assert summary["skyhook"] == (
        "skyhook",
        "curb",
        "(shipped)",
        "2",
        "33%",  # one of three runs fell
        "0.100",
        "40",
        "1.30",
        "0%",  # z ratio 1.3 > 1.1
        "0.65",
        "100%",  # v_z ratio 0.65 <= 0.75
    )


def test_a_trials_cells_are_set_against_the_baseline_with_the_same_parameters():
    rows = _rows()
    for row in rows:
        row["world.payload_share"] = None
    loaded = _run("b9", "baseline", CURB, 0.5, 0, 0.040, 0.20) + _run(
        "s9", "skyhook", CURB, 0.5, 0, 0.020, 0.05
    )
    for row in loaded:
        row["world.payload_share"] = 0.3
    cells = {(c.controller, c.parameters, c.speed): c for c in study_cells(rows + loaded)}
    assert cells[("skyhook", "payload_share=0.3", 0.5)].z_ratio == pytest.approx(0.5)
    assert cells[("skyhook", "", 0.5)].z_ratio == pytest.approx((1.1 + 1.5) / 2)


def test_a_map_per_family_is_written(tmp_path):
    paths = plot_family_maps(study_cells(_rows()), tmp_path)
    assert [path.name for path in paths] == ["map_curb.png"]
    assert paths[0].read_bytes()[:4] == b"\x89PNG"
