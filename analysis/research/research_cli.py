"""``wbr research``: the commands of the research questions, apart from the user's.

The do-no-harm rule's front and bound, and the hold's floor (docs/findings.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from ..cli_options import BadInputError, out_option, robot_options, study_argument

if TYPE_CHECKING:
    from wbr_dyn.model.robot_source import RobotSource


@click.group("research")
def research() -> None:
    """The research questions: the do-no-harm rule's front and bound, the hold's floor."""


def _no_logged_runs(folder: Path) -> BadInputError:
    return BadInputError(
        f"{folder} holds no completed baseline run with its log inside the envelope: "
        "run a baseline study with keep_logs = true (studies/robustness_logs.toml)"
    )


@research.command("harm-front")
@study_argument
@robot_options
@out_option(Path("harm_front"), "Folder for front.csv and front.png.", folder=True)
def harm_front_command(study_folder: Path, robot: RobotSource, out: Path) -> None:
    """The do-no-harm rule over the target design's family, from its model.

    STUDY is a baseline study with its logs kept (studies/robustness_logs.toml):
    each design of the family is run as a model on every cell's wheel path.
    """
    from ..output.result_files import write_records
    from ..output.tables import table
    from ..studies.robustness_envelope import BETTER_SHARE
    from .harm_front import FrontPoint, front_figure, harm_front

    points = harm_front(study_folder, robot.load())
    if not any(point.cells for point in points):
        raise _no_logged_runs(study_folder)
    rows = [
        (
            p.label + (" (shipped)" if p.shipped else ""),
            str(p.cells),
            f"{p.harmless:.0%}",
            f"{p.better:.0%}",
            "met" if p.met else "not met",
        )
        for p in points
    ]
    click.echo(table(rows, ("design", "cells", "z within 10%", "v_z 25% better", "rule"), "simple"))
    out.mkdir(parents=True, exist_ok=True)
    click.echo(f"wrote {write_records(out / 'front.csv', points, FrontPoint)}")
    figure = front_figure(points, out / "front.png", (1.0, BETTER_SHARE))
    click.echo(f"wrote {figure}")


@research.command("harm-bound")
@study_argument
@robot_options
@out_option(Path("harm_bound"), "Folder for cells.csv and bound.json.", folder=True)
def harm_bound_command(study_folder: Path, robot: RobotSource, out: Path) -> None:
    """The do-no-harm rule's limit for one causal linear filter of the wheels' path.

    STUDY is a baseline study with its logs kept (studies/robustness_logs.toml).
    With perfect actuation, the filter that keeps z within 10% of the baseline's
    in every envelope cell with the least mean v_z, fitted on the envelope
    itself, and each cell's least v_z under the same condition.
    """
    from ..output.result_files import write_records
    from .harm_bound import HarmCell, harm_bound, harm_systems, write_summary

    systems = harm_systems(study_folder, robot.load())
    if not systems:
        raise _no_logged_runs(study_folder)
    cells, summary = harm_bound(systems)
    click.echo(
        f"{summary.cells} cells; the no-harm filter: z within 10% in "
        f"{summary.filter_harmless:.0%}, v_z 25% better in {summary.filter_better:.0%} "
        f"(rigid legs: {summary.rigid_better:.0%}; a filter per terrain family: "
        f"{summary.scheduled_better:.0%}); cells no such filter makes 25% better: "
        f"{summary.cells_limited}"
    )
    for schedule in summary.held_out:
        click.echo(
            f"held out, by {schedule.key}, z capped at {schedule.cap:.3f}: z within 10% in "
            f"{schedule.harmless:.0%}, v_z 25% better in {schedule.better:.0%} "
            f"of {schedule.cells} cells"
        )
    out.mkdir(parents=True, exist_ok=True)
    click.echo(f"wrote {write_records(out / 'cells.csv', cells, HarmCell)}")
    click.echo(f"wrote {write_summary(out / 'bound.json', summary)}")


@research.command("hold-bound")
@click.argument(
    "logs", metavar="RUN.npz...", nargs=-1, required=True, type=click.Path(path_type=Path)
)
@out_option(Path("hold_bound.csv"), "Where to write the table.")
def hold_bound_command(logs: tuple[Path, ...], out: Path) -> None:
    """The hold's floor.

    The best causal linear estimate of the wheels' world height from the accelerometer, with the
    noise each run's log records and perfect actuation.

    Give the baseline's runs (`wbr reproduce` keeps them in its logs/ folder): each
    run's own world-frame z RMSE stands beside its floor.
    """
    from wbr_dyn.model.robot_source import RobotSource
    from wbr_dyn.run_log import RunLog

    from ..output.result_files import write_records
    from ..output.tables import table
    from .hold_bound import HoldRecord, hold_record

    records = []
    for path in logs:
        if not path.is_file():
            raise BadInputError(f"{path}: no such run log")
        log = RunLog.load(path)
        robot = RobotSource.of_log(log.metadata).load()
        records.append(hold_record(path.stem, log, robot.parameters.wheel_radius))
    rows = [
        (
            r.name,
            f"{1e3 * r.run_rmse:.2f}",
            f"{r.bound_rmse / r.run_rmse:.2f}",
            f"{r.calibrated_rmse / r.run_rmse:.2f}",
        )
        for r in records
    ]
    headers = ("run", "world z RMSE [mm]", "floor / run, bias known", "bias learnt standing")
    click.echo(table(rows, headers, "simple"))
    click.echo(f"wrote {write_records(out, records, HoldRecord)}")
