"""``wbr reproduce`` and ``wbr compare``: runs in parallel, then the report."""

import time
from pathlib import Path

from analysis.reproduction_report import write_report
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.robot_model import load_robot_model

from .experiments import (
    PAPER_TERRAINS,
    controller_experiments,
    run_experiments,
    sweep_experiments,
)
from .scenario import prepare_run


def reproduce(
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    sweep: bool = True,
    terrains: tuple[str, ...] | None = None,
    show_progress: bool = True,
) -> tuple[Path, str]:
    """Experiments 1-3 for every controller (and the sweep); the report in ``out``."""
    start = time.perf_counter()
    selected = terrains or PAPER_TERRAINS
    for terrain in selected:
        prepare_run(terrain, "admittance", overrides)  # bad input fails before any run
    experiments = controller_experiments(overrides, selected)
    if sweep:
        experiments += sweep_experiments(overrides, selected)
    logs = run_experiments(experiments, workers, show_progress)
    robot = load_robot_model(default_urdf_path())
    return write_report(logs, robot, out, wall_time=time.perf_counter() - start)


def compare(
    terrain: str,
    out: Path,
    overrides: dict[str, object] | None = None,
    workers: int | None = None,
    show_progress: bool = True,
) -> tuple[Path, str]:
    """Every controller on one terrain (a name or a user's file)."""
    start = time.perf_counter()
    prepare_run(terrain, "admittance", overrides)
    experiments = controller_experiments(overrides, (terrain,))
    logs = run_experiments(experiments, workers, show_progress)
    renamed = {f"{Path(terrain).stem}/{key.rsplit('/', 1)[1]}": log for key, log in logs.items()}
    robot = load_robot_model(default_urdf_path())
    return write_report(renamed, robot, out, wall_time=time.perf_counter() - start)
