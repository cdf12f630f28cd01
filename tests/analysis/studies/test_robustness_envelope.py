"""The robustness envelope and the do-no-harm rule, on hand-made cells."""

import math

from analysis.studies.robustness_cells import Cell
from analysis.studies.robustness_envelope import (
    envelope_rows,
    envelope_sentence,
    harm_rows,
    harmful_cells,
    in_envelope,
)


def _cell(
    family, severity, speed, controller="hybrid-suspension", fell=0, z=1.0, v_z=0.5, stalled=0
):
    terrain = f"{family}[size={severity}]"
    excess = 0.004 * (z - 1.0)  # [m] against a 4 mm baseline RMSE
    completed = 3 - fell - stalled
    return Cell(
        controller,
        family,
        "",
        terrain,
        severity,
        speed,
        3,
        fell,
        0.01,
        0.02,
        z,
        v_z,
        excess,
        stalled,
        completed,
    )


def test_envelope_limits_by_family_and_speed():
    assert in_envelope(_cell("curb", 0.05, 0.5))
    assert not in_envelope(_cell("curb", 0.06, 0.2))
    assert not in_envelope(_cell("curb", 0.04, 0.8))  # above 0.5 m/s: 3 cm
    assert in_envelope(_cell("curb, one wheel", 0.03, 1.0))
    assert in_envelope(_cell("pothole", 0.04, 0.5))
    assert in_envelope(_cell("drop-off", 0.05, 0.2))
    assert in_envelope(_cell("ramp", 0.2618, 1.0))  # the matrix's 15 deg
    assert not in_envelope(_cell("ramp", 0.3491, 0.2))  # 20 deg
    assert in_envelope(_cell("rugged", 0.05, 1.0))
    assert in_envelope(_cell("sine", 0.06, 1.0))


def test_envelope_rows_count_falls_inside_and_name_where_each_envelope_ends():
    cells = [
        _cell("curb", 0.04, 0.5, fell=1),
        _cell("curb", 0.02, 0.5, fell=2),
        _cell("curb", 0.06, 0.2, fell=3),
        _cell("curb", 0.05, 1.0, fell=1),
        _cell("sine", 0.01, 0.2),
        _cell("sine", 0.01, 0.2, controller="baseline"),
    ]
    rows = {row[0]: row for row in envelope_rows(cells)}
    assert rows["hybrid-suspension"] == (
        "hybrid-suspension",
        "3",
        "9",
        "3",
        "0",
        "curb[size=0.02] at 0.5 m/s; curb[size=0.04] at 0.5 m/s",
        "curb[size=0.05] at 1 m/s",  # milder than 6 cm
    )
    assert rows["baseline"][3:] == ("0", "0", "-", "none")
    sentence = envelope_sentence(cells)
    assert "hybrid-suspension 6 of 9 (0 stalled, 3 fell); baseline 3 of 3" in sentence


def test_envelope_sentence_counts_a_stalled_run_as_not_completed():
    cells = [_cell("curb", 0.03, 0.2, controller="baseline", stalled=2)]
    assert "baseline 1 of 3 (2 stalled, 0 fell)" in envelope_sentence(cells)


def test_harm_rule_met_only_with_every_z_within_and_enough_v_z_better():
    good = [_cell("sine", 0.01 * i, 0.5, z=1.05, v_z=0.7) for i in range(1, 6)]
    assert harm_rows(good, "hybrid-suspension")[0][-1] == "met"
    one_harmful = [*good[:4], _cell("sine", 0.06, 0.5, z=1.2, v_z=0.7)]
    row = harm_rows(one_harmful, "hybrid-suspension")[0]
    assert row[4:6] == ("80% (target 100%)", "100% (target 80%)")
    assert row[-2:] == ("1 of 1", "NOT met")  # 0.8 mm above the baseline's 4 mm
    assert harmful_cells(one_harmful, "hybrid-suspension") == [
        ("sine", "sine[size=0.06] at 0.5 m/s", "1.20", "+0.8", "0.70")
    ]
    few_better = [*good[:3], *(_cell("sine", 0.1 * i, 0.5, z=1.0, v_z=0.9) for i in (1, 2))]
    assert harm_rows(few_better, "hybrid-suspension")[0][5] == "60% (target 80%)"
    assert harm_rows(few_better, "hybrid-suspension")[0][-1] == "NOT met"


def test_cells_without_a_ratio_are_left_out_of_the_shares_and_counted():
    cells = [_cell("sine", 0.01, 0.5), _cell("sine", 0.02, 0.5, z=math.nan, v_z=math.nan)]
    row = harm_rows(cells, "hybrid-suspension")[0]
    assert row[1:4] == ("(shipped)", "2", "1")
    assert harm_rows([cells[1]], "hybrid-suspension")[0][-1] == "no ratio defined"
