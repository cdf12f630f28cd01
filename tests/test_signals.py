"""Ctrl-C (SIGINT) at each stage of a command, in a subprocess as a user's terminal
sends it: exit status 130, one line on stderr and no traceback, and what is on disk
complete (``sim.console``). SIGKILL while saving is in ``tests/test_atomic_file.py``.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sim.console import INTERRUPTED, deferred_interrupt
from wbr_dyn.run_log import RunLog

ROOT = Path(__file__).resolve().parents[1]
WBR = [sys.executable, "-m", "sim.console"]


def _interrupt(args, when, cwd):
    """Run ``wbr args``, send SIGINT once ``when()`` is true; (exit code, stderr lines)."""
    process = subprocess.Popen(
        [*WBR, *args], cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    deadline = time.monotonic() + 120.0
    while not when() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)
    assert process.poll() is None, "the command ended before it could be interrupted"
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    lines = [line for line in stderr.splitlines() if line.strip() and "%|" not in line]
    return process.returncode, [line for line in lines if "build time" not in line]


def test_ctrl_c_while_importing_exits_130_in_one_line(tmp_path):
    started = time.monotonic()
    code, lines = _interrupt(
        ["run", "--out", str(tmp_path / "run.npz")], lambda: time.monotonic() > started + 0.4, ROOT
    )
    assert code == INTERRUPTED
    assert len(lines) <= 1 and not any("Traceback" in line for line in lines)
    log = tmp_path / "run.npz"
    assert not log.exists() or RunLog.load(log).status == "interrupted"


def test_ctrl_c_while_simulating_keeps_the_part_that_ran(tmp_path):
    log = tmp_path / "run.npz"
    started = time.monotonic()
    code, lines = _interrupt(
        ["run", "--duration", "300", "--out", str(log)],
        lambda: time.monotonic() > started + 8.0,
        ROOT,
    )
    assert code == INTERRUPTED and not any("Traceback" in line for line in lines)
    kept = RunLog.load(log)  # complete, with every step that ran
    assert kept.status == "interrupted" and 0.0 < kept["time"][-1] < 300.0
    assert not list(tmp_path.glob(".*"))


def test_ctrl_c_during_a_study_keeps_its_finished_runs_whole(tmp_path):
    out = tmp_path / "study"
    smoke = ROOT / "studies" / "smoke.toml"
    code, lines = _interrupt(
        ["study", str(smoke), "--out", str(out), "--workers", "1"],
        lambda: len(list((out / "runs").glob("*.json"))) >= 2,
        ROOT,
    )
    assert code == INTERRUPTED
    assert lines[-1].startswith("wbr: interrupted (Ctrl-C)")
    assert not any("Traceback" in line for line in lines)
    logs = sorted((out / "runs").glob("*.npz"))
    assert len(logs) >= 2 and all(RunLog.load(path).status for path in logs)
    assert not list((out / "runs").glob(".*"))


def test_ctrl_c_while_saving_is_held_until_the_save_is_done():
    done = []
    with pytest.raises(KeyboardInterrupt), deferred_interrupt():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # the signal has arrived: nothing raised inside
        done.append("saved")
    assert done == ["saved"]
