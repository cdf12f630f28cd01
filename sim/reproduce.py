"""``wbr reproduce`` and ``wbr compare``: runs on the study engine, then the report.

Each run's task measures its run as it ends; the figures and replays are
tasks on the same executor (one per terrain and figure), so that both
scale with the workers.
"""

import functools
import os
from collections.abc import Callable
from pathlib import Path

from analysis.reproduction.reproduction_figures import Mapper
from analysis.reproduction.reproduction_report import write_report
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.run_log import RunLog

from . import STARTED
from .experiments import (
    PAPER_TERRAINS,
    Experiment,
    controller_experiments,
    run_on,
    sweep_experiments,
)
from .scenario import prepare_run
from .study.executors import Retrying, make_executor, map_tasks


def _check(experiments: list[Experiment]) -> None:
    """Every run's terrain, controller and parameters, before any run starts."""
    for experiment in experiments:
        prepare_run(
            experiment.terrain, experiment.controller, experiment.overrides, experiment.robot.load()
        )


def _report_on_executor(
    experiments: list[Experiment],
    workers: int | None,
    scheduler: str | None,
    show_progress: bool,
    folder: Path | None,
    report: Callable[..., tuple[Path, str]],
) -> tuple[Path, str]:
    """The runs, each measured by its task, then the report.

    ``report(logs, known=, mapper=)`` makes the figures and replays on the same executor.
    """
    count = min(workers or os.cpu_count() or 1, max(len(experiments), 1))
    executor = Retrying(make_executor(scheduler, count))
    try:
        logs, known = run_on(executor, experiments, show_progress, folder, measure=True)
        return report(logs, known=known, mapper=functools.partial(map_tasks, executor))
    finally:
        executor.close()


def _with_paper_controllers(controllers: tuple[str, ...] | None) -> tuple[str, ...] | None:
    """The report measures every controller against the baseline and the admittance."""
    if not controllers:
        return None
    return tuple(dict.fromkeys(("baseline", "admittance", *controllers)))


def reproduce(
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    sweep: bool = True,
    terrains: tuple[str, ...] | None = None,
    show_progress: bool = True,
    controllers: tuple[str, ...] | None = None,
    robot: RobotSource | None = None,
    scheduler: str | None = None,
    research: bool = False,
) -> tuple[Path, str]:
    """Experiments 1-3 for every controller (and the sweep); the report in ``out``.

    For a robot other than DIABLO the paper's terrains and speed are scaled to
    its wheels (``wbr_dyn.terrain.scaling``). ``research``: the research sections
    of the report too (the target design's family, ``make results``).
    """
    robot = robot or RobotSource()
    selected = terrains or PAPER_TERRAINS
    experiments = controller_experiments(
        overrides, selected, _with_paper_controllers(controllers), robot
    )
    if sweep:
        experiments += sweep_experiments(overrides, selected, robot)
    _check(experiments)
    report = functools.partial(
        write_report,
        robot=robot.load(),
        out=out,
        started=STARTED,
        logs_saved=True,
        research=research,
    )
    return _report_on_executor(
        experiments, workers, scheduler, show_progress, Path(out) / "logs", report
    )


def compare(
    terrains: str | tuple[str, ...],
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    show_progress: bool = True,
    controllers: tuple[str, ...] | None = None,
    robot: RobotSource | None = None,
    scheduler: str | None = None,
) -> tuple[Path, str]:
    """Every controller (default.

    Every registered one) on each terrain (names or files), one report; a file's terrain is named by
    its stem, and the causal bound is fitted over all of them.
    """
    robot = robot or RobotSource()
    selected = (terrains,) if isinstance(terrains, str) else tuple(terrains)
    stems = [Path(terrain).stem for terrain in selected]
    if len(set(stems)) < len(stems):
        raise ParameterError(f"terrains must have different names, got {', '.join(stems)}")
    experiments = controller_experiments(
        overrides, selected, _with_paper_controllers(controllers), robot
    )
    _check(experiments)

    def renamed(key: str) -> str:
        terrain, controller = key.rsplit("/", 1)
        return f"{Path(terrain).stem}/{controller}"

    def report(logs: dict[str, RunLog], known: dict, mapper: Mapper) -> tuple[Path, str]:
        return write_report(
            {renamed(key): log for key, log in logs.items()},
            robot.load(),
            out,
            started=STARTED,
            command="compare",
            known={renamed(key): metrics for key, metrics in known.items()},
            mapper=mapper,
        )

    return _report_on_executor(experiments, workers, scheduler, show_progress, None, report)
