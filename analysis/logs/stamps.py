"""A recorded stream's time stamps put in order, and what was wrong with them.

A real log's stamps come from clocks and queues: records arrive late (out of order),
twice (the same stamp again), or not at all (a gap, a dropped message), and the
period wanders (jitter). :func:`clean_stamps` sorts the records by stamp (a stable
sort, so equal stamps keep their arrival order), keeps the last record of each
stamp (the newest reading), and reports: the nominal period (the median interval),
the jitter (the intervals' standard deviation over that period), and every gap (an
interval longer than ``GAP_FACTOR`` periods), kept as it is: nothing is invented
across a gap, and an estimator that runs on the log sees the longer step.
"""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.exceptions import RunLogError

GAP_FACTOR = 1.5  # [periods] an interval longer than this is a gap


@dataclass(frozen=True)
class StampReport:
    """What :func:`clean_stamps` found in one stream."""

    records: int  # as recorded
    kept: int  # after the duplicates' removal
    out_of_order: int  # records whose stamp is below the one before
    duplicates: int  # records dropped for a stamp seen again
    period: float  # [s] the median interval
    jitter: float  # [-] the intervals' standard deviation / period
    gaps: tuple[tuple[float, float], ...]  # (start [s] from the first stamp, length [s])

    def as_dict(self) -> dict[str, object]:
        """For a log's metadata."""
        return {
            "records": self.records,
            "kept": self.kept,
            "out_of_order": self.out_of_order,
            "duplicates": self.duplicates,
            "period": self.period,
            "rate": 1.0 / self.period,
            "jitter": self.jitter,
            "gaps": [list(gap) for gap in self.gaps],
        }


def clean_stamps(stamps: np.ndarray, name: str) -> tuple[np.ndarray, StampReport]:
    """The indices that put ``stamps`` [s] in order without repeats, and the report.

    ``name``: the stream's, for the errors. Needs at least two distinct finite stamps.
    """
    stamps = np.asarray(stamps, dtype=float)
    if not np.all(np.isfinite(stamps)):
        bad = int(np.count_nonzero(~np.isfinite(stamps)))
        raise RunLogError(f"stream {name!r} has {bad} stamps that are not finite numbers")
    out_of_order = int(np.count_nonzero(np.diff(stamps) < 0.0))
    order = np.argsort(stamps, kind="stable")
    ordered = stamps[order]
    last = np.append(ordered[1:] != ordered[:-1], True)  # the last of each equal run
    kept = order[last]
    times = stamps[kept]
    if len(times) < 2:
        raise RunLogError(
            f"stream {name!r} has {len(times)} distinct stamp(s); a log needs at least 2"
        )
    intervals = np.diff(times)
    period = float(np.median(intervals))
    long = np.flatnonzero(intervals > GAP_FACTOR * period)
    gaps = tuple((float(times[i] - times[0]), float(intervals[i])) for i in long)
    report = StampReport(
        records=len(stamps),
        kept=len(kept),
        out_of_order=out_of_order,
        duplicates=len(stamps) - len(kept),
        period=period,
        jitter=float(np.std(intervals) / period),
        gaps=gaps,
    )
    return kept, report
