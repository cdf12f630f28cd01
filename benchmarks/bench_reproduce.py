"""Wall time of ``wbr reproduce`` (target: at most 60 s on 2 cores), and how the
paper's runs without the sweep scale from one worker (serially, in this
process) to two (a Dask LocalCluster, its start included): speed-up / 2,
the share of linear scaling (target: at least 0.8)."""

import os
import tempfile
import time
from pathlib import Path

from sim.reproduce import reproduce


def _wall(**options: object) -> float:
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        reproduce(Path(folder), show_progress=False, **options)
        return time.perf_counter() - start


def run() -> dict[str, object]:
    wall = _wall()
    one = _wall(sweep=False, workers=1)
    two = _wall(sweep=False, workers=2)
    return {
        "wall_seconds": wall,
        "cpu_count": os.cpu_count(),
        "target_seconds": 60.0,
        "sweep": True,
        "no_sweep_1_worker_seconds": one,
        "no_sweep_2_workers_seconds": two,
        "no_sweep_scaling": one / (2.0 * two),
        "target_scaling": 0.8,
    }
