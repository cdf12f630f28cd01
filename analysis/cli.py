"""Commands of ``wbr`` that need no simulator."""

import dataclasses
import functools
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.leg_validation import LegValidationTolerances, validate_planar_leg
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.model.static_stance import compare_static_estimates
from wbr_dyn.model.wsdip import WsdipModel
from wbr_dyn.paths import shipped_robots
from wbr_dyn.run_log import RunLog

from .output_paths import check_output
from .replay import ReplayOptions, serve, write_html
from .tables import table
from .validation_report import (
    KINEMATICS_HEADERS,
    STATIC_HEADERS,
    kinematics_rows,
    model_summary,
    passed,
    static_rows,
    validation_document,
)
from .wsdip_plot import plot_transmissibility


class BadInputError(click.ClickException):
    """Bad input: exit status 2 and a one-line message, no traceback."""

    exit_code = 2


def robot_options(function: Callable[..., object]) -> Callable[..., object]:
    """``--robot NAME`` or ``--urdf FILE [--description FILE]``, handed to the command as
    ``robot`` (a :class:`~wbr_dyn.model.robot_source.RobotSource`)."""

    @functools.wraps(function)
    def command(
        *args: object,
        robot_name: str | None,
        urdf_path: Path | None,
        description_path: Path | None,
        **kwargs: object,
    ) -> object:
        if robot_name is not None and urdf_path is not None:
            raise click.UsageError("give --robot or --urdf, not both")
        if robot_name is not None:
            source = RobotSource.shipped(robot_name)
            source = dataclasses.replace(
                source, description=str(description_path) if description_path else None
            )
        else:
            source = RobotSource(
                str(urdf_path) if urdf_path else None,
                str(description_path) if description_path else None,
            )
        return function(*args, robot=source, **kwargs)

    for option in (
        click.option(
            "--description",
            "description_path",
            type=click.Path(path_type=Path, dir_okay=False),
            default=None,
            help="The robot's roles (TOML; default: beside the URDF, else from its tree).",
        ),
        click.option(
            "--urdf",
            "urdf_path",
            type=click.Path(path_type=Path),
            default=None,
            help="A wheeled biped's URDF (default: the DIABLO that ships with wbr-dyn).",
        ),
        click.option(
            "--robot",
            "robot_name",
            default=None,
            help=f"A robot that ships with wbr-dyn: {', '.join(shipped_robots())}.",
        ),
    ):
        command = option(command)
    return command


def out_option(
    default: Path, help_text: str, folder: bool = False
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """An ``--out PATH`` option: a file, or a ``folder`` (an existing file is refused)."""
    kind = click.Path(path_type=Path, file_okay=not folder, dir_okay=folder)
    return click.option(
        "--out",
        type=kind,
        default=default,
        show_default=True,
        help=help_text,
        callback=check_output(folder),
    )


@click.command()
@robot_options
@click.option(
    "--samples",
    type=click.IntRange(min=1),
    default=1000,
    show_default=True,
    help="Random configurations per leg.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    help="Also write every figure checked to this JSON file.",
    callback=check_output(),
)
def validate(robot: RobotSource, samples: int, seed: int, out: Path | None) -> None:
    """Check the 2-DoF planar leg model against the full Pinocchio model.

    Kinematics on random configurations (eqs. 1-4), then the force estimate of
    eqs. 5-9 against the contact force of the full model standing still on
    flat ground. Exits 0 when every error is within tolerance, 1 otherwise,
    2 on bad input.
    """
    model = robot.load()
    tolerances = LegValidationTolerances()
    results = validate_planar_leg(model, samples=samples, seed=seed, tolerances=tolerances)
    stances = compare_static_estimates(model)
    document = validation_document(model, results, tolerances, stances, samples, seed)
    click.echo(model_summary(model))
    click.echo()
    click.echo(f"Kinematics: {samples} random configurations per leg, seed {seed}")
    click.echo(table(kinematics_rows(document), KINEMATICS_HEADERS, "simple"))
    click.echo()
    click.echo(
        "Contact force, left wheel, robot balanced on flat ground (full model: Pinocchio).\n"
        "The planar leg sees the contact force minus the wheel's weight ('through leg');\n"
        "k1 = k2 take the analytic wheel coupling, 'k=0' leaves it out. The paper's legs\n"
        "are massless: the estimate misses their links' weight (the tolerance); with that\n"
        "weight subtracted (the estimator's leg_weight) it is the statics exactly."
    )
    click.echo(table(static_rows(document), STATIC_HEADERS, "simple"))
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    ok = passed(document)
    click.echo()
    click.echo("all checks passed" if ok else "some checks FAILED")
    if not ok:
        raise SystemExit(1)


@click.command()
@robot_options
@out_option(Path("wsdip_response.png"), "Where to write the Bode magnitude plot (PNG).")
def wsdip(robot: RobotSource, out: Path) -> None:
    """The W-SDIP model's terrain-to-head response for the default gains.

    Baseline (height controller alone), the paper's admittance with eq. (9)'s
    m = the head link's mass, and with m = the mass the legs carry (where
    Newton's law makes F_z vanish). Prints each model's modes and writes a
    Bode magnitude plot.
    """
    model = robot.load()
    carried = model.parameters.supported_mass
    defaults = HeadStabilizerParameters.for_robot(model)
    newton = dataclasses.replace(defaults.estimator, mass=carried)
    models = {
        "baseline": WsdipModel.for_stabilizer(
            dataclasses.replace(defaults, admittance_enabled=False), carried
        ),
        f"admittance, m = {defaults.estimator.mass:.2f} kg (head link)": WsdipModel.for_stabilizer(
            defaults, carried
        ),
        f"admittance, m = {carried:.2f} kg (carried mass)": WsdipModel.for_stabilizer(
            dataclasses.replace(defaults, estimator=newton), carried
        ),
    }
    probe = np.array([0.5, 1.0, 2.0, 5.0, 10.0])
    rows = []
    for label, model in models.items():
        modes = ", ".join(f"{w / (2 * np.pi):.2f} Hz / {z:.2f}" for w, z in model.modes())
        gains = np.abs(model.frequency_response(probe))
        rows.append((label, modes, *(f"{g:.3f}" for g in gains)))
    headers = ("model", "modes (f_n / zeta)", *(f"|H| {f:g} Hz" for f in probe))
    click.echo(f"per leg: carried mass {carried / 2:.3f} kg")
    click.echo(table(rows, headers, "simple"))
    click.echo(f"wrote {plot_transmissibility(models, out)}")


@click.command()
@click.argument("log_path", metavar="RUN.npz", type=click.Path(path_type=Path))
@click.option(
    "--html",
    "html_path",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    callback=check_output(),
    help="Write a self-contained offline HTML animation instead of serving it.",
)
@click.option(
    "--compare",
    "compare_path",
    type=click.Path(path_type=Path),
    default=None,
    help="A second run drawn beside the first, tinted.",
)
@click.option("--speed", type=float, default=1.0, show_default=True, help="Playback speed.")
@click.option("--follow", is_flag=True, help="The camera follows the robot.")
@click.option("--start", type=float, default=0.0, show_default=True, help="[s] of the run.")
@click.option("--end", type=float, default=None, help="[s] of the run (default: its end).")
@click.option("--serve-for", type=float, default=None, hidden=True, help="Stop serving after S s.")
@robot_options
def replay(
    robot: RobotSource,
    log_path: Path,
    html_path: Path | None,
    compare_path: Path | None,
    speed: float,
    follow: bool,
    start: float,
    end: float | None,
    serve_for: float | None,
) -> None:
    """Replay a run in meshcat: a viewer on loopback, or an offline HTML file.

    The robot is the log's own, unless --robot or --urdf names another copy of it
    (a log recorded where its URDF lived elsewhere).
    """
    logs = {str(log_path): RunLog.load(log_path)}
    if compare_path is not None:
        logs[str(compare_path)] = RunLog.load(compare_path)
    options = ReplayOptions(
        speed=speed, start=start, end=end if end is not None else float("inf"), follow=follow
    )
    source = robot if robot != RobotSource() else RobotSource.of_log(logs[str(log_path)].metadata)
    model = source.load()
    joints = len(model.joint_names())
    for name, log in logs.items():
        width = log["joint_positions"].shape[1] if "joint_positions" in log.channels else joints
        if width != joints:
            raise ParameterError(
                f"{name} logs {width} joints; the robot {model.name!r} ({model.urdf_path}) "
                f"has {joints}: replay it with the robot it was run with"
            )
    if html_path is not None:
        click.echo(f"wrote {write_html(model, logs, html_path, options)}")
    else:
        serve(model, logs, options, announce=click.echo, duration=serve_for)


@click.command("closed-chain")
@click.argument(
    "log_paths", metavar="RUN.npz...", nargs=-1, required=True, type=click.Path(path_type=Path)
)
@out_option(Path("closed_chain.json"), "Where to write the comparison (JSON).")
def closed_chain(log_paths: tuple[Path, ...], out: Path) -> None:
    """The serial URDF's joint torques against DIABLO's parallelogram legs, along runs."""
    from .closed_chain_comparison import compare_run, write_comparisons

    comparisons = []
    for path in log_paths:
        log = RunLog.load(path)
        robot = RobotSource.of_log(log.metadata).load()
        comparisons += compare_run(path.stem, log, robot)
    rows = [
        (
            c.run,
            c.joint,
            f"{c.difference_rms:.3f}",
            f"{c.difference_max:.3f}",
            f"{c.applied_rms:.3f}",
            f"{100 * c.relative:.1f}%",
        )
        for c in comparisons
    ]
    headers = ("run", "joint", "difference RMS [N m]", "max [N m]", "applied RMS [N m]", "share")
    click.echo(table(rows, headers, "simple"))
    click.echo(f"wrote {write_comparisons(comparisons, out)}")


# A baseline study with its logs kept (studies/robustness_logs.toml), for harm-front/-bound.
study_argument = click.argument(
    "study_folder", metavar="STUDY", type=click.Path(path_type=Path, file_okay=False, exists=True)
)


def _no_logged_runs(folder: Path) -> BadInputError:
    return BadInputError(
        f"{folder} holds no completed baseline run with its log inside the envelope: "
        "run a baseline study with keep_logs = true (studies/robustness_logs.toml)"
    )


@click.command("harm-front")
@study_argument
@robot_options
@out_option(Path("harm_front"), "Folder for front.csv and front.png.", folder=True)
def harm_front_command(study_folder: Path, robot: RobotSource, out: Path) -> None:
    """The do-no-harm rule over the target design's family, from its model.

    STUDY is a baseline study with its logs kept (studies/robustness_logs.toml):
    each design of the family is run as a model on every cell's wheel path.
    """
    from .harm_front import FrontPoint, front_figure, harm_front
    from .result_files import write_records
    from .robustness_envelope import BETTER_SHARE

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


@click.command("harm-bound")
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
    from .harm_bound import HarmCell, harm_bound, harm_systems, write_summary
    from .result_files import write_records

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


@click.command("hold-bound")
@click.argument(
    "logs", metavar="RUN.npz...", nargs=-1, required=True, type=click.Path(path_type=Path)
)
@out_option(Path("hold_bound.csv"), "Where to write the table.")
def hold_bound_command(logs: tuple[Path, ...], out: Path) -> None:
    """The hold's floor: the best causal linear estimate of the wheels' world height from
    the accelerometer, with the noise each run's log records and perfect actuation.

    Give the baseline's runs (`wbr reproduce` keeps them in its logs/ folder): each
    run's own world-frame z RMSE stands beside its floor.
    """
    from .hold_bound import HoldRecord, hold_record
    from .result_files import write_records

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
