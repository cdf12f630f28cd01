"""Ctrl-C (SIGINT) at each stage of a command, in a subprocess as a user's terminal
sends it: exit status 130, one line on stderr and no traceback, and what is on disk
complete (``sim.console``). SIGKILL while saving is in ``tests/wbr_dyn/test_atomic_file.py``.
"""

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sim.interrupts import INTERRUPTED, deferred_interrupt
from wbr_dyn.run_log import RunLog

ROOT = Path(__file__).resolve().parents[2]
WBR = [sys.executable, "-m", "sim.console"]


def _default_sigint():
    """In the child: Ctrl-C as in a terminal, even where this test runs with SIGINT
    ignored (a shell's background job), which the child would inherit."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(args, when, cwd, pids=None):
    """Run ``wbr args``, send SIGINT once ``when()`` is true; (exit code, stderr lines).
    The process's id goes into ``pids``, for ``when`` to look at."""
    process = subprocess.Popen(
        [*WBR, *args],
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
    )
    if pids is not None:
        pids.append(process.pid)
    deadline = time.monotonic() + 120.0
    while not when() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)
    assert process.poll() is None, "the command ended before it could be interrupted"
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    return process.returncode, _lines(stderr)


def _lines(stderr):
    """What a terminal shows of ``stderr``: its lines, a progress bar's carriage returns
    splitting them too, without the bars and PyBullet's banner."""
    shown = [line.strip() for line in re.split(r"[\r\n]", stderr)]
    return [line for line in shown if line and "%|" not in line and "build time" not in line]


def _handles_sigint(pid):
    """True once Python in process ``pid`` catches SIGINT (Linux: its SigCgt mask)."""
    status = Path(f"/proc/{pid}/status").read_text()
    caught = next(line for line in status.splitlines() if line.startswith("SigCgt:"))
    return bool(int(caught.split()[1], 16) & (1 << (signal.SIGINT - 1)))


@pytest.mark.skipif(not Path("/proc/self/status").is_file(), reason="needs Linux's /proc")
def test_ctrl_c_while_importing_exits_130_in_one_line(tmp_path):
    pids, caught = [], []

    def importing():
        """1 s into the toolkit's imports (2 to 4 s long): Python catches SIGINT, and
        its own start-up is behind."""
        if not caught and pids and _handles_sigint(pids[0]):
            caught.append(time.monotonic())
        return bool(caught) and time.monotonic() > caught[0] + 1.0

    args = ["run", "--set", "scenario.duration=60", "--out", str(tmp_path / "run.npz")]
    code, lines = _interrupt(args, importing, ROOT, pids)  # a run far longer than 1 s
    assert code == INTERRUPTED
    assert len(lines) <= 1 and not any("Traceback" in line for line in lines)
    log = tmp_path / "run.npz"
    assert not log.exists() or RunLog.load(log).status == "interrupted"


STEPPING = """
import pathlib, sys
import sim.runner
from sim.console import main

ready, step = pathlib.Path(sys.argv[1]), sim.runner.Simulation.step


def stepping(self):  # says once that the simulation has run a second
    if self.steps == 1000:
        ready.write_text("stepping")
    return step(self)


sim.runner.Simulation.step = stepping
sys.argv = ["wbr", *sys.argv[2:]]
main()
"""


def _interrupt_when_marked(script, ready, args):
    """Run ``wbr args`` through the wrapper ``script``, which writes the file ``ready``
    when the stage to interrupt has come; SIGINT then: (exit code, stderr lines)."""
    process = subprocess.Popen(
        [sys.executable, "-c", script, str(ready), *args],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
    )
    deadline = time.monotonic() + 120.0
    while not ready.exists() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    return process.returncode, _lines(stderr)


def test_ctrl_c_while_simulating_keeps_the_part_that_ran(tmp_path):
    log, ready = tmp_path / "run.npz", tmp_path / "ready"
    code, lines = _interrupt_when_marked(
        STEPPING, ready, ["run", "--duration", "300", "--out", str(log)]
    )
    assert code == INTERRUPTED
    assert not any("Traceback" in line for line in lines)
    kept = RunLog.load(log)  # complete, with every step that ran
    assert kept.status == "interrupted" and 1.0 <= kept["time"][-1] < 300.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ready", "run.npz"]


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


SLOW_SAVE = """
import pathlib, sys, time
import numpy as np
import wbr_dyn.run_log as run_log
from sim.console import main

ready = pathlib.Path(sys.argv[1])
savez = np.savez


def slow_savez(stream, **arrays):  # a save that takes a second, and says it started
    ready.write_text("saving")
    time.sleep(1.0)
    savez(stream, **arrays)


run_log.np.savez = slow_savez
sys.argv = ["wbr", *sys.argv[2:]]
main()
"""


def test_ctrl_c_while_saving_finishes_the_log_and_exits_130_in_one_line(tmp_path):
    log, ready = tmp_path / "run.npz", tmp_path / "ready"
    code, lines = _interrupt_when_marked(
        SLOW_SAVE, ready, ["run", "--duration", "1", "--out", str(log)]
    )
    assert code == INTERRUPTED
    assert lines == [f"wbr run: interrupted (Ctrl-C) while saving; the log was finished: {log}"]
    assert RunLog.load(log).status == "completed"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ready", "run.npz"]
