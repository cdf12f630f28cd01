"""A short summary of one run, from its log alone."""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.run_log import RunLog


@dataclass(frozen=True)
class RunSummary:
    """Headline figures of a run."""

    status: str
    duration: float  # [s]
    distance: float  # [m] forward travel of the head
    head_height_mae: float  # [m] against the settled initial head height (world frame)
    max_pitch: float  # [rad]


def settled_head_height(log: RunLog) -> float:
    """Mean head height [m] over the last 0.2 s before the drive starts.

    The drive starts when the speed command first leaves zero (the end of the
    log for a run that never drives).
    """
    time = log.time
    moving = np.flatnonzero(log["speed_command"] > 0.0)
    start = time[moving[0]] if moving.size else time[-1]
    window = (time >= start - 0.2) & (time <= start)
    if not window.any():
        window = time <= time[0]
    return float(np.mean(log["head_position"][window, 2]))


def summarize(log: RunLog) -> RunSummary:
    """Status, distance, world-frame head-height MAE after settling, max pitch."""
    heights = log["head_position"][:, 2]
    reference = settled_head_height(log)
    driving = log["speed_command"] > 0.0
    error = heights[driving] - reference if driving.any() else heights - reference
    x = log["head_position"][:, 0]
    return RunSummary(
        status=log.status,
        duration=float(log.time[-1]) if len(log) else 0.0,
        distance=float(x[-1] - x[0]) if len(log) else 0.0,
        head_height_mae=float(np.mean(np.abs(error))) if error.size else 0.0,
        max_pitch=float(np.max(np.abs(log["pitch"]))) if len(log) else 0.0,
    )
