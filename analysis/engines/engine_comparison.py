"""The engines' drop and coast-down runs, summarised and set against each other.

From the logs of ``sim.engine_check`` (the same scenario in each engine):

- a drop: when both wheels first touch, the largest total normal force of
  the impact, the head's lowest point and where it settles (mean of the last
  0.5 s);
- a coast-down: the head's top speed, where the stop is commanded and how
  far the robot rolls from there, the largest pitch;
- per run, the two engines' head height and forward speed sample by sample:
  RMS and largest difference.

``write_engine_check`` writes all of it, with the static-stance checks, to
one JSON file (``engines.json``), and the figure of both runs.
"""

import dataclasses
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.run_log import RunLog

from ..output.figures import save_figure
from ..output.result_files import write_atomically

SETTLE_WINDOW = 0.5  # [s] at the end of a run, over which "settled" is averaged


def drop_summary(log: RunLog) -> dict[str, float]:
    """Touchdown [s], peak total normal force [N], lowest and settled head height [m]."""
    both = np.flatnonzero(log["contact_true"].min(axis=1) > 0.0)
    touchdown = int(both[0]) if len(both) else len(log) - 1
    z = log["head_position"][:, 2]
    settled = log.time > log.time[-1] - SETTLE_WINDOW
    return {
        "touchdown_s": float(log.time[touchdown]),
        "peak_normal_force_N": float(log["contact_force_true"].sum(axis=1).max()),
        "lowest_head_z_m": float(z[touchdown:].min()),
        "settled_head_z_m": float(z[settled].mean()),
    }


def coast_summary(log: RunLog, stop_time: float) -> dict[str, float]:
    """The drop-and-stop run's figures.

    Top speed [m/s], head x at the stop command and the distance rolled after it [m], the
    largest |pitch| [rad].
    """
    x = log["head_position"][:, 0]
    stop = int(np.searchsorted(log.time, stop_time))
    return {
        "top_speed_mps": float(log["head_velocity"][:, 0].max()),
        "x_at_stop_m": float(x[stop]),
        "stopping_distance_m": float(x[-1] - x[stop]),
        "max_pitch_rad": float(np.abs(log["pitch"]).max()),
    }


def difference(a: RunLog, b: RunLog) -> dict[str, float]:
    """The two runs' head height [m] and forward speed [m/s].

    RMS and largest difference over the samples both have.
    """
    n = min(len(a), len(b))
    dz = a["head_position"][:n, 2] - b["head_position"][:n, 2]
    dv = a["head_velocity"][:n, 0] - b["head_velocity"][:n, 0]
    return {
        "head_z_rms_m": float(np.sqrt(np.mean(dz**2))),
        "head_z_max_m": float(np.abs(dz).max()),
        "head_speed_rms_mps": float(np.sqrt(np.mean(dv**2))),
        "head_speed_max_mps": float(np.abs(dv).max()),
    }


def engine_check_results(
    stance: Sequence[object], runs: dict[str, dict[str, RunLog]], stop_time: float
) -> dict[str, Any]:
    """The JSON tree.

    ``stance`` checks, per run and engine a summary, per run the difference of the first two engines
    (``runs``: run name -> engine -> log).
    """
    summaries: dict[str, dict[str, object]] = {}
    differences = {}
    for name, logs in runs.items():
        summaries[name] = {
            engine: {
                "status": log.status,
                **(drop_summary(log) if name == "drop" else coast_summary(log, stop_time)),
            }
            for engine, log in logs.items()
        }
        first, second = list(logs.values())[:2]
        differences[name] = difference(first, second)
    return {
        "stance": [dataclasses.asdict(check) for check in stance],
        "runs": summaries,
        "differences": differences,
        "engines": {
            engine: log.metadata.get("simulator", {}).get("version", "unknown")
            for logs in runs.values()
            for engine, log in logs.items()
        },
    }


def plot_engine_runs(runs: dict[str, dict[str, RunLog]], path: Path) -> Path:
    """The drop's head height and the coast-down's speed, each engine a line."""
    figure = Figure(figsize=(9.0, 3.6), layout="constrained")
    drop_axes, coast_axes = figure.subplots(1, 2)
    for log in runs["drop"].values():
        drop_axes.plot(log.time, log["head_position"][:, 2], label=log.engine)
    for log in runs["coast"].values():
        coast_axes.plot(log.time, log["head_velocity"][:, 0], label=log.engine)
    drop_axes.set(title="drop from 10 cm", xlabel="time [s]", ylabel="head z [m]")
    coast_axes.set(title="drive and stop", xlabel="time [s]", ylabel="head forward speed [m/s]")
    drop_axes.legend()
    coast_axes.legend()
    return save_figure(figure, path)


def write_engine_check(results: dict[str, object], path: Path) -> Path:
    """``results`` as JSON at ``path``, atomically."""
    return write_atomically(
        Path(path), lambda handle: json.dump(results, handle, indent=1, sort_keys=True)
    )


def read_engine_check(path: Path) -> dict[str, object]:
    """What :func:`write_engine_check` wrote."""
    return json.loads(Path(path).read_text(encoding="utf-8"))
