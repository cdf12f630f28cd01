"""How soon the command line answers: ``wbr --help`` and ``wbr run --help``.

Each is run as a user runs it, a new process of the installed ``wbr`` script,
``repeat`` times; the median is held to its target (issue: 0.3 s and 0.5 s on
the 2-core machine the suite runs on).
"""

import statistics
import subprocess
import sys
import time
from pathlib import Path

TARGETS = {"help": 0.3, "run_help": 0.5}  # [s]
COMMANDS = {"help": ["--help"], "run_help": ["run", "--help"]}


def _seconds(arguments: list[str]) -> float:
    script = Path(sys.executable).with_name("wbr")
    start = time.perf_counter()
    subprocess.run([str(script), *arguments], check=True, capture_output=True)
    return time.perf_counter() - start


def run(repeat: int = 9) -> dict[str, object]:
    results: dict[str, object] = {}
    for name, arguments in COMMANDS.items():
        _seconds(arguments)  # the first call warms the file cache
        times = [_seconds(arguments) for _ in range(repeat)]
        median = statistics.median(times)
        results[name] = {
            "median_seconds": median,
            "best_seconds": min(times),
            "target_seconds": TARGETS[name],
            "met": median <= TARGETS[name],
        }
    return results
