"""The mobility map's cells, loads and targets on hand-made study rows; the command."""

import json
import math

import pyarrow as pa
import pyarrow.parquet
import pytest
from click.testing import CliRunner

from analysis.studies.mobility_map import (
    drawing_order,
    mobility_cells,
    mobility_verdict,
    read_cells,
    write_cells,
)
from sim.cli import main
from wbr_dyn.model.obstacle_limits import ObstacleLimits

# r = 0.1 m, mu = 0.75: the curb limit is 2 cm (tests/wbr_dyn/model/test_obstacle_limits.py),
# the ramp limit atan(0.75)
LIMITS = ObstacleLimits(0.1, 100.0, 10.0, 0.0, 10.0, 0.75, 100.0, 20.0, 1.5, 0.2, 0.4)


def _rows(terrain, status, controller="baseline", speed=0.2, axle=0.9, refusal=0.0):
    common = {
        "key": f"{controller}/{terrain}/{speed}",
        "controller": controller,
        "terrain": terrain,
        "speed": speed,
        "seed": 0,
        "status": status,
        "outcome": "ok",
        "reference": "",
        "metric": "value",
    }
    return [
        {**common, "quantity": "axle_x_end", "value": axle},
        {**common, "quantity": "push_refusal", "value": refusal},
    ]


def test_loads_of_curbs_potholes_and_ramps():
    rows = [
        *_rows("step[step_height=0.018]", "completed"),
        # a 5 cm hole 0.1 m wide at the bottom, 0.12 m between its 1 cm edges' top
        # corners: the wheel spans it, its far edge a 2 cm curb
        *_rows("step[step_height=-0.05,top_length=0.1]", "completed"),
        *_rows(f"slope[angle={0.5 * math.atan(0.75)},ramp_length=1]", "completed"),
        *_rows("rugged[bump_height=0.01]", "completed"),  # not a mobility family
    ]
    cells = {c.family: c for c in mobility_cells(rows, LIMITS)}
    assert set(cells) == {"curb", "pothole", "ramp"}
    assert cells["curb"].load == pytest.approx(0.9)
    assert cells["pothole"].load == pytest.approx(1.0)
    assert cells["pothole"].width == pytest.approx(0.12)
    assert cells["ramp"].load == pytest.approx(0.5)


def test_the_map_draws_a_fall_over_the_crossings_at_its_point():
    """Two potholes of one depth share a load; the map draws the fall last (on top), then
    the stall, whatever the rows' order."""
    rows = [
        *_rows("step[step_height=-0.05,top_length=0.3]", "completed", controller="a"),
        *_rows("step[step_height=-0.05,top_length=0.2]", "fell", controller="b"),
        *_rows("step[step_height=-0.05,top_length=0.4]", "completed", controller="c"),
        *_rows("step[step_height=-0.04,top_length=0.2]", "stalled", controller="d"),
    ]
    drawn = drawing_order(mobility_cells(rows, LIMITS))
    assert [c.status for c in drawn] == ["completed", "completed", "stalled", "fell"]
    assert [c.controller for c in drawn[:2]] == ["a", "c"]  # stable within a status


def test_targets_count_stalled_runs_as_not_crossed_and_falls_up_to_twice_the_limit():
    rows = [
        *_rows("step[step_height=0.01]", "completed"),
        *_rows("step[step_height=0.018]", "stalled", axle=0.95, refusal=3.0),
        *_rows("step[step_height=0.03]", "stalled"),  # above the limit: may stall
        *_rows("step[step_height=0.038]", "fell"),  # 1.9x: must not fall
        *_rows("step[step_height=0.05]", "fell"),  # 2.5x: outside the no-fall target
    ]
    verdict = mobility_verdict(mobility_cells(rows, LIMITS))
    assert "the runs that crossed: curbs 1 of 2, potholes 0 of 0, ramps 0 of 0" in verdict
    assert "(target: all): NOT met" in verdict
    assert "stalled at x = 0.95 m). Of the 4" in verdict  # one short run, its sentence ended
    assert "Of the 4 curb runs up to 2x the limit, 1 fell (target: none): NOT met" in verdict


def test_falls_above_the_impact_stop_speed_are_counted_apart():
    rows = [
        *_rows("step[step_height=0.03]", "fell", speed=0.2),
        *_rows("step[step_height=0.03]", "fell", speed=1.0),
        *_rows("step[step_height=0.038]", "fell", speed=1.0),
    ]
    verdict = mobility_verdict(mobility_cells(rows, LIMITS), 0.5)
    assert "3 fell (target: none): NOT met" in verdict
    assert "Of the falls, 2 at speeds above 0.50 m/s" in verdict
    assert "Of the falls" not in mobility_verdict(mobility_cells(rows, LIMITS))  # no bound given


def test_targets_met():
    rows = [
        *_rows("step[step_height=0.01]", "completed"),
        *_rows("step[step_height=0.03]", "stalled"),
    ]
    verdict = mobility_verdict(mobility_cells(rows, LIMITS))
    assert verdict.count(": met.") == 2


def test_cells_round_trip_through_csv(tmp_path):
    # a pothole: every field finite (a curb's width is NaN, which equals nothing)
    cells = mobility_cells(_rows("step[step_height=-0.02,top_length=0.2]", "stalled"), LIMITS)
    assert read_cells(write_cells(tmp_path / "cells.csv", cells)) == cells


def test_mobility_command_writes_the_map(tmp_path):
    study = tmp_path / "study"
    study.mkdir()
    (study / "study.json").write_text(json.dumps({"name": "mobility"}))
    (study / "trials.json").write_text(json.dumps({"trials": []}))
    rows = [
        *_rows("step[step_height=0.01]", "completed"),
        *_rows("step[step_height=0.05]", "stalled", refusal=2.0),
        *_rows("slope[angle=0.1745,ramp_length=1]", "completed", speed=0.5),
    ]
    pyarrow.parquet.write_table(pa.Table.from_pylist(rows), study / "table.parquet")
    out = tmp_path / "map"
    result = CliRunner().invoke(main, ["mobility", str(study), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "map.png").stat().st_size > 0
    assert len(read_cells(out / "cells.csv")) == 3
    assert json.loads((out / "limits.json").read_text())["binding"] == "friction"
    assert ": met." in result.output  # DIABLO's 1 cm is within 90% of its 2.74 cm
    missing = CliRunner().invoke(main, ["mobility", str(tmp_path), "--out", str(out)])
    assert missing.exit_code == 2 and "not a study's folder" in missing.output
