"""Commands of ``wbr`` that need no simulator: the model's checks and the replay.

Each imports what it runs inside its body (``cli_options``), so that ``--help``
is quick.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import click

from .cli_options import out_option, robot_options
from .output.output_paths import check_output

if TYPE_CHECKING:
    from wbr_dyn.model.robot_source import RobotSource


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
    from wbr_dyn.model.leg_validation import LegValidationTolerances, validate_planar_leg
    from wbr_dyn.model.static_stance import compare_static_estimates

    from .model_checks.validation_report import (
        KINEMATICS_HEADERS,
        STATIC_HEADERS,
        kinematics_rows,
        model_summary,
        passed,
        static_rows,
        validation_document,
    )
    from .output.tables import table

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
    import dataclasses

    import numpy as np

    from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
    from wbr_dyn.model.wsdip import WsdipModel

    from .model_checks.wsdip_plot import plot_transmissibility
    from .output.tables import table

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
    from wbr_dyn.exceptions import ParameterError
    from wbr_dyn.model.robot_source import RobotSource
    from wbr_dyn.run_log import RunLog

    from .replay.replay import ReplayOptions, serve, write_html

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
    from wbr_dyn.model.robot_source import RobotSource
    from wbr_dyn.run_log import RunLog

    from .model_checks.closed_chain_comparison import compare_run, write_comparisons
    from .output.tables import table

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
