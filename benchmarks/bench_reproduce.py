"""Wall time of ``wbr reproduce`` (target: at most 60 s on 2 cores), and how the
paper's runs without the sweep scale from one worker (serially, in this
process) to two (a Dask LocalCluster, its start included): speed-up / 2,
the share of linear scaling (target: at least 0.8).

Then the same reproduction on the compiled path (``world.compiled``) in the default
engine and in MuJoCo, beside MuJoCo's Python path: issue 34's target is 30 s on 2
cores (``compiled``)."""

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
    mujoco = {"world.simulator": "mujoco"}
    compiled = {
        "default_engine_seconds": _wall(overrides={"world.compiled": True}),
        "mujoco_seconds": _wall(overrides={**mujoco, "world.compiled": True}),
        "mujoco_python_path_seconds": _wall(overrides=mujoco),
        "target_seconds": 30.0,
    }
    return {
        "compiled": compiled,
        "wall_seconds": wall,
        "cpu_count": os.cpu_count(),
        "target_seconds": 60.0,
        "sweep": True,
        "no_sweep_1_worker_seconds": one,
        "no_sweep_2_workers_seconds": two,
        "no_sweep_scaling": one / (2.0 * two),
        "target_scaling": 0.8,
    }
