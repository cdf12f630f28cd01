"""Wall time of the whole ``wbr reproduce`` (target: at most 60 s on 2 cores)."""

import os
import tempfile
import time
from pathlib import Path

from sim.reproduce import reproduce


def run() -> dict[str, object]:
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        reproduce(Path(folder), show_progress=False)
        wall = time.perf_counter() - start
    return {
        "wall_seconds": wall,
        "cpu_count": os.cpu_count(),
        "target_seconds": 60.0,
        "sweep": True,
    }
