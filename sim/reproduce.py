"""``wbr reproduce`` and ``wbr compare``: runs on the study engine, then the report."""

from pathlib import Path

from analysis.reproduction_report import write_report
from wbr_dyn.model.robot_source import RobotSource

from . import STARTED
from .experiments import (
    PAPER_TERRAINS,
    Experiment,
    controller_experiments,
    run_experiments,
    sweep_experiments,
)
from .scenario import prepare_run


def _check(experiments: list[Experiment]) -> None:
    """Every run's terrain, controller and parameters, before any run starts."""
    for experiment in experiments:
        prepare_run(
            experiment.terrain, experiment.controller, experiment.overrides, experiment.robot.load()
        )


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
) -> tuple[Path, str]:
    """Experiments 1-3 for every controller (and the sweep); the report in ``out``.

    For a robot other than DIABLO the paper's terrains and speed are scaled to
    its wheels (``wbr_dyn.terrain.scaling``).
    """
    robot = robot or RobotSource()
    selected = terrains or PAPER_TERRAINS
    experiments = controller_experiments(
        overrides, selected, _with_paper_controllers(controllers), robot
    )
    if sweep:
        experiments += sweep_experiments(overrides, selected, robot)
    _check(experiments)
    logs = run_experiments(experiments, workers, show_progress, Path(out) / "logs", scheduler)
    return write_report(logs, robot.load(), out, started=STARTED, logs_saved=True)


def compare(
    terrain: str,
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    show_progress: bool = True,
    controllers: tuple[str, ...] | None = None,
    robot: RobotSource | None = None,
    scheduler: str | None = None,
) -> tuple[Path, str]:
    """Every controller (default: every registered one) on one terrain (a name or a file)."""
    robot = robot or RobotSource()
    experiments = controller_experiments(
        overrides, (terrain,), _with_paper_controllers(controllers), robot
    )
    _check(experiments)
    logs = run_experiments(experiments, workers, show_progress, scheduler=scheduler)
    renamed = {f"{Path(terrain).stem}/{key.rsplit('/', 1)[1]}": log for key, log in logs.items()}
    return write_report(renamed, robot.load(), out, started=STARTED, command="compare")
