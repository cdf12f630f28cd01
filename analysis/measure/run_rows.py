"""One run's figures as tidy rows: a row per metric, the unit a study's table needs.

From the log alone (no simulator): the paper's six head metrics (MAE, RMSE,
P2P of the head's height and vertical velocity errors) against every
reference of :mod:`.references`, over the measured window of
:mod:`.metrics`; and what a run costs and risks, with no reference: the
largest pitch [rad], the legs' travel [m] (peak to peak of their mean length
in the window), the peak knee torque [N m], the time it ended [s], where its
wheel axle ended [m] (where a stalled run stalled), and the balance's push
refusal (``wbr_dyn.control.curb_push.REFUSALS``; 0: none, NaN for a
controller that logs no push). The window is the part of the terrain the
axle crossed: a run that stalled is measured up to where it stalled. A run
that never reached its terrain has no windowed figure: those rows are NaN,
so that its table has the same rows as every other.
"""

import math

import numpy as np

from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record

from .metrics import METRICS, QUANTITIES, measured_window, metrics_against
from .references import REFERENCES, head_references

# (quantity, unit) of the rows that need no reference
RUN_FIGURES = {
    "max_pitch": "rad",
    "travel": "m",
    "peak_knee_torque": "N m",
    "ended_at": "s",
    "axle_x_end": "m",
    "push_refusal": "-",
}


def metric_names() -> list[tuple[str, str, str]]:
    """Every (quantity, metric, reference) a run's rows hold, in order."""
    names = [
        (quantity, metric, reference)
        for reference in REFERENCES
        for quantity in QUANTITIES
        for metric in METRICS
    ]
    return names + [(quantity, "value", "") for quantity in RUN_FIGURES]


def run_rows(log: RunLog, robot: RobotModel) -> list[dict[str, object]]:
    """``{"quantity", "metric", "reference", "unit", "value"}`` for every metric of a run."""
    terrain = terrain_from_record(log.metadata["terrain"])
    radius = robot.parameters.wheel_radius
    try:
        mask = measured_window(log, terrain)
    except RunLogError:
        mask = None
    rows: list[dict[str, object]] = []
    references = {} if mask is None else head_references(log, terrain, radius)
    for reference in REFERENCES:
        metrics = None if mask is None else metrics_against(log, mask, references[reference])
        for quantity, unit in QUANTITIES.items():
            for metric in METRICS:
                value = math.nan if metrics is None else metrics.value(quantity, metric)
                rows.append(_row(quantity, metric, reference, unit, value))
    knees = [robot.columns(side)[1] for side in ("left", "right")]
    pitch = float(np.max(np.abs(log["pitch"]))) if len(log) else math.nan
    if mask is None:
        travel = torque = math.nan
    else:
        travel = float(np.ptp(log["leg_length"][mask].mean(axis=1)))
        torque = float(np.max(np.abs(log["joint_torques"][mask][:, knees])))
    ended = float(log.time[-1]) if len(log) else 0.0
    wheels = log["wheel_position"]
    axle = float(0.5 * (wheels[-1, 0] + wheels[-1, 3])) if len(log) else math.nan
    refusal = (
        float(np.max(log["push_refusal"]))
        if len(log) and "push_refusal" in log.channels
        else math.nan
    )
    figures = {
        "max_pitch": pitch,
        "travel": travel,
        "peak_knee_torque": torque,
        "ended_at": ended,
        "axle_x_end": axle,
        "push_refusal": refusal,
    }
    for quantity, unit in RUN_FIGURES.items():
        rows.append(_row(quantity, "value", "", unit, figures[quantity]))
    return rows


def _row(quantity: str, metric: str, reference: str, unit: str, value: float) -> dict[str, object]:
    return {
        "quantity": quantity,
        "metric": metric,
        "reference": reference,
        "unit": unit,
        "value": value,
    }
