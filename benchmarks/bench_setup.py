"""What the README's two commands take on this machine: time and disk.

A fresh virtual environment in a temporary folder, the project installed
into it as ``make`` does (``pip install -e .[dev]``, pip's download cache as it
is), then ``wbr reproduce`` and the test suite run from it as ``make test`` runs it
(on every core). Sizes are of the
environment and of the report folder.
"""

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _megabytes(path: Path) -> float:
    total = 0
    for folder, _, files in os.walk(path):
        for name in files:
            file = Path(folder) / name
            if not file.is_symlink():
                total += file.stat().st_size
    return total / 2**20


def _timed(command: list[str], cwd: Path, check: bool = True) -> tuple[float, int]:
    """(wall time [s], exit code) of ``command``; a failure raises when ``check``."""
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, check=check, capture_output=True, text=True)
    return time.perf_counter() - start, done.returncode


def run() -> dict[str, object]:
    with tempfile.TemporaryDirectory() as folder:
        venv = Path(folder) / "venv"
        python = venv / "bin" / "python"
        pip = [str(python), "-m", "pip", "install", "--quiet"]
        install = sum(
            _timed(command, ROOT)[0]
            for command in (
                [sys.executable, "-m", "venv", str(venv)],
                [*pip, "--upgrade", "pip"],
                [*pip, "-e", ".[dev]"],
            )
        )
        results = Path(folder) / "results"
        reproduce, _ = _timed([str(venv / "bin" / "wbr"), "reproduce", "--out", str(results)], ROOT)
        tests, code = _timed(
            [str(python), "-m", "pytest", "-q", "-p", "no:cacheprovider", "-n", "auto"],
            ROOT,
            check=False,
        )
        return {
            "install_seconds": install,
            "reproduce_seconds": reproduce,
            "test_seconds": tests,
            "test_exit_code": code,
            "venv_megabytes": _megabytes(venv),
            "results_megabytes": _megabytes(results),
            "cpu_count": os.cpu_count(),
        }
