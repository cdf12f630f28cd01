"""How well a run's contact detection agreed with the engine's contact truth."""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.run_log import RunLog


@dataclass(frozen=True)
class ContactMetrics:
    """Per-leg sample statistics of the detected contact against the truth."""

    accuracy: float  # [-] samples where detection and truth agree
    precision: float  # [-] of "off the ground": truly off among detected off (nan: none detected)
    recall: float  # [-] of "off the ground": detected among truly off (nan: never off)
    latency: float  # [s] mean delay from a true lift-off to its detection (nan: none)
    false_off: int  # samples detected off while truly on
    lift_offs: int  # true lift-off events


def contact_metrics(log: RunLog) -> ContactMetrics:
    """Compare ``contact_estimated`` with ``contact_true``, both legs pooled."""
    truth = log["contact_true"] > 0.5
    detected = log["contact_estimated"] > 0.5
    off_truth, off_detected = ~truth, ~detected
    both = np.count_nonzero(off_truth & off_detected)
    delays = []
    step = float(np.median(np.diff(log.time))) if len(log) > 1 else 0.0
    for leg in range(truth.shape[1]):
        starts = np.flatnonzero(truth[:-1, leg] & ~truth[1:, leg]) + 1
        for start in starts:
            after = np.flatnonzero(~detected[start:, leg])
            if after.size:
                delays.append(after[0] * step)
    return ContactMetrics(
        accuracy=float(np.mean(truth == detected)),
        precision=both / np.count_nonzero(off_detected) if off_detected.any() else float("nan"),
        recall=both / np.count_nonzero(off_truth) if off_truth.any() else float("nan"),
        latency=float(np.mean(delays)) if delays else float("nan"),
        false_off=int(np.count_nonzero(off_detected & truth)),
        lift_offs=int(
            sum(np.count_nonzero(truth[:-1, i] & ~truth[1:, i]) for i in range(truth.shape[1]))
        ),
    )
