"""``wbr tune-k``: fit k1, k2 on recorded runs, or on runs it records itself."""

from pathlib import Path

from analysis.full_model_comparison import compare, force_signals
from analysis.k_tuning import (
    KFit,
    contact_rmse,
    fit_k,
    plot_landscape,
    plot_signals,
    rmse,
    write_gains,
)
from analysis.tables import table
from wbr_dyn.estimation.contact_force_estimator import analytic_wheel_coupling
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record

from .experiments import PAPER_TERRAINS, Experiment, run_experiments

SPEEDS = (0.3, 0.5)  # [m/s] of the runs tune-k records itself


def record_runs(workers: int | None = None, show_progress: bool = True) -> dict[str, RunLog]:
    """The baseline on the paper's terrains at two speeds."""
    experiments = [
        Experiment(terrain, "baseline", {"scenario.speed": speed}, f"v={speed:g}")
        for terrain in PAPER_TERRAINS
        for speed in SPEEDS
    ]
    return run_experiments(experiments, workers, show_progress)


def tune_k(
    logs: dict[str, RunLog],
    truth: str,
    gains_path: Path,
    report: Path,
    ridge: float = 0.0,
    stride: int = 2,
) -> tuple[KFit, str]:
    """Fit, write the gains file and the figures; returns the fit and the console text."""
    robot = load_robot_model(default_urdf_path())
    signals = {
        name: force_signals(log, robot, terrain_from_record(log.metadata["terrain"]), stride)
        for name, log in logs.items()
    }
    fit = fit_k(signals, truth, ridge)
    analytic = analytic_wheel_coupling(robot)
    weight = robot.parameters.weight
    rows = []
    for name, run_signals in signals.items():
        before = rmse(run_signals, truth, 0.0, 0.0)
        after = rmse(run_signals, truth, *fit.k)
        at_analytic = rmse(run_signals, truth, *analytic)
        contact_before = contact_rmse(run_signals, 0.0, 0.0)
        contact_after = contact_rmse(run_signals, *fit.k)
        held_out = fit.cross_validated.get(name, (float("nan"),) * 3)[2]
        rows.append(
            (
                name,
                f"{before:.2f} ({100 * before / weight:.1f}%)",
                f"{after:.2f} ({100 * after / weight:.1f}%)",
                f"{held_out:.2f}",
                f"{at_analytic:.2f}",
                f"{contact_before:.2f} ({100 * contact_before / weight:.1f}%)",
                f"{contact_after:.2f} ({100 * contact_after / weight:.1f}%)",
            )
        )
    headers = (
        "run",
        "k=0 [N]",
        "fitted [N]",
        "held out [N]",
        f"analytic {analytic} [N]",
        "vs PyBullet contact, k=0",
        "vs PyBullet contact, fitted",
    )
    pairs = []
    for name, run_signals in signals.items():
        estimate = run_signals.estimate(*fit.k)
        contact = estimate + run_signals.wheel_weight
        for label, a, b in (
            ("estimate vs Pinocchio through leg", estimate, run_signals.pinocchio_through_leg),
            ("estimate vs PyBullet through leg", estimate, run_signals.pybullet_through_leg),
            ("estimate + m_w g vs PyBullet low-passed", contact, run_signals.pybullet_filtered),
            ("estimate + m_w g vs PyBullet raw", contact, run_signals.pybullet),
            (
                "Pinocchio vs PyBullet low-passed",
                run_signals.pinocchio,
                run_signals.pybullet_filtered,
            ),
        ):
            stats = compare(a, b, run_signals.time)
            pairs.append(
                (
                    name,
                    label,
                    f"{stats.rmse:.2f}",
                    f"{stats.bias:+.2f}",
                    f"{stats.correlation:.3f}",
                    f"{1000 * stats.lag:+.0f}",
                )
            )
    report.mkdir(parents=True, exist_ok=True)
    write_gains(fit, gains_path)
    plot_landscape(signals, fit, report / "k_landscape.png")
    plot_signals(next(iter(signals.values())), fit, report / "k_signals.png", next(iter(signals)))
    text = "\n".join(
        [
            f"k1 = {fit.k[0]:.3f} +/- {fit.jackknife_error[0]:.3f}, "
            f"k2 = {fit.k[1]:.3f} +/- {fit.jackknife_error[1]:.3f} (jackknife over runs; "
            f"OLS +/- {fit.standard_error[0]:.4f}, {fit.standard_error[1]:.4f}); "
            f"analytic projection {analytic}; truth: {truth}, ridge {ridge:g}",
            "",
            f"F_z RMSE through the leg against the {truth} truth, and estimate + wheel "
            f"weight against PyBullet's low-passed contact force (weight {weight:.1f} N):",
            table(rows, headers, "simple"),
            "",
            "Each pair, fitted k, both wheels pooled. Down the rows the truth moves from "
            "PyBullet's raw contact force (its step-to-step noise) to the low-passed one, "
            "to the force through the leg (minus the wheel's weight and inertia): the "
            "RMSE left is what the massless-leg model itself misses.",
            table(
                pairs, ("run", "pair", "RMSE [N]", "bias [N]", "correlation", "lag [ms]"), "simple"
            ),
            "",
            f"gains: {gains_path}",
            f"figures: {report / 'k_landscape.png'}, {report / 'k_signals.png'}",
        ]
    )
    return fit, text
