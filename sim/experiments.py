"""Sets of runs, on the study engine's executor (Dask, or serially).

The paper's evaluation is six runs: Experiments 1-3 (``slope``, ``rugged``,
``sine`` at 0.5 m/s, constant desired leg length) for the baseline and the
admittance. The sweep adds the admittance with other values of the open
quantities: eq. (9)'s m as a fraction of the mass the legs carry, the wheel
coupling k1 = k2 = 0, contact detection that never leaves the ground
(bands of 1000 m/s^2), to see what Table I's gating costs, the
force-based detector instead of Table I. Every other registered controller
(the suspensions beyond the paper, and a user's) runs on the same terrains.
"""

import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, cast

from tqdm import tqdm

from wbr_dyn.control.registry import controller_names, load_plugin, loaded_plugins
from wbr_dyn.exceptions import RunFailedError, RunLogError
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.run_log import RunLog, log_file_name
from wbr_dyn.terrain.kinds import Terrain

from .study.executors import Retrying, make_executor

if TYPE_CHECKING:
    from analysis.measure.metrics import HeadMetrics

PAPER_TERRAINS = ("slope", "rugged", "sine")
SWEEP_MASS_RATIOS = (0.5, 1.0)  # m / m_carried beside the default (the head link's mass)


@dataclass(frozen=True)
class Experiment:
    """One run: a terrain, a controller, parameter overrides, and a label."""

    terrain: "str | Terrain"  # a name or file, or a terrain itself
    controller: str
    overrides: dict[str, object] = field(default_factory=dict)
    variant: str = ""  # empty for the paper's own runs
    robot: RobotSource = field(default_factory=RobotSource)
    log_name: str = ""  # the log's file name; empty: from the key

    @property
    def log_file(self) -> str:
        """``log_name``, or the key's :func:`~wbr_dyn.run_log.log_file_name`."""
        return self.log_name or log_file_name(self.key)

    @property
    def key(self) -> str:
        """The run's name: its terrain and controller, and its variant if any."""
        suffix = f"/{self.variant}" if self.variant else ""
        name = self.terrain.kind if isinstance(self.terrain, Terrain) else self.terrain
        return f"{name}/{self.controller}{suffix}"


def controller_experiments(
    overrides: dict[str, object] | None = None,
    terrains: tuple[str, ...] = PAPER_TERRAINS,
    controllers: tuple[str, ...] | None = None,
    robot: RobotSource | None = None,
) -> list[Experiment]:
    """Each controller (default: every registered one) on each terrain."""
    controllers = controllers or controller_names()
    robot = robot or RobotSource()
    return [
        Experiment(terrain, controller, dict(overrides or {}), robot=robot)
        for terrain in terrains
        for controller in controllers
    ]


def sweep_experiments(
    overrides: dict[str, object] | None = None,
    terrains: tuple[str, ...] = PAPER_TERRAINS,
    robot: RobotSource | None = None,
) -> list[Experiment]:
    """The admittance with m = ratio x carried mass, and with k1 = k2 = 0."""
    robot = robot or RobotSource()
    carried = robot.load().parameters.supported_mass
    base = dict(overrides or {})
    variants = []
    for terrain in terrains:
        for ratio in SWEEP_MASS_RATIOS:
            mass = {"controller.stabilizer.estimator.mass": ratio * carried}
            variants.append((terrain, {**base, **mass}, f"m={ratio:g}"))
        uncoupled = {
            "controller.stabilizer.estimator.k1": 0.0,
            "controller.stabilizer.estimator.k2": 0.0,
        }
        variants.append((terrain, {**base, **uncoupled}, "k=0"))
        never_off = {
            "controller.stabilizer.contact.head_acceleration_band": 1e3,
            "controller.stabilizer.contact.wheel_acceleration_band": 1e3,
        }
        variants.append((terrain, {**base, **never_off}, "no-detection"))
        force = {"controller.stabilizer.contact_method": "force"}
        variants.append((terrain, {**base, **force}, "force-detection"))
    return [
        Experiment(terrain, "admittance", settings, variant, robot)
        for terrain, settings, variant in variants
    ]


def _run_one(
    experiment: Experiment, path: str, plugins: tuple[str, ...], measure: bool
) -> tuple[str, dict[str, "HeadMetrics"] | None]:
    """On a worker.

    Run the experiment, save its log to ``path``; the path and, with ``measure``, the run's metrics
    (None for a run that did not reach its terrain).
    """
    from analysis.reproduction.reproduction_results import run_metrics

    from .runner import run

    for plugin in plugins:
        load_plugin(plugin)
    robot = experiment.robot.load()
    log = run(experiment.terrain, experiment.controller, experiment.overrides, robot)
    saved = str(log.save(path))
    if not measure:
        return saved, None
    try:
        return saved, run_metrics(log, robot.parameters.wheel_radius)
    except RunLogError:
        return saved, None


def run_experiments(
    experiments: list[Experiment],
    workers: int | None = None,
    show_progress: bool = True,
    folder: Path | None = None,
    scheduler: str | None = None,
) -> dict[str, RunLog]:
    """Run every experiment on the study engine's executor, or on the Dask ``scheduler``.

    ``workers`` at a time (default: one per core; 1: serially here).

    Each run saves its log as it ends, in ``folder`` (default: a temporary
    folder, removed once the logs are read back) under its ``log_name``. A run
    that raises is tried once more; if it fails again the others still finish,
    and a :class:`~wbr_dyn.exceptions.RunFailedError` names it, with the
    folder that keeps the finished runs' logs.
    """
    count = min(workers or os.cpu_count() or 1, max(len(experiments), 1))
    executor = Retrying(make_executor(scheduler, count))
    try:
        logs, _ = run_on(executor, experiments, show_progress, folder)
    finally:
        executor.close()
    return logs


def run_on(
    executor: Retrying,
    experiments: list[Experiment],
    show_progress: bool = True,
    folder: Path | None = None,
    measure: bool = False,
) -> tuple[dict[str, RunLog], dict[str, dict[str, "HeadMetrics"]]]:
    """:func:`run_experiments` on an open ``executor`` (left open).

    With ``measure`` each run's task measures it too: (the logs, the metrics by key of the runs that
    reached their terrain).
    """
    temporary = None
    if folder is None:
        temporary = Path(tempfile.mkdtemp(prefix="wbr-runs-"))
    target = Path(folder) if folder is not None else cast(Path, temporary)
    target.mkdir(parents=True, exist_ok=True)
    plugins = loaded_plugins()
    by_key = {experiment.key: experiment for experiment in experiments}
    paths: dict[str, str] = {}
    metrics: dict[str, dict[str, HeadMetrics]] = {}
    failures: dict[str, str] = {}
    for key, experiment in by_key.items():
        path = str(target / experiment.log_file)
        executor.submit(key, _run_one, experiment, path, plugins, measure)
    with tqdm(total=len(by_key), desc="runs", unit="run", disable=not show_progress) as bar:
        while len(paths) + len(failures) < len(by_key):
            key, value, error = executor.next_done()
            if error is None:
                paths[key], measured = cast(tuple[str, dict | None], value)
                if measured is not None:
                    metrics[key] = measured
            else:
                failures[key] = f"{type(error).__name__}: {error}"
            bar.update()
    if failures:
        listed = "; ".join(f"{key}: {text}" for key, text in failures.items())
        raise RunFailedError(
            f"{len(failures)} of {len(by_key)} runs failed twice ({listed}); "
            f"the finished runs' logs are in {target}"
        )
    logs = {key: RunLog.load(paths[key]) for key in by_key}
    if temporary is not None:
        shutil.rmtree(temporary, ignore_errors=True)
    return logs, metrics
