"""What a worker does with one run: simulate it, write its log and its rows, return them.

Each run is a task on its own: its own simulator client, its log written
(atomically) as soon as it ends, then its result file, so that a result on
disk always has its log beside it. Only the result, a small dictionary of
paths and rows, goes back to the driver.

A result file ``runs/<key>.json`` holds the run's spec, its status, its rows
(:func:`analysis.measure.run_rows.run_rows`), its log's file name, the attempts it
took, the time spent simulating and writing, and the log's size and SHA-256, so
that a rerun re-runs a run whose log was truncated or changed (:func:`log_problem`).
"""

import hashlib
import json
import time
from pathlib import Path

from analysis.output.result_files import write_atomically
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
    from analysis.measure.run_rows import run_rows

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
    log_name, log_check = "", {}
    if keep_log:
        saved = log.save(runs / f"{key}.npz")
        log_name, log_check = saved.name, file_check(saved)
    result = {
        "key": key,
        **spec_record(spec),
        "outcome": "ok",
        "status": log.status,
        "error": "",
        "log": log_name,
        **log_check,
        "rows": rows,
        "simulation_time": simulated - started,  # [s] the robot loaded and the run
        "rows_time": measured - simulated,  # [s]
        "writing_time": time.perf_counter() - measured,  # [s] the log
    }
    write_result(runs / f"{key}.json", result)
    return result


def file_check(path: Path) -> dict[str, object]:
    """What a finished log is: its size [B] and SHA-256.

    For :func:`log_problem` to verify before a rerun trusts it.
    """
    return {"log_bytes": path.stat().st_size, "log_sha256": _sha256(path)}


def log_problem(folder: Path, result: dict[str, object]) -> str:
    """Why the log a result names is not the one it wrote (missing, truncated or changed).

    "" if it is, or if the result names none.
    """
    name = str(result.get("log") or "")
    if not name:
        return ""
    path = Path(folder) / RUNS / name
    if not path.is_file():
        return f"its log {name} is missing"
    size = path.stat().st_size
    if "log_bytes" in result and size != result["log_bytes"]:
        return f"its log {name} has {size} B of the {result['log_bytes']} B written"
    if "log_sha256" in result and _sha256(path) != result["log_sha256"]:
        return f"its log {name} changed since it was written"
    return ""


def _sha256(path: Path) -> str:
    with open(path, "rb") as stream:
        return hashlib.file_digest(stream, "sha256").hexdigest()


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
