"""The study engine: runs per second on 1 and 2 workers, and its overhead per run.

The same study (``benchmarks/study_bench.toml``: 27 runs on the paper's
terrains with their logs, every run new each time) three ways: serially in
this process, on a Dask LocalCluster of 1 worker, and of 2.

- Scaling = (runs/s on 2 Dask workers) / (2 x runs/s on 1): the target is
  at least 0.8; against 2 x serial too, which pays no Dask cost at all.
  Runs per second count the study from its first run to its report; the
  cluster's start is reported beside it (``cluster_start_seconds``).
- The overhead per run is what a worker-second spends outside the
  simulation on each run (scheduling, the run's rows, its log's writing,
  the driver's bookkeeping): (workers x wall - sum of the runs' simulation
  times) / that sum, with wall from the first run to the last, on 1 Dask
  worker (target: at most 5%). The report's writing, once per study, is
  reported beside it (``report_seconds``).

The stress matrix's speed (issue 34's target: its compiled path at least 3 times its
Python path on the same machine) is timed on a sample of it
(``benchmarks/stress_bench.toml``: one setting of each terrain family for each of its
controllers, 35 runs), serially, each engine on both paths one after the other
(``stress``): the same study but for ``world.simulator`` and ``world.compiled``.
"""

import dataclasses
import json
import tempfile
import time
from pathlib import Path

from sim.study.executors import DaskExecutor, SerialExecutor
from sim.study.study_file import load_study
from sim.study.study_runner import run_study

STUDY = Path(__file__).with_name("study_bench.toml")
STRESS = Path(__file__).with_name("stress_bench.toml")
STRESS_TARGET = 3.0  # compiled / Python, runs per second


def _stress() -> dict[str, object]:
    """Runs per second of the stress sample per engine, Python and compiled, and the ratio."""
    study = load_study(STRESS)
    results: dict[str, object] = {
        "study": STRESS.name,
        "target_compiled_over_python": STRESS_TARGET,
    }
    for simulator in ("pybullet", "mujoco"):
        entry: dict[str, object] = {}
        for compiled in (False, True):
            fixed = dict(study.fixed) | {"world.simulator": simulator, "world.compiled": compiled}
            variant = dataclasses.replace(study, fixed=tuple(sorted(fixed.items())))
            with tempfile.TemporaryDirectory() as folder:
                start = time.perf_counter()
                _, meta = run_study(
                    variant, Path(folder), show_progress=False, executor=SerialExecutor()
                )
                wall = time.perf_counter() - start
            if meta["ran"] != meta["runs"]:
                raise AssertionError(f"the stress sample ran {meta['ran']} of {meta['runs']} runs")
            entry["compiled_seconds" if compiled else "python_seconds"] = wall
            entry["runs"] = meta["runs"]
        python, compiled_wall = entry["python_seconds"], entry["compiled_seconds"]
        assert isinstance(python, float) and isinstance(compiled_wall, float)
        entry["compiled_over_python"] = python / compiled_wall
        results[simulator] = entry
    return results


def _measure(make: object, workers: int) -> dict[str, float]:
    started = time.perf_counter()
    executor = make()
    start = time.perf_counter() - started
    with tempfile.TemporaryDirectory() as folder:
        _, meta = run_study(load_study(STUDY), Path(folder), show_progress=False, executor=executor)
        results = [json.loads(path.read_text()) for path in (Path(folder) / "runs").glob("*.json")]
    simulated = sum(result["simulation_time"] for result in results)
    runs = len(results)
    wall, report = meta["wall_time"], meta["report_time"]  # [s] the runs; the files after
    return {
        "runs": runs,
        "cluster_start_seconds": start,
        "wall_seconds": wall,
        "report_seconds": report,
        "runs_per_second": runs / (wall + report),
        "simulation_seconds_per_run": simulated / runs,
        "rows_seconds_per_run": sum(r["rows_time"] for r in results) / runs,
        "log_writing_seconds_per_run": sum(r["writing_time"] for r in results) / runs,
        "overhead_share": (workers * wall - simulated) / simulated,
    }


def run() -> dict[str, object]:
    serial = _measure(SerialExecutor, 1)
    one = _measure(lambda: DaskExecutor(workers=1), 1)
    two = _measure(lambda: DaskExecutor(workers=2), 2)
    return {
        "study": STUDY.name,
        "serial": serial,
        "dask_1_worker": one,
        "dask_2_workers": two,
        "scaling_2_workers_vs_1": two["runs_per_second"] / (2 * one["runs_per_second"]),
        "scaling_2_workers_vs_serial": two["runs_per_second"] / (2 * serial["runs_per_second"]),
        "target_scaling": 0.8,
        "overhead_share_1_worker": one["overhead_share"],
        "target_overhead_share": 0.05,
        "stress": _stress(),
    }
