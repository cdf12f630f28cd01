"""What a worker does with one run: simulate it, write its log and its rows, return them.

Each run is a task on its own: its own simulator client, its log written
(atomically) as soon as it ends, then its result file, so that a result on
disk always has its log beside it. Only the result, a small dictionary of
paths and rows, goes back to the driver.

A result file ``runs/<key>.json`` holds the run's spec, its status, its rows
(:func:`analysis.run_rows.run_rows`), its log's file name, the attempts it
took, and the time spent simulating and writing.
"""

import json
import time
from pathlib import Path

from analysis.result_files import write_atomically
from wbr_dyn.control.registry import load_plugin

from .run_spec import RunSpec

RUNS = "runs"  # a study's folder for its runs' logs and result files


def spec_record(spec: RunSpec) -> dict[str, object]:
    """The spec as plain data, for the result file and the table."""
    return {
        "terrain": spec.terrain.label,
        "terrain_spec": spec.terrain.spec,
        "controller": spec.controller,
        "parameters": {name: value for name, value in spec.parameters},
        "seed": spec.seed,
        "speed": spec.speed,
        "robot": spec.robot.urdf or "",
    }


def execute_run(
    spec: RunSpec, key: str, folder: str, keep_log: bool, plugins: tuple[str, ...] = ()
) -> dict[str, object]:
    """Run ``spec``, write ``folder/runs/<key>.npz`` (if ``keep_log``) and ``<key>.json``."""
    from analysis.run_rows import run_rows

    from ..runner import run

    for plugin in plugins:
        load_plugin(plugin)
    started = time.perf_counter()
    robot = spec.robot.load()
    log = run(spec.terrain.resolve(), spec.controller, spec.overrides(), robot)
    simulated = time.perf_counter()
    rows = run_rows(log, robot)
    measured = time.perf_counter()
    runs = Path(folder) / RUNS
    runs.mkdir(parents=True, exist_ok=True)
    log_name = ""
    if keep_log:
        log_name = log.save(runs / f"{key}.npz").name
    result = {
        "key": key,
        **spec_record(spec),
        "outcome": "ok",
        "status": log.status,
        "error": "",
        "log": log_name,
        "rows": rows,
        "simulation_time": simulated - started,  # [s] the robot loaded and the run
        "rows_time": measured - simulated,  # [s]
        "writing_time": time.perf_counter() - measured,  # [s] the log
    }
    write_result(runs / f"{key}.json", result)
    return result


def write_result(path: Path, result: dict[str, object]) -> None:
    """Write ``result`` as JSON atomically: a finished file or none."""
    write_atomically(path, lambda stream: json.dump(result, stream, default=_plain))


def read_result(path: Path) -> dict[str, object] | None:
    """A result file's content, or None when there is none (or it is not one)."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _plain(value: object) -> object:
    if isinstance(value, tuple):
        return list(value)
    return repr(value)
