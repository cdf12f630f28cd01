"""``wbr reproduce`` and ``wbr compare``: runs in parallel, then the report."""

from pathlib import Path

from analysis.reproduction_report import write_report
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.paths import default_urdf_path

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
    robot = load_robot_model(default_urdf_path())
    for experiment in experiments:
        prepare_run(experiment.terrain, experiment.controller, experiment.overrides, robot)


def reproduce(
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    sweep: bool = True,
    terrains: tuple[str, ...] | None = None,
    show_progress: bool = True,
    controllers: tuple[str, ...] | None = None,
) -> tuple[Path, str]:
    """Experiments 1-3 for every controller (and the sweep); the report in ``out``."""
    selected = terrains or PAPER_TERRAINS
    chosen = controllers or None
    if chosen is not None:
        chosen = tuple(dict.fromkeys(("baseline", "admittance", *chosen)))
    experiments = controller_experiments(overrides, selected, chosen)
    if sweep:
        experiments += sweep_experiments(overrides, selected)
    _check(experiments)
    logs = run_experiments(experiments, workers, show_progress)
    robot = load_robot_model(default_urdf_path())
    return write_report(logs, robot, out, started=STARTED)


def compare(
    terrain: str,
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    show_progress: bool = True,
    controllers: tuple[str, ...] | None = None,
) -> tuple[Path, str]:
    """Every controller (default: every registered one) on one terrain (a name or a file)."""
    chosen = controllers or None
    if chosen is not None:
        chosen = tuple(dict.fromkeys(("baseline", "admittance", *chosen)))
    experiments = controller_experiments(overrides, (terrain,), chosen)
    _check(experiments)
    logs = run_experiments(experiments, workers, show_progress)
    renamed = {f"{Path(terrain).stem}/{key.rsplit('/', 1)[1]}": log for key, log in logs.items()}
    robot = load_robot_model(default_urdf_path())
    return write_report(renamed, robot, out, started=STARTED, command="compare")
