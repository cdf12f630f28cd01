"""``wbr faults``: the fault catalogue and the paper's terrains, with both contact detectors.

The paper's terrains (driving at 0.5 m/s, no fault) are there to count false
lift-offs while driving normally. ``faults.csv`` holds a row per scenario
and detector, ``faults.md`` the report; a figure per run of the force
detector goes to ``figures/``, every log to ``logs/``.
"""

from pathlib import Path

from analysis.faults.fault_figures import plot_fault_run
from analysis.faults.fault_results import (
    FAULT_HEADERS,
    fault_record,
    fault_rows,
    write_fault_records,
)
from analysis.output.tables import table
from wbr_dyn.model.robot_source import RobotSource

from .experiments import PAPER_TERRAINS, Experiment, run_experiments
from .fault_scenarios import FaultScenario, fault_scenarios

DETECTORS = ("table-i", "force")


def faults(
    controller: str,
    out: Path,
    workers: int | None = None,
    show_progress: bool = True,
    robot: RobotSource | None = None,
    overrides: dict[str, object] | None = None,
    scheduler: str | None = None,
) -> tuple[Path, str]:
    """Run the catalogue; a table of survival and detection per scenario and detector.

    ``overrides`` apply to every run, under each scenario's own.
    """
    robot = robot or RobotSource()
    model = robot.load()
    catalogue = fault_scenarios(model)
    for terrain in PAPER_TERRAINS:
        catalogue[f"drive-{terrain}"] = FaultScenario(f"the paper's {terrain}, no fault", terrain)
    wheels = model.wheel_columns()
    experiments = [
        Experiment(
            entry.terrain,
            controller,
            {
                **(overrides or {}),
                **entry.overrides,
                "controller.stabilizer.contact_method": detector,
            },
            f"{name}/{detector}",
            robot,
            log_name=f"{name}__{detector}.npz",
        )
        for name, entry in catalogue.items()
        for detector in DETECTORS
    ]
    logs = run_experiments(experiments, workers, show_progress, out / "logs", scheduler)
    records = []
    for experiment in experiments:
        log = logs[experiment.key]
        name, detector = experiment.variant.split("/")
        if detector == "force":
            plot_fault_run(log, out / "figures" / f"{name}.png", f"{name}, {controller}", wheels)
        description = catalogue[name].description
        records.append(fault_record(log, name, description, controller, detector))
    write_fault_records(records, out / "faults.csv")
    rows = fault_rows(records)
    descriptions = "\n".join(f"- {name}: {entry.description}" for name, entry in catalogue.items())
    report = out / "faults.md"
    figures = "\n".join(f"![{name}](figures/{name}.png)" for name in catalogue)
    report.write_text(
        f"# Fault scenarios ({controller})\n\n{descriptions}\n\n"
        + table(rows, FAULT_HEADERS)
        + f"\n\nThe force detector's runs:\n\n{figures}\n",
        encoding="utf-8",
    )
    return report, table(rows, FAULT_HEADERS, "simple")
