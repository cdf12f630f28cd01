"""The paper's stabilization metrics (Section IV) from a run log alone.

MAE, RMSE and peak-to-peak (P2P) of the head height error and of the head
vertical velocity error, against a reference of ``references``, over the
measured window: from the wheel axle ``WINDOW_MARGIN`` before the terrain's
first feature to ``WINDOW_MARGIN`` past its end (or the end of the run).
Improvement = 100% (1 - proposed / baseline), as in the paper.
"""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.exceptions import RunLogError
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.kinds import Terrain

from .references import (
    PRIMARY_REFERENCE,
    HeadReference,
    axle_position,
    head_reference,
    head_references,
)

WINDOW_MARGIN = 0.3  # [m]
METRICS = ("MAE", "RMSE", "P2P")
QUANTITIES = {"z": "m", "v_z": "m/s"}


@dataclass(frozen=True)
class HeadMetrics:
    """MAE, RMSE, P2P of the head's height [m] and vertical velocity [m/s] errors."""

    reference: str
    window: tuple[float, float]  # [s] start and end of the measured window
    z: dict[str, float]
    v_z: dict[str, float]

    def value(self, quantity: str, metric: str) -> float:
        """The ``metric`` of ``quantity`` ("z" or "v_z")."""
        return getattr(self, quantity)[metric]


def measured_window(log: RunLog, terrain: Terrain) -> np.ndarray:
    """Boolean mask of the samples inside the measured window."""
    x = axle_position(log)
    start = 0.0 if terrain.kind in ("sampled", "grid") else terrain.start
    mask = (x >= start - WINDOW_MARGIN) & (x <= terrain.length + WINDOW_MARGIN)
    if not mask.any():
        raise RunLogError(
            f"the run never reached the terrain (axle from {x.min():.2f} to {x.max():.2f} m, "
            f"terrain from {start:.2f} to {terrain.length:.2f} m)"
        )
    return mask


def error_metrics(error: np.ndarray) -> dict[str, float]:
    """MAE, RMSE and P2P of an error signal."""
    return {
        "MAE": float(np.mean(np.abs(error))),
        "RMSE": float(np.sqrt(np.mean(error**2))),
        "P2P": float(np.ptp(error)),
    }


def head_metrics(
    log: RunLog, terrain: Terrain, radius: float, reference: str = PRIMARY_REFERENCE
) -> HeadMetrics:
    """The six metrics of the paper's tables for one run."""
    mask = measured_window(log, terrain)
    return metrics_against(log, mask, head_reference(log, terrain, radius, reference))


def metrics_against(log: RunLog, mask: np.ndarray, reference: HeadReference) -> HeadMetrics:
    """The six metrics over ``mask`` against a reference already computed."""
    z_error = log["head_position"][mask, 2] - reference.height[mask]
    v_error = log["head_velocity"][mask, 2] - reference.velocity[mask]
    times = log.time[mask]
    return HeadMetrics(
        reference.name,
        (float(times[0]), float(times[-1])),
        error_metrics(z_error),
        error_metrics(v_error),
    )


def logged_window(
    log: RunLog, radius: float, names: tuple[str, ...]
) -> tuple[np.ndarray, dict[str, HeadReference]] | None:
    """The measured window and the references ``names`` of a run on the terrain its log records.

    Wheel radius ``radius`` [m]; None when the run never reached its terrain.
    """
    terrain = terrain_from_record(log.metadata["terrain"])
    try:
        window = measured_window(log, terrain)
    except RunLogError:
        return None
    return window, head_references(log, terrain, radius, names)


def improvement(baseline: float, proposed: float) -> float:
    """100% (1 - proposed / baseline)."""
    return 100.0 * (1.0 - proposed / baseline) if baseline else float("nan")
