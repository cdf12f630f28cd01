"""Every script of ``examples/`` runs, in its short form, and does what its doc says."""

import runpy
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _main(name: str):
    """The example's ``main``, loaded from its file as a user runs it."""
    return runpy.run_path(str(EXAMPLES / name))["main"]


def test_every_example_has_a_test():
    tested = {
        "validate_your_urdf.py",
        "tune_k.py",
        "crouching_baseline.py",  # tests/wbr_dyn/control/test_custom_controller.py
        "run_a_study.py",
        "replay_a_run.py",
        "compare_engines.py",
        "write_robot_logs.py",
    }
    assert {path.name for path in EXAMPLES.glob("*.py")} == tested


def test_validate_your_urdf_passes_on_upkie_and_fails_with_the_legs_swapped(
    upkie_urdf, tmp_path, capsys
):
    """Upkie's published model passes; DIABLO with a description naming each leg's
    joints as the other's fails (the wheels' lateral offsets come out mirrored)."""
    validate = _main("validate_your_urdf.py")
    assert validate([str(upkie_urdf), "--samples", "20"]) == 0
    assert "upkie" in capsys.readouterr().out
    swapped = tmp_path / "swapped.toml"
    swapped.write_text(
        'imu = "imu"\n'
        '[left]\nhip = "right_hip_joint"\nknee = "right_knee_joint"\nwheel = "right_wheel_joint"\n'
        '[right]\nhip = "left_hip_joint"\nknee = "left_knee_joint"\nwheel = "left_wheel_joint"\n'
    )
    urdf = Path(__file__).resolve().parent.parent / "urdf" / "diablo.urdf"
    assert validate([str(urdf), "--description", str(swapped), "--samples", "20"]) == 1
    assert "some checks FAILED" in capsys.readouterr().out


def test_tune_k_writes_a_gains_file(tmp_path, capsys):
    _main("tune_k.py")(["--out", str(tmp_path), "--duration", "3"])
    assert (tmp_path / "k_gains.toml").is_file() and (tmp_path / "k_fit.json").is_file()
    assert "k1 = " in capsys.readouterr().out


def test_run_a_study_runs_then_finds_its_runs_done(tmp_path, capsys):
    study = _main("run_a_study.py")
    study(["--out", str(tmp_path), "--workers", "1"])
    first = capsys.readouterr().out
    assert "6 runs (0 found done)" in first and "head z RMSE" in first
    study(["--out", str(tmp_path), "--workers", "1"])
    assert "6 runs (6 found done)" in capsys.readouterr().out


def test_replay_a_run_writes_one_offline_html(tmp_path):
    html = tmp_path / "replay.html"
    _main("replay_a_run.py")(["--duration", "2", "--html", str(html)])
    text = html.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and "<title>MeshCat</title>" in text


@pytest.mark.slow
def test_compare_engines_runs_both_engines(capsys):
    _main("compare_engines.py")(["--terrain", "rugged"])
    out = capsys.readouterr().out
    assert out.count("completed") == 2 and "pybullet" in out and "mujoco" in out


def test_compare_engines_short_form(tmp_path, capsys):
    """A user's terrain file, 1 m of small steps: both engines cross it."""
    terrain = tmp_path / "steps.toml"
    terrain.write_text('kind = "step"\nstep_height = 0.01\ntop_length = 0.3\n')
    _main("compare_engines.py")(["--terrain", str(terrain), "--controller", "baseline"])
    out = capsys.readouterr().out
    assert "pybullet" in out and "mujoco" in out and "head z RMSE" in out
    assert out.count("completed") == 2, out


def test_write_robot_logs_writes_the_committed_logs(tmp_path, robot, upkie):
    """The script's logs import as the committed ones do, reading for reading."""
    from analysis.logs.log_mapping import load_mapping
    from analysis.logs.measured_log import import_log

    _main("write_robot_logs.py")(["--out", str(tmp_path)])
    committed = EXAMPLES / "logs"
    for name, mapping, model in (
        ("diablo_sdk_50hz", "diablo-sdk", robot),
        ("diablo_table_100hz.csv", "table", robot),
        ("upkie_spine_1khz.mpack", "upkie", upkie),
    ):
        written = import_log(tmp_path / name, load_mapping(mapping), model)
        kept = import_log(committed / name, load_mapping(mapping), model)
        assert written.channels.keys() == kept.channels.keys()
        for channel, values in kept.channels.items():
            np.testing.assert_allclose(written[channel], values, atol=1e-9, err_msg=channel)
