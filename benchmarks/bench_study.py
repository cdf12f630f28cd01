"""The study engine: runs per second on 1 and 2 workers, and its overhead per run.

The same study (``studies/smoke.toml``, every run new each time) three ways:
serially in this process, on a Dask LocalCluster of 1 worker, and of 2.
Scaling = (runs/s on 2 Dask workers) / (2 x runs/s serially): the serial
executor has no Dask cost at all, so this is the stricter ratio (target:
at least 0.8). The overhead per run is everything a worker-second spends
outside the simulation itself (scheduling, the cluster's start, each
run's table rows and log writing, the trials, table and report at the end):
(workers x wall - sum of the runs' simulation times) / that sum, on 1 Dask
worker (target: at most 5%).
"""

import json
import tempfile
from pathlib import Path

from sim.study.executors import DaskExecutor, SerialExecutor
from sim.study.study_file import load_study
from sim.study.study_runner import run_study

STUDY = Path(__file__).parents[1] / "studies" / "smoke.toml"


def _measure(executor: object, workers: int) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as folder:
        _, meta = run_study(load_study(STUDY), Path(folder), show_progress=False, executor=executor)
        results = [json.loads(path.read_text()) for path in (Path(folder) / "runs").glob("*.json")]
    simulated = sum(result["simulation_time"] for result in results)
    runs = len(results)
    wall = meta["wall_time"]
    return {
        "runs": runs,
        "wall_seconds": wall,
        "runs_per_second": runs / wall,
        "simulation_seconds": simulated,
        "rows_seconds_per_run": sum(r["rows_time"] for r in results) / runs,
        "log_writing_seconds_per_run": sum(r["writing_time"] for r in results) / runs,
        "overhead_share": (workers * wall - simulated) / simulated,
    }


def run() -> dict[str, object]:
    serial = _measure(SerialExecutor(), 1)
    one = _measure(DaskExecutor(workers=1), 1)
    two = _measure(DaskExecutor(workers=2), 2)
    return {
        "study": STUDY.name,
        "serial": serial,
        "dask_1_worker": one,
        "dask_2_workers": two,
        "scaling_2_workers_vs_serial": two["runs_per_second"] / (2 * serial["runs_per_second"]),
        "scaling_2_workers_vs_1": two["runs_per_second"] / (2 * one["runs_per_second"]),
        "target_scaling": 0.8,
        "overhead_share_1_worker": one["overhead_share"],
        "target_overhead_share": 0.05,
    }
