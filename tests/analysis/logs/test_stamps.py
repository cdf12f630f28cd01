"""Stamps put in order: hand-built streams with each fault a real log shows."""

import numpy as np
import pytest

from analysis.logs.stamps import GAP_FACTOR, clean_stamps
from wbr_dyn.exceptions import RunLogError


def test_a_steady_stream_is_kept_whole_at_its_rate():
    stamps = 100.0 + 0.02 * np.arange(50)
    kept, report = clean_stamps(stamps, "motors")
    np.testing.assert_array_equal(kept, np.arange(50))
    assert report.period == pytest.approx(0.02, rel=1e-9)
    assert report.jitter < 1e-9
    assert (report.out_of_order, report.duplicates, report.gaps) == (0, 0, ())


def test_late_records_are_sorted_and_a_repeated_stamp_keeps_its_newest_record():
    #         0    1    2    3    4    5    6
    stamps = [0.0, 0.1, 0.3, 0.2, 0.4, 0.4, 0.5]
    kept, report = clean_stamps(np.array(stamps), "imu")
    assert kept.tolist() == [0, 1, 3, 2, 5, 6]  # 0.2 before 0.3; the second 0.4 stays
    assert report.out_of_order == 1
    assert report.duplicates == 1
    assert (report.records, report.kept) == (7, 6)


def test_a_gap_is_reported_where_and_how_long_and_nothing_is_filled_in():
    stamps = np.concatenate([np.arange(10) * 0.02, 0.3 + np.arange(10) * 0.02])
    kept, report = clean_stamps(stamps, "motors")
    assert len(kept) == 20
    ((start, length),) = report.gaps
    assert start == pytest.approx(0.18)
    assert length == pytest.approx(0.12)
    assert length > GAP_FACTOR * report.period
    assert report.as_dict()["rate"] == pytest.approx(50.0)


def test_jitter_is_the_intervals_spread_over_the_period():
    rng = np.random.default_rng(1)
    intervals = 0.001 + rng.uniform(-1e-4, 1e-4, size=2000)
    _, report = clean_stamps(np.cumsum(intervals), "servo")
    recorded = intervals[1:]  # the first stamp is the first interval's end
    assert report.jitter == pytest.approx(np.std(recorded) / np.median(recorded), rel=1e-6)


@pytest.mark.parametrize(
    ("stamps", "message"),
    [([0.0, np.nan, 0.2], r"1 stamps that are not finite"), ([5.0, 5.0], r"1 distinct stamp")],
)
def test_stamps_no_log_can_have_are_refused(stamps, message):
    with pytest.raises(RunLogError, match=message):
        clean_stamps(np.array(stamps), "imu")
