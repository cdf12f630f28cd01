"""``wbr tune-k``: fit k1, k2 on recorded runs, or on runs it records itself."""

from pathlib import Path
from typing import cast

from analysis.model_checks.full_model_comparison import force_signals
from analysis.model_checks.k_fit_results import (
    PAIR_HEADERS,
    RUN_HEADERS,
    k_document,
    k_sentence,
    pair_rows,
    run_rows,
    write_document,
)
from analysis.model_checks.k_tuning import KFit, fit_k, plot_landscape, plot_signals, write_gains
from analysis.output.tables import table
from wbr_dyn.estimation.contact_force_estimator import analytic_wheel_coupling
from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.scaling import scale_for, scaled_speed

from .experiments import PAPER_TERRAINS, Experiment, run_experiments

SPEEDS = (0.3, 0.5)  # [m/s] of the runs tune-k records itself


def record_runs(
    workers: int | None = None,
    show_progress: bool = True,
    robot: RobotSource | None = None,
    overrides: dict[str, object] | None = None,
    scheduler: str | None = None,
) -> dict[str, RunLog]:
    """The baseline on the paper's terrains at two speeds, ``overrides`` on every run.

    The speeds are scaled to the robot's wheels.
    """
    robot = robot or RobotSource()
    scale = scale_for(robot.load().parameters.wheel_radius)
    experiments = [
        Experiment(
            terrain,
            "baseline",
            {**(overrides or {}), "scenario.speed": scaled_speed(speed, scale)},
            f"v={speed:g}",
            robot,
        )
        for terrain in PAPER_TERRAINS
        for speed in SPEEDS
    ]
    return run_experiments(experiments, workers, show_progress, scheduler=scheduler)


def tune_k(
    logs: dict[str, RunLog],
    truth: str,
    gains_path: Path,
    report: Path,
    ridge: float = 0.0,
    stride: int = 2,
    leg_weight: bool = False,
) -> tuple[KFit, str]:
    """Fit, write the gains file and the figures; returns the fit and the console text.

    The robot is the one the logs were run with (they must agree); ``leg_weight``:
    fit the estimator that subtracts the leg links' weight.
    """
    robots = {RobotSource.of_log(log.metadata) for log in logs.values()}
    if len(robots) != 1:
        raise RunLogError(f"the logs come from different robots: {sorted(map(str, robots))}")
    robot = robots.pop().load()
    signals = {
        name: force_signals(
            log, robot, terrain_from_record(cast(dict, log.metadata["terrain"])), stride, leg_weight
        )
        for name, log in logs.items()
    }
    fit = fit_k(signals, truth, ridge, leg_weight=leg_weight)
    document = k_document(fit, signals, analytic_wheel_coupling(robot), robot.parameters.weight)
    report.mkdir(parents=True, exist_ok=True)
    write_document(document, report / "k_fit.json")
    write_gains(fit, gains_path)
    plot_landscape(signals, fit, report / "k_landscape.png")
    plot_signals(next(iter(signals.values())), fit, report / "k_signals.png", next(iter(signals)))
    text = "\n".join(
        [
            k_sentence(document),
            "",
            f"F_z RMSE through the leg against the {truth} truth, and estimate + wheel "
            f"weight against the simulator's low-passed contact force "
            f"(weight {document['weight']:.1f} N):",
            table(run_rows(document), RUN_HEADERS, "simple"),
            "",
            "Each pair, fitted k, both wheels pooled. Down the rows the truth moves from "
            "the simulator's raw contact force (its step-to-step noise) to the low-passed one, "
            "to the force through the leg (minus the wheel's weight and inertia): the "
            "RMSE left is what the massless-leg model itself misses.",
            table(pair_rows(document), PAIR_HEADERS, "simple"),
            "",
            f"gains: {gains_path}",
            f"fit: {report / 'k_fit.json'}",
            f"figures: {report / 'k_landscape.png'}, {report / 'k_signals.png'}",
        ]
    )
    return fit, text
