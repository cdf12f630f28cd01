"""The ``wbr`` command line: one group, its commands in sections, bad input in one line.

Only click and light modules are imported at the top, and each command imports
what it runs inside its body, so that ``wbr --help`` and ``wbr run --help``
answer at once (``benchmarks/``). The options the commands share are
:mod:`analysis.cli_options`'.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import click
from typing_extensions import override

from analysis.cli import closed_chain, replay, validate, wsdip
from analysis.cli_options import (
    BadInputError,
    config_option,
    controllers_option,
    out_option,
    parameter_overrides,
    robot_options,
    scheduler_option,
    set_option,
    workers_option,
)
from analysis.logs.estimate_command import estimate_command
from analysis.logs.import_command import import_command
from analysis.output.output_paths import check_output
from analysis.research.research_cli import research
from wbr_dyn.exceptions import WbrDynError

from .interrupts import INTERRUPTED, deferred_interrupt
from .study.command import study_command
from .world_parameters import SIMULATORS

if TYPE_CHECKING:
    from wbr_dyn.model.obstacle_limits import ObstacleLimits
    from wbr_dyn.model.robot_model import RobotModel
    from wbr_dyn.model.robot_source import RobotSource
    from wbr_dyn.terrain.kinds import Terrain

# The sections of ``wbr --help``, each command in one (a test holds every command to it).
SECTIONS = {
    "Run and study": (
        "run",
        "compare",
        "reproduce",
        "study",
        "mobility",
        "faults",
        "replay",
        "controllers",
    ),
    "Model and tuning": (
        "validate",
        "tune-k",
        "limits",
        "wsdip",
        "transmissibility",
        "closed-chain",
        "engines",
    ),
    "Real robots": ("import", "estimate"),
    "Research": ("research",),
}


class WbrGroup(click.Group):
    """A click group that turns library errors on bad input into exit status 2."""

    @override
    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except WbrDynError as exc:
            raise BadInputError(str(exc)) from None
        except OSError as exc:  # a path the system refuses: say which, and why
            where = f": {exc.filename}" if exc.filename else ""
            raise BadInputError(f"{exc.strerror or exc}{where}") from None
        except click.UsageError as exc:  # a bad option of a command: one line, no usage text
            name = exc.ctx.command_path if exc.ctx is not None else ctx.command_path
            raise BadInputError(f"{name}: {exc.format_message()}") from None

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The commands by :data:`SECTIONS`, each with its one-line help."""
        column = max(len(name) for name in self.commands)
        width = formatter.width - 6 - column
        for title, names in SECTIONS.items():
            rows = [
                (name.ljust(column), self.commands[name].get_short_help_str(width))
                for name in names
            ]
            with formatter.section(title):
                formatter.write_dl(rows)


@click.group(cls=WbrGroup)
@click.version_option(package_name="wbr-dyn")
@click.option(
    "--plugin",
    "plugins",
    multiple=True,
    envvar="WBR_PLUGINS",
    metavar="FILE.py|MODULE",
    help="Import a Python file or module that registers controllers (repeatable; "
    "also from $WBR_PLUGINS, separated by spaces).",
)
def main(plugins: tuple[str, ...]) -> None:
    """wbr-dyn: head stabilization for wheeled bipedal robots."""
    if plugins:
        from wbr_dyn.control.registry import load_plugin

        for plugin in plugins:
            load_plugin(plugin)


main.add_command(validate)
main.add_command(wsdip)
main.add_command(replay)
main.add_command(closed_chain)
main.add_command(research)
main.add_command(study_command)
main.add_command(import_command)
main.add_command(estimate_command)


def _has_display() -> bool:
    """A graphical session to open a window in (X11 or Wayland)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _controllers(text: str | None) -> tuple[str, ...] | None:
    """Comma-separated controller names, each checked against the registry."""
    from wbr_dyn.control.registry import controller_names, controller_spec

    if text is None:
        return None
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    if not names:
        raise BadInputError(
            f"no controller named in {text!r}; allowed: {', '.join(controller_names())}"
        )
    for name in names:
        controller_spec(name)  # an unknown name: a ParameterError listing the allowed ones
    return names


_SIMULATOR = click.option(
    "--simulator",
    type=click.Choice(SIMULATORS),
    default=None,
    help="The physics engine (default: world.simulator's, pybullet).",
)


def _engine(overrides: dict[str, object], simulator: str | None) -> dict[str, object]:
    """``overrides`` with ``world.simulator`` set when --simulator was given."""
    return overrides if simulator is None else {**overrides, "world.simulator": simulator}


@main.command("controllers")
def controllers_command() -> None:
    """List the registered controllers (shipped, installed and plugins)."""
    from analysis.output.tables import table
    from wbr_dyn.control.registry import controller_names, controller_spec

    rows = [(name, controller_spec(name).description) for name in controller_names()]
    click.echo(table(rows, ("controller", "what it is"), "simple"))


@main.command("run")
@click.option(
    "--terrain",
    default="flat",
    show_default=True,
    help="flat, slope, rugged, sine, step, ledge, or a .toml / .csv terrain file.",
)
@click.option(
    "--controller",
    default="baseline",
    show_default=True,
    help="A registered controller (`wbr controllers` lists them).",
)
@click.option("--speed", type=float, default=None, help="Forward speed [m/s] (default 0.5).")
@click.option(
    "--duration",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    help="[s] > 0; default: until past the terrain.",
)
@click.option("--seed", type=int, default=None, help="Sensor-noise seed, >= 0 (default 0).")
@out_option(Path("run.npz"), "Where to save the run log (.npz).")
@config_option
@set_option
@click.option(
    "--scenario",
    "scenario_name",
    default=None,
    help="A fault scenario (wbr faults lists them); sets the terrain and its overrides.",
)
@click.option(
    "--gui", is_flag=True, help="Open PyBullet's window (needs a display; PyBullet only)."
)
@_SIMULATOR
@robot_options
def run_command(
    robot: RobotSource,
    simulator: str | None,
    terrain: str,
    controller: str,
    speed: float | None,
    duration: float | None,
    seed: int | None,
    out: Path,
    config_path: Path | None,
    assignments: tuple[str, ...],
    scenario_name: str | None,
    gui: bool,
) -> None:
    """Run one closed-loop scenario and save its log."""
    if out.suffix != ".npz":
        raise BadInputError(f"--out must name a .npz file (a run log), got {str(out)!r}")
    if gui and sys.platform.startswith("linux") and not _has_display():
        raise BadInputError(
            "--gui needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set: run "
            "without --gui and watch the log with `wbr replay`"
        )
    from tqdm import tqdm

    from analysis.measure.run_summary import summarize

    from .scenario import prepare_run

    overrides: dict[str, object] = {}
    chosen: Terrain | str | Path = terrain
    model = robot.load()
    if scenario_name is not None:
        from .fault_scenarios import scenario

        entry = scenario(scenario_name, model)
        overrides.update(entry.overrides)
        chosen = entry.terrain
    overrides.update(_engine(parameter_overrides(config_path, assignments), simulator))
    for name, value in (("speed", speed), ("duration", duration), ("seed", seed)):
        if value is not None:
            overrides[f"scenario.{name}"] = value
    model, resolved, params = prepare_run(chosen, controller, overrides, model)
    from .runner import check_run, run

    check_run(model, resolved, params, controller)  # before the engine starts
    with tqdm(
        total=100,
        unit="%",
        desc=f"{controller} on {scenario_name or terrain}",
        leave=False,
        delay=1.0,  # nothing on screen before the first second: errors stay one line
        disable=None,  # and none where stderr is not a terminal (a log, a pipe)
    ) as bar:

        def progress(done: int, total: int) -> None:
            bar.n = int(100 * done / max(total, 1))
            bar.refresh()

        log = run(resolved, controller, overrides, robot=model, progress=progress, gui=gui)
    try:
        with deferred_interrupt():  # a log being saved is finished first
            path = log.save(out)
    except KeyboardInterrupt:
        click.echo(
            f"wbr run: interrupted (Ctrl-C) while saving; the log was finished: {out}", err=True
        )
        raise SystemExit(INTERRUPTED) from None
    summary = summarize(log)
    click.echo(f"status: {summary.status} after {summary.duration:.2f} s")
    click.echo(f"distance: {summary.distance:.2f} m")
    click.echo(f"head height MAE (world, settled start): {summary.head_height_mae * 1000:.1f} mm")
    click.echo(f"max |pitch|: {summary.max_pitch:.3f} rad")
    click.echo(f"log: {path}")
    if log.status == "interrupted":
        raise SystemExit(INTERRUPTED)  # after the part that ran is saved


@main.command("reproduce")
@out_option(Path("results"), "Report folder.", folder=True)
@click.option(
    "--sweep/--no-sweep", default=True, show_default=True, help="Also sweep m and k1, k2."
)
@click.option(
    "--research",
    is_flag=True,
    help="Also the research sections: the target design's family against the causal "
    "bound (make results asks for them).",
)
@controllers_option
@workers_option
@scheduler_option
@config_option
@set_option
@_SIMULATOR
@robot_options
def reproduce_command(
    robot: RobotSource,
    simulator: str | None,
    scheduler: str | None,
    out: Path,
    sweep: bool,
    research: bool,
    controller_list: str | None,
    workers: int | None,
    config_path: Path | None,
    assignments: tuple[str, ...],
) -> None:
    """Experiments 1-3 (slope, rugged, sine at 0.5 m/s) for every controller, the report."""
    from .reproduce import reproduce

    report, console = reproduce(
        out,
        _engine(parameter_overrides(config_path, assignments), simulator),
        workers,
        sweep,
        controllers=_controllers(controller_list),
        robot=robot,
        scheduler=scheduler,
        research=research,
    )
    click.echo(console)
    click.echo(f"report: {report}")


@main.command("compare")
@click.option(
    "--terrain",
    "terrains",
    required=True,
    multiple=True,
    help="slope, rugged, sine, step, flat, or a terrain file (repeatable: one report, the "
    "causal bound fitted over all of them).",
)
@click.option("--speed", type=float, default=None, help="Forward speed [m/s] (default 0.5).")
@out_option(Path("results/compare"), "Report folder.", folder=True)
@controllers_option
@workers_option
@scheduler_option
@config_option
@set_option
@_SIMULATOR
@robot_options
def compare_command(
    robot: RobotSource,
    simulator: str | None,
    scheduler: str | None,
    terrains: tuple[str, ...],
    speed: float | None,
    out: Path,
    controller_list: str | None,
    workers: int | None,
    config_path: Path | None,
    assignments: tuple[str, ...],
) -> None:
    """Every controller on each terrain, with one report."""
    from .reproduce import compare

    overrides = _engine(parameter_overrides(config_path, assignments), simulator)
    if speed is not None:
        overrides["scenario.speed"] = speed
    report, console = compare(
        terrains,
        out,
        overrides,
        workers,
        controllers=_controllers(controller_list),
        robot=robot,
        scheduler=scheduler,
    )
    click.echo(console)
    click.echo(f"report: {report}")


@main.command("tune-k", short_help="Fit k1, k2 of eq. (6) on run logs.")
@click.argument("logs", nargs=-1, type=click.Path(path_type=Path))
@click.option(
    "--truth",
    type=click.Choice(("pinocchio", "simulator")),
    default="pinocchio",
    show_default=True,
    help="Full rigid-body dynamics, or the logs' engine's contact force (both through the leg).",
)
@click.option(
    "--ridge",
    type=click.FloatRange(min=0.0),
    default=0.0,
    show_default=True,
    help="Pull toward (1, 1).",
)
@click.option(
    "--leg-weight/--massless-legs",
    default=False,
    show_default=True,
    help="Fit the estimator that subtracts the leg links' weight, or the paper's.",
)
@out_option(Path("k_gains.toml"), "Where to write the fitted gains (a --config file).")
@click.option(
    "--report",
    type=click.Path(path_type=Path, file_okay=False),
    default=Path("results/k_tuning"),
    callback=check_output(folder=True),
    show_default=True,
    help="Folder for the figures and the fit's summary (k_fit.json).",
)
@workers_option
@scheduler_option
@_SIMULATOR
@config_option
@set_option
@robot_options
def tune_k_command(
    robot: RobotSource,
    simulator: str | None,
    scheduler: str | None,
    logs: tuple[Path, ...],
    truth: str,
    ridge: float,
    leg_weight: bool,
    out: Path,
    report: Path,
    workers: int | None,
    config_path: Path | None,
    assignments: tuple[str, ...],
) -> None:
    """Fit k1, k2 of eq. (6) on run logs (default: record the paper's terrains at two speeds).

    Given logs, the robot is the one they were run with.
    """
    from wbr_dyn.run_log import RunLog

    from .tune_k import record_runs, tune_k

    if logs and (config_path or assignments or simulator):
        raise BadInputError(
            "--config, --set and --simulator set the runs tune-k records; the LOGS given "
            "were run already (give either)"
        )
    if logs:
        runs = {str(path): RunLog.load(path) for path in logs}
    else:
        runs = record_runs(
            workers,
            robot=robot,
            overrides=_engine(parameter_overrides(config_path, assignments), simulator),
            scheduler=scheduler,
        )
    _, text = tune_k(runs, truth, out, report, ridge, leg_weight=leg_weight)
    click.echo(text)


def _floats(text: str, option: str) -> tuple[float, ...]:
    """The positive finite numbers of ``option``'s comma-separated ``text``."""
    try:
        values = tuple(float(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise BadInputError(
            f"{option}: expected numbers separated by commas, got {text!r}"
        ) from None
    if not values or any(not 0.0 < value < math.inf for value in values):
        raise BadInputError(f"{option}: expected finite positive numbers, got {text!r}")
    return values


@main.command("transmissibility")
@controllers_option
@click.option("--frequencies", default="0.5,1,2,3,5", show_default=True, help="[Hz]")
@click.option(
    "--speed", type=float, default=None, help="[m/s] (default: 0.5, scaled to the robot's wheels)."
)
@click.option(
    "--amplitude",
    type=float,
    default=None,
    help="Peak to peak [m] (default: 0.02, scaled to the robot's wheels); capped so the "
    "peak slope stays below 0.2.",
)
@out_option(Path("results/transmissibility"), "Folder for the plot and the table.", folder=True)
@workers_option
@scheduler_option
@_SIMULATOR
@config_option
@set_option
@robot_options
def transmissibility_command(
    robot: RobotSource,
    simulator: str | None,
    scheduler: str | None,
    controller_list: str | None,
    frequencies: str,
    speed: float | None,
    amplitude: float | None,
    out: Path,
    workers: int | None,
    config_path: Path | None,
    assignments: tuple[str, ...],
) -> None:
    """Head/terrain amplitude per frequency for each controller, over the models' prediction."""
    from wbr_dyn.control.registry import controller_names
    from wbr_dyn.terrain.scaling import scale_for, scaled_speed

    from .scenario import prepare_run
    from .transmissibility import transmissibility

    model = robot.load()
    scale = scale_for(model.parameters.wheel_radius)
    speed = scaled_speed(0.5, scale) if speed is None else speed
    amplitude = 0.02 * scale if amplitude is None else amplitude
    names = _controllers(controller_list) or controller_names()
    overrides = _engine(parameter_overrides(config_path, assignments), simulator)
    for name in names:  # bad names and values: before any run
        prepare_run("flat", name, {**overrides, "scenario.speed": speed}, model)
    if not amplitude > 0.0:
        raise BadInputError(f"amplitude must be > 0 m, got {amplitude!r}")
    figure, text = transmissibility(
        names,
        _floats(frequencies, "--frequencies"),
        speed,
        amplitude,
        out,
        workers,
        robot_source=robot,
        overrides=overrides,
        scheduler=scheduler,
    )
    click.echo(text)
    click.echo(f"plot: {figure}")


def _obstacle_limits(model: RobotModel, overrides: dict[str, object]) -> ObstacleLimits:
    """The robot's obstacle limits with a baseline run's parameters and ``overrides``.

    They set world.friction, the actuators and the balance push's lean.
    """
    from wbr_dyn.model.obstacle_limits import obstacle_limits

    from .scenario import prepare_run

    _, _, params = prepare_run("flat", "baseline", overrides, model)
    return obstacle_limits(
        model,
        params.actuators,
        params.world.friction,
        params.controller.balance.push.max_lean,
        params.scenario.leg_length,
    )


@main.command("limits")
@config_option
@set_option
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    help="Also write every figure to this JSON file.",
    callback=check_output(),
)
@robot_options
def limits_command(
    robot: RobotSource, config_path: Path | None, assignments: tuple[str, ...], out: Path | None
) -> None:
    """The curbs and ramps the robot can climb, from its model alone.

    Quasi-static, both wheels: friction (world.friction), the wheel motors'
    continuous torque (actuators.*) and the lean the balance's push allows
    (controller.balance.push.max_lean); then the momentum bound per speed, and the
    fastest blind impact with a curb the wheels do not climb that the robot survives.
    """
    import json

    from analysis.model_checks.obstacle_report import (
        LIMIT_HEADERS,
        MOMENTUM_HEADERS,
        limit_rows,
        limits_record,
        momentum_rows,
    )
    from analysis.output.result_files import write_atomically
    from analysis.output.tables import table

    model = robot.load()
    limits = _obstacle_limits(model, parameter_overrides(config_path, assignments))
    click.echo(f"{model.name}: friction {limits.friction:g}, wheels {limits.wheel_torque:g} N m")
    click.echo(table(limit_rows(limits), LIMIT_HEADERS, "simple"))
    click.echo()
    click.echo(table(momentum_rows(limits), MOMENTUM_HEADERS, "simple"))
    click.echo(
        "a curb that stops the wheels dead is survived standing up to "
        f"{limits.impact_stop_speed():.2f} m/s (the wheels' torque stops the body's pitch)"
    )
    if out is not None:
        record = {"robot": model.name, **limits_record(limits)}
        path = write_atomically(out, lambda stream: json.dump(record, stream, indent=2))
        click.echo(f"results: {path}")


@main.command("mobility")
@click.argument("study", type=click.Path(path_type=Path, file_okay=False))
@config_option
@set_option
@out_option(Path("results/mobility"), "Folder for cells.csv, limits.json and map.png.", True)
@robot_options
def mobility_command(
    robot: RobotSource,
    study: Path,
    config_path: Path | None,
    assignments: tuple[str, ...],
    out: Path,
) -> None:
    """A mobility study's runs against the robot's obstacle limits: the map and its targets.

    STUDY is the folder `wbr study studies/mobility.toml` wrote. The limits are
    `wbr limits`' for the study's robot (or the one given) and these parameters.
    """
    import json

    from analysis.model_checks.obstacle_report import limits_record
    from analysis.output.result_files import write_atomically
    from analysis.output.tables import table
    from analysis.studies.mobility_map import (
        STATUS_HEADERS,
        map_figure,
        mobility_cells,
        mobility_verdict,
        status_rows,
        write_cells,
    )
    from analysis.studies.study_report import load_study_files
    from wbr_dyn.model.robot_source import RobotSource

    from .study.study_file import recorded_robot

    if not (study / "study.json").is_file():
        raise BadInputError(f"{study} is not a study's folder (no study.json): run `wbr study`")
    meta, _, rows = load_study_files(study)
    if robot == RobotSource():  # none given: the study's own
        recorded = recorded_robot(str(meta.get("study_text", "")))
        if recorded is None:
            raise BadInputError(
                f"{study}'s study file names its robot by a URDF path: give it with --urdf"
            )
        robot = recorded
    model = robot.load()
    limits = _obstacle_limits(model, parameter_overrides(config_path, assignments))
    cells = mobility_cells(rows, limits)
    if not cells:
        raise BadInputError(f"{study} holds no curb, pothole or ramp runs")
    out.mkdir(parents=True, exist_ok=True)
    write_cells(out / "cells.csv", cells)
    record = {"robot": model.name, "study": meta["name"], **limits_record(limits)}
    write_atomically(out / "limits.json", lambda stream: json.dump(record, stream, indent=2))
    figure = map_figure(cells, limits, out / "map.png", f"{meta['name']} ({model.name})")
    click.echo(table(status_rows(cells), STATUS_HEADERS, "simple"))
    click.echo()
    click.echo(mobility_verdict(cells, limits.impact_stop_speed()))
    click.echo(f"map: {figure}")


@main.command("engines")
@out_option(Path("results/engines"), "Folder for engines.json and the figure.", folder=True)
@workers_option
def engines_command(out: Path, workers: int | None) -> None:
    """PyBullet and MuJoCo against Pinocchio's static stance and each other (drop, stop)."""
    from .engine_check import engine_check

    path, text = engine_check(out, workers)
    click.echo(text)
    click.echo(f"results: {path}")


@main.command("faults")
@click.option(
    "--controller",
    default="admittance",
    show_default=True,
    help="A registered controller (`wbr controllers` lists them).",
)
@out_option(Path("results/faults"), "Report folder.", folder=True)
@workers_option
@scheduler_option
@_SIMULATOR
@config_option
@set_option
@robot_options
def faults_command(
    robot: RobotSource,
    simulator: str | None,
    scheduler: str | None,
    controller: str,
    out: Path,
    workers: int | None,
    config_path: Path | None,
    assignments: tuple[str, ...],
) -> None:
    """Run the fault catalogue with both contact detectors; survival and detection."""
    from wbr_dyn.control.registry import controller_spec

    from .faults import faults
    from .scenario import prepare_run

    controller_spec(controller)
    overrides = _engine(parameter_overrides(config_path, assignments), simulator)
    prepare_run("flat", controller, overrides, robot.load())  # bad names: before any run
    report, table_text = faults(
        controller,
        out,
        workers,
        robot=robot,
        overrides=overrides,
        scheduler=scheduler,
    )
    click.echo(table_text)
    click.echo(f"report: {report}")
