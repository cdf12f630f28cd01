"""``wbr faults``: the fault catalogue and the paper's terrains, with both contact detectors.

The paper's terrains (driving at 0.5 m/s, no fault) are there to count false
lift-offs while driving normally. A figure per run of the force detector
goes to ``figures/``, every log to ``logs/``.
"""

from pathlib import Path

import numpy as np

from analysis.contact_metrics import contact_metrics
from analysis.fault_figures import plot_fault_run
from analysis.tables import table
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.paths import default_urdf_path

from .experiments import PAPER_TERRAINS, Experiment, run_experiments
from .fault_scenarios import FaultScenario, fault_scenarios

DETECTORS = ("table-i", "force")


def faults(
    controller: str, out: Path, workers: int | None = None, show_progress: bool = True
) -> tuple[Path, str]:
    """Run the catalogue; a table of survival and detection per scenario and detector."""
    catalogue = fault_scenarios()
    for terrain in PAPER_TERRAINS:
        catalogue[f"drive-{terrain}"] = FaultScenario(f"the paper's {terrain}, no fault", terrain)
    robot = load_robot_model(default_urdf_path())
    wheels = robot.wheel_columns()
    experiments = [
        Experiment(
            entry.terrain,
            controller,
            {**entry.overrides, "controller.stabilizer.contact_method": detector},
            f"{name}/{detector}",
        )
        for name, entry in catalogue.items()
        for detector in DETECTORS
    ]
    logs = run_experiments(experiments, workers, show_progress)
    rows = []
    out.mkdir(parents=True, exist_ok=True)
    for experiment in experiments:
        log = logs[experiment.key]
        name, detector = experiment.variant.split("/")
        metrics = contact_metrics(log)
        survived = log.status == "completed" and bool(np.all(np.isfinite(log["joint_torques"])))
        log.save(out / "logs" / f"{name}__{detector}.npz")
        if detector == "force":
            plot_fault_run(log, out / "figures" / f"{name}.png", f"{name}, {controller}", wheels)
        rows.append(
            (
                name,
                detector,
                log.status,
                "yes" if survived else "NO",
                f"{np.max(np.abs(log['pitch'])):.3f}",
                f"{100 * metrics.accuracy:.1f}%",
                "-" if np.isnan(metrics.precision) else f"{100 * metrics.precision:.0f}%",
                "-" if np.isnan(metrics.recall) else f"{100 * metrics.recall:.0f}%",
                "-" if np.isnan(metrics.latency) else f"{1000 * metrics.latency:.0f}",
                str(metrics.false_off),
            )
        )
    headers = (
        "scenario",
        "detector",
        "status",
        "survived",
        "max |pitch| [rad]",
        "accuracy",
        "off precision",
        "off recall",
        "latency [ms]",
        "false off [samples]",
    )
    text = table(rows, headers, "simple")
    descriptions = "\n".join(f"- {name}: {entry.description}" for name, entry in catalogue.items())
    report = out / "faults.md"
    figures = "\n".join(f"![{name}](figures/{name}.png)" for name in catalogue)
    report.write_text(
        f"# Fault scenarios ({controller})\n\n{descriptions}\n\n"
        + table(rows, headers)
        + f"\n\nThe force detector's runs:\n\n{figures}\n",
        encoding="utf-8",
    )
    return report, text
