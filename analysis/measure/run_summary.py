"""A short summary of one run, from its log alone."""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.run_log import RunLog

from .references import settled_head_height


@dataclass(frozen=True)
class RunSummary:
    """Headline figures of a run."""

    status: str
    duration: float  # [s]
    distance: float  # [m] forward travel of the head
    head_height_mae: float  # [m] against the settled initial head height (world frame)
    max_pitch: float  # [rad]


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
