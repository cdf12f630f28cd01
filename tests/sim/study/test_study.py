"""``wbr study`` end to end: the smoke study on a LocalCluster and serially, nothing
run twice, failures recorded and retried, Optuna resumed, a driver killed mid-study."""

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from analysis.studies.study_report import best_trials
from analysis.studies.study_table import read_study_table
from sim.cli import main
from sim.study.run_task import RUNS
from sim.study.study_file import load_study
from sim.study.study_runner import run_study
from wbr_dyn.run_log import RunLog

ROOT = Path(__file__).resolve().parents[3]
SMOKE = ROOT / "studies" / "smoke.toml"


def _values(folder: Path) -> dict[tuple, float]:
    """(run key, quantity, metric, reference) -> value, over the whole table."""
    return {
        (row["key"], row["quantity"], row["metric"], row["reference"]): row["value"]
        for row in read_study_table(folder)
    }


@pytest.fixture(scope="module")
def smoke_on_cluster(tmp_path_factory):
    """The smoke study through the CLI, on a LocalCluster of two workers."""
    out = tmp_path_factory.mktemp("cluster")
    result = CliRunner().invoke(main, ["study", str(SMOKE), "--out", str(out), "--workers", "2"])
    assert result.exit_code == 0, result.output
    return out, result.output


def test_the_smoke_study_runs_on_a_local_cluster_and_writes_its_files(smoke_on_cluster):
    out, output = smoke_on_cluster
    meta = json.loads((out / "study.json").read_text())
    assert meta["executor"] == "Dask LocalCluster, 2 workers"
    assert meta["failed"] == 0 and meta["ran"] == meta["runs"] > 0
    for name in ("table.parquet", "table.csv", "trials.json", "report.md"):
        assert (out / name).is_file(), name
    # every run of every trial has its result and its log
    trials = json.loads((out / "trials.json").read_text())["trials"]
    keys = {run["key"] for trial in trials for run in trial["runs"]}
    assert all((out / RUNS / f"{key}.json").is_file() for key in keys)
    assert all((out / RUNS / f"{key}.npz").is_file() for key in keys)
    # 4 grid points and the default on 2 terrains; the default and the best (when it is
    # another trial) on the holdout
    assert [t["set"] for t in trials].count("train") == 5
    best = best_trials(trials)["hybrid-suspension"]["label"]
    held = [t["label"] for t in trials if t["set"] == "holdout"]
    assert held == ["default"] + ([f"best ({best})"] if best != "default" else [])
    assert "report:" in output


def test_the_same_rows_come_from_a_serial_run(smoke_on_cluster, tmp_path):
    out, _ = smoke_on_cluster
    run_study(load_study(SMOKE), tmp_path, workers=1, show_progress=False)
    assert json.loads((tmp_path / "study.json").read_text())["executor"] == "serial (this process)"
    serial, cluster = _values(tmp_path), _values(out)
    assert serial.keys() == cluster.keys()
    assert all(
        serial[key] == cluster[key] or (serial[key] != serial[key] and cluster[key] != cluster[key])
        for key in serial
    )  # equal, NaN for NaN


def test_a_second_invocation_runs_nothing_and_rebuilds_the_same_table(smoke_on_cluster, tmp_path):
    out, _ = smoke_on_cluster
    copy = tmp_path / "again"
    shutil.copytree(out, copy)
    before = {path.name: path.read_bytes() for path in (copy / RUNS).iterdir()}
    _, meta = run_study(load_study(SMOKE), copy, workers=1, show_progress=False)
    assert meta["ran"] == 0 and meta["cached"] == meta["runs"]
    assert {path.name: path.read_bytes() for path in (copy / RUNS).iterdir()} == before
    assert _values(copy).keys() == _values(out).keys()


def test_a_rerun_runs_again_a_run_whose_log_was_truncated_and_says_so(smoke_on_cluster, tmp_path):
    out, _ = smoke_on_cluster
    copy = tmp_path / "truncated"
    shutil.copytree(out, copy)
    victim = sorted((copy / RUNS).glob("*.npz"))[0]
    written = RunLog.load(victim)
    whole = victim.read_bytes()
    victim.write_bytes(whole[: len(whole) // 2])  # a copy cut short, a disk that filled
    _, meta = run_study(load_study(SMOKE), copy, workers=1, show_progress=False)
    assert meta["ran"] == 1 and meta["cached"] == meta["runs"] - 1
    assert len(meta["corrupt"]) == 1 and meta["corrupt"][0].startswith(victim.stem)
    assert f"of the {len(whole)} B written" in meta["corrupt"][0]
    again = RunLog.load(victim)  # whole again: the same run
    assert (again.status, len(again)) == (written.status, len(written))


BROKEN = """
    from wbr_dyn import register_controller

    class Broken:
        '''Raises on its first step.'''
        log_channels = {}

        def __init__(self, robot, parameters):
            pass

        def reset(self):
            pass

        def step(self, observation, dt):
            raise RuntimeError("broken on purpose")

    register_controller("broken", Broken)
"""


def test_a_run_that_raises_is_retried_once_recorded_and_the_others_go_on(tmp_path):
    plugin = tmp_path / "broken.py"
    plugin.write_text(textwrap.dedent(BROKEN))
    study = tmp_path / "study.toml"
    study.write_text(
        textwrap.dedent(
            """
            controllers = ["broken", "baseline"]
            [fixed]
            "scenario.duration" = 2.0
            [terrains]
            train = ["flat"]
            [objective]
            relative_to = ""
            quantity = "max_pitch"
            """
        )
    )
    out = tmp_path / "out"
    args = ["--plugin", str(plugin), "study", str(study), "--out", str(out), "--workers", "1"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    meta = json.loads((out / "study.json").read_text())
    assert (meta["ran"], meta["failed"], meta["retried"]) == (1, 1, 1)
    failed = [row for row in read_study_table(out) if row["outcome"] == "failed"]
    assert len(failed) == 1 and failed[0]["controller"] == "broken"
    assert "broken on purpose" in failed[0]["error"]
    assert "broken on purpose" in (out / "report.md").read_text()
    # a failed run is not done: the next invocation tries it again
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 0, again.output
    meta = json.loads((out / "study.json").read_text())
    assert (meta["ran"], meta["cached"], meta["failed"]) == (0, 1, 1)


OPTIMIZE = """
    mode = "optimize"
    controllers = ["hybrid-suspension"]
    [fixed]
    "scenario.stand_time" = 1.0
    [parameters]
    "controller.skyhook.passive_damping" = {{ low = 100.0, high = 400.0 }}
    [terrains]
    train = [{{ kind = "step", step_height = 0.02 }}]
    [objective]
    relative_to = ""
    [search]
    trials = {trials}
    seed = 3
"""


def test_optimize_asks_optuna_tells_it_and_resumes_with_more_trials(tmp_path):
    import optuna

    study = tmp_path / "study.toml"
    out = tmp_path / "out"
    study.write_text(textwrap.dedent(OPTIMIZE.format(trials=2)))
    _, first = run_study(load_study(study), out, workers=1, show_progress=False)
    assert first["ran"] == 3  # the default and two trials, one run each
    study.write_text(textwrap.dedent(OPTIMIZE.format(trials=4)))
    _, second = run_study(load_study(study), out, workers=1, show_progress=False)
    assert second["ran"] == 2 and second["cached"] == 3
    storage = optuna.storages.JournalStorage(
        optuna.storages.journal.JournalFileBackend(str(out / "optuna.journal"))
    )
    told = optuna.load_study(study_name="study", storage=storage).trials
    assert [trial.state.name for trial in told] == ["COMPLETE"] * 4
    trials = json.loads((out / "trials.json").read_text())["trials"]
    by_label = {trial["label"]: trial for trial in trials if trial["set"] == "train"}
    for trial in told:  # each told objective is the run's own figure
        assert by_label[f"optuna {trial.number}"]["objective"] == pytest.approx(trial.value)


def _results(folder: Path) -> dict[str, bytes]:
    runs = folder / RUNS
    return {p.name: p.read_bytes() for p in runs.glob("*.json")} if runs.is_dir() else {}


# Eleven short runs on flat ground (the default and ten limits): enough left to kill the
# driver once three are done.
KILLED = """
controllers = ["baseline"]
[fixed]
"scenario.duration" = 1.0
"scenario.stand_time" = 0.5
[parameters]
"controller.balance.position_error_limit" = [0.1, 0.15, 0.2, 0.25, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6]
[terrains]
train = ["flat"]
[objective]
relative_to = ""
quantity = "max_pitch"
"""


def test_a_driver_killed_mid_study_loses_no_finished_run_and_reruns_none(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(textwrap.dedent(KILLED))
    out = tmp_path / "out"
    command = [sys.executable, "-m", "sim.console", "study", str(study), "--out", str(out)]
    driver = subprocess.Popen(
        [*command, "--workers", "2"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 120.0
    while len(_results(out)) < 3 and time.monotonic() < deadline and driver.poll() is None:
        time.sleep(0.05)
    assert driver.poll() is None, "the study ended before it could be killed"
    os.kill(driver.pid, signal.SIGKILL)
    driver.wait()
    time.sleep(3.0)  # the workers end with their driver
    kept = _results(out)
    assert len(kept) >= 3 and not (out / "table.parquet").exists()
    _, meta = run_study(load_study(study), out, workers=1, show_progress=False)
    assert meta["cached"] == len(kept)  # every finished run found...
    assert not set(meta["keys_ran"]) & {
        name.removesuffix(".json") for name in kept
    }  # ...none rerun
    assert all(_results(out)[name] == content for name, content in kept.items())
    assert not list((out / RUNS).glob(".*"))  # what the killed writers left is gone
    trials = json.loads((out / "trials.json").read_text())["trials"]
    keys = {run["key"] for trial in trials for run in trial["runs"]}
    assert keys == {row["key"] for row in read_study_table(out)}  # the table is complete
    assert meta["ran"] + meta["cached"] == meta["runs"] == len(keys)
