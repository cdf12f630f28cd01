"""The reproduction job, in a short form (one terrain, no sweep)."""

import csv
import json
import re
import time

import pytest
from click.testing import CliRunner

from analysis.reproduction.reproduction_report import write_report
from analysis.reproduction.reproduction_results import Reproduction, evaluate, measure
from analysis.research.target_family import FAMILY_VARIANT
from sim.cli import main
from sim.reproduce import compare, reproduce
from sim.runner import run
from wbr_dyn.exceptions import ParameterError, RunLogError
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.run_log import RunLog


def test_reproduce_writes_the_report_folder(tmp_path):
    report, console = reproduce(
        tmp_path, terrains=("rugged",), sweep=False, workers=1, show_progress=False
    )
    text = report.read_text()
    assert "Experiment 2: high-frequency rugged terrain" in text
    assert "paper baseline" in text and "0.0185" in text  # the paper's own z RMSE beside ours
    assert "The paper's claims, measured" in text
    assert (tmp_path / "figures" / "rugged.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "figures" / "rugged_path.png").is_file()
    assert (tmp_path / "replays" / "rugged.html").stat().st_size > 100_000
    assert "replays/rugged.html" in text
    assert sorted(p.name for p in (tmp_path / "logs").iterdir()) == [
        "rugged__admittance.npz",
        "rugged__baseline.npz",
        "rugged__hybrid-suspension.npz",
        "rugged__lqr-suspension.npz",
        "rugged__skyhook.npz",
        "rugged__wiener-hold.npz",
        "rugged__wiener-target.npz",
    ]
    assert "Beyond the paper: every other controller" in text
    assert "| metric   | unit   | baseline   | admittance" in text and "lqr-suspension" in text
    assert (tmp_path / "figures" / "rugged_controllers.png").read_bytes()[:4] == b"\x89PNG"
    assert "What any causal controller can reach" in text
    assert "The target stabilizer against the limit" in text
    with (tmp_path / "metrics.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    # 7 runs x 3 references x 2 quantities x 3 metrics
    assert len(rows) == 126
    assert {row["reference"] for row in rows} == {"lowpass", "world", "terrain"}
    assert "z RMSE" in console
    # the metrics the runs' tasks measured, as the driver measures the logs
    logs = {
        f"rugged/{p.stem.split('__')[1]}": RunLog.load(p) for p in (tmp_path / "logs").iterdir()
    }
    # the paper's rugged ground never holds the wheels back nor lifts them: the push and the
    # airborne mode, beyond the paper, do not act in its experiment
    for log in logs.values():
        assert not log["push_torque"].any() and not log["airborne"].any()
    again = evaluate(logs, load_robot_model().parameters.wheel_radius)["rugged"].metrics
    saved = Reproduction.load(tmp_path).experiments["rugged"].metrics
    for key, by_reference in again.items():
        for reference, metrics in by_reference.items():
            assert saved[key][reference].z == pytest.approx(metrics.z, rel=1e-12)
            assert saved[key][reference].v_z == pytest.approx(metrics.v_z, rel=1e-12)
    # the research sections only when asked for: the target design's family
    variants = {record.variant for record in Reproduction.load(tmp_path).predictions}
    assert variants and not any(v.startswith(FAMILY_VARIANT) for v in variants)
    researched = measure(logs, load_robot_model(), research=True).predictions
    assert any(record.variant.startswith(FAMILY_VARIANT) for record in researched)


def test_compare_on_a_users_terrain_file(tmp_path):
    terrain = tmp_path / "bumps.toml"
    terrain.write_text('kind = "step"\nstep_height = 0.02\ntop_length = 0.4\n')
    out = tmp_path / "report"
    result = CliRunner().invoke(
        main,
        [
            *("compare", "--terrain", str(terrain), "--speed", "0.4", "--out", str(out)),
            *("--controllers", "baseline,admittance", "--workers", "1"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "Terrain bumps" in (out / "report.md").read_text()
    assert (out / "figures" / "bumps.png").is_file()


def test_reproduce_refuses_bad_parameters_before_running(tmp_path):
    result = CliRunner().invoke(
        main, ["reproduce", "--out", str(tmp_path), "--set", "scenario.speed=-1"]
    )
    assert result.exit_code == 2
    assert "speed must be within" in result.output
    assert not (tmp_path / "report.md").exists()


def test_a_report_that_cannot_be_made_keeps_the_logs(tmp_path, robot):
    short = run("slope", "baseline", {"scenario.duration": 0.5})  # never reaches the slope
    with pytest.raises(RunLogError, match="no terrain has a baseline and an admittance run"):
        write_report({"slope/baseline": short}, robot, tmp_path)
    assert (tmp_path / "logs" / "slope__baseline.npz").is_file()


def test_a_run_that_never_reached_its_terrain_is_listed_not_measured(tmp_path, robot):
    logs = {
        "slope/baseline": run("slope", "baseline"),
        "slope/admittance": run("slope", "admittance"),
        "slope/skyhook": run("slope", "skyhook", {"scenario.duration": 0.5}),
    }
    report, _ = write_report(logs, robot, tmp_path)
    text = report.read_text()
    assert "## Runs not measured" in text and "| slope/skyhook" in text
    assert "Experiment 1: single slope" in text
    assert (tmp_path / "logs" / "slope__skyhook.npz").is_file()


def test_the_report_states_what_the_run_did(tmp_path):
    """A user's terrain at a user's speed: the report gives that speed, the frequency its
    features excite, the engine that ran it, and the whole job's wall time."""
    terrain = tmp_path / "waves.toml"
    terrain.write_text('kind = "sine"\nwavelength = 0.8\namplitude = 0.03\ncycles = 1\n')
    start = time.perf_counter()
    report, _ = compare(
        str(terrain),
        tmp_path / "out",
        {"scenario.speed": 0.4},
        workers=1,
        show_progress=False,
        controllers=("baseline", "admittance"),
    )
    elapsed = time.perf_counter() - start
    text = report.read_text()
    assert "10 runs" not in text and "2 runs at 0.4 m/s" in text and "0.5 m/s" not in text
    assert "waves 0.5 Hz" in text  # 0.4 m/s over 0.8 m waves
    assert "in pybullet" in text and "at 1000 Hz" in text
    wall = float(re.search(r"from the command's start: ([\d.]+) s", text)[1])
    assert wall >= elapsed
    job = json.loads((tmp_path / "out" / "job.json").read_text())
    assert job["speeds"] == [0.4] and job["command"] == "compare"


def test_compare_fits_one_bound_over_several_terrain_files(tmp_path):
    """Two files in one report: each terrain named by its file's stem, the causal bound
    fitted over both; two files of one name are refused."""
    first, second = tmp_path / "waves.toml", tmp_path / "long_waves.toml"
    first.write_text('kind = "sine"\nwavelength = 0.8\namplitude = 0.03\ncycles = 1\n')
    second.write_text('kind = "sine"\nwavelength = 1.6\namplitude = 0.03\ncycles = 1\n')
    report, _ = compare(
        (str(first), str(second)),
        tmp_path / "out",
        workers=1,
        show_progress=False,
        controllers=("baseline", "admittance"),
    )
    saved = Reproduction.load(tmp_path / "out")
    assert set(saved.experiments) == {"waves", "long_waves"}
    assert {b.name for b in saved.bounds} == {"waves", "long_waves"}
    assert report.is_file()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "waves.toml").write_text(first.read_text())
    with pytest.raises(ParameterError, match="terrains must have different names"):
        compare((str(first), str(tmp_path / "other" / "waves.toml")), tmp_path / "again")
