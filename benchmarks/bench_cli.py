"""How soon the command line answers: ``wbr --help``, ``wbr run --help``, and a whole run.

Each is run as a user runs it, a new process of the installed ``wbr`` script,
``repeat`` times; the median is held to its target (issue: 0.3 s and 0.5 s on
the 2-core machine the suite runs on). The whole run is the rugged terrain in MuJoCo
(14 s of simulation) on the compiled path, warm (its numba cache filled by the first
call), held to issue 34's 1.5 s, beside the same run on the Python path and the floor
no run can go under: a process that only imports the libraries a compiled MuJoCo run
needs (``FLOOR``).
"""

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGETS = {"help": 0.3, "run_help": 0.5, "run_compiled": 1.5}  # [s]
COMMANDS = {"help": ["--help"], "run_help": ["run", "--help"]}
RUN = ["run", "--terrain", "rugged", "--simulator", "mujoco"]
RUNS = {"run_compiled": [*RUN, "--set", "world.compiled=true"], "run_python": RUN}
RUN_REPEAT = 3  # whole runs, each a few seconds
FLOOR = "import numpy, pinocchio, mujoco, scipy.optimize, numba"


def _seconds(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - start


def run(repeat: int = 9) -> dict[str, object]:
    script = str(Path(sys.executable).with_name("wbr"))
    results: dict[str, object] = {}
    with tempfile.TemporaryDirectory() as folder:
        out = ["--out", str(Path(folder) / "run.npz")]
        commands = {name: [script, *arguments] for name, arguments in COMMANDS.items()}
        commands["imports"] = [sys.executable, "-c", FLOOR]
        commands |= {name: [script, *arguments, *out] for name, arguments in RUNS.items()}
        for name, command in commands.items():
            _seconds(command)  # the first call warms the file cache (and the numba cache)
            count = RUN_REPEAT if name in RUNS else repeat
            times = [_seconds(command) for _ in range(count)]
            median = statistics.median(times)
            entry: dict[str, object] = {"median_seconds": median, "best_seconds": min(times)}
            if name in TARGETS:
                entry |= {"target_seconds": TARGETS[name], "met": median <= TARGETS[name]}
            results[name] = entry
    return results
