"""The fault catalogue's outcome, one row per scenario and detector: ``faults.csv``.

``wbr faults`` writes it beside its report; the docs read it back. Floats are
kept at full precision; NaN where a figure does not apply (no lift-off to
find, none detected).
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbr_dyn.run_log import RunLog

from ..measure.contact_metrics import contact_metrics
from ..output.result_files import read_records, write_records


@dataclass(frozen=True)
class FaultRecord:
    """One scenario run with one contact detector."""

    scenario: str
    description: str
    controller: str
    detector: str  # "table-i" or "force"
    status: str
    survived: bool  # completed, every torque finite
    max_pitch: float  # [rad]
    accuracy: float  # [-] samples where detection and truth agree
    precision: float  # [-] of "off the ground"
    recall: float  # [-] of "off the ground"
    latency: float  # [s] from a true lift-off to its detection
    false_off: int  # samples detected off while truly on


FAULT_HEADERS = (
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


def fault_record(
    log: RunLog, scenario: str, description: str, controller: str, detector: str
) -> FaultRecord:
    """The record of one run."""
    metrics = contact_metrics(log)
    survived = log.status == "completed" and bool(np.all(np.isfinite(log["joint_torques"])))
    return FaultRecord(
        scenario,
        description,
        controller,
        detector,
        log.status,
        survived,
        float(np.max(np.abs(log["pitch"]))),
        float(metrics.accuracy),
        float(metrics.precision),
        float(metrics.recall),
        float(metrics.latency),
        int(metrics.false_off),
    )


def fault_rows(records: list[FaultRecord]) -> list[tuple[str, ...]]:
    """``FAULT_HEADERS`` rows."""

    def percent(value: float, digits: int = 0) -> str:
        return "-" if math.isnan(value) else f"{100 * value:.{digits}f}%"

    return [
        (
            r.scenario,
            r.detector,
            r.status,
            "yes" if r.survived else "NO",
            f"{r.max_pitch:.3f}",
            percent(r.accuracy, 1),
            percent(r.precision),
            percent(r.recall),
            "-" if math.isnan(r.latency) else f"{1000 * r.latency:.0f}",
            str(r.false_off),
        )
        for r in records
    ]


def write_fault_records(records: list[FaultRecord], path: Path) -> Path:
    """``records`` as CSV."""
    return write_records(path, records, FaultRecord)


def read_fault_records(path: Path) -> list[FaultRecord]:
    """What :func:`write_fault_records` wrote."""
    return read_records(path, FaultRecord)
