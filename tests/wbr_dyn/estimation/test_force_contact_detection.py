"""The force-based contact detector: hysteresis, timing, and the paper terrains."""

import math

import numpy as np
import pytest

from sim.runner import run
from wbr_dyn import ParameterError
from wbr_dyn.estimation.force_contact_detection import ForceContactDetector, ForceContactParameters

DT = 0.001
RAW = ForceContactParameters(filter_cutoff=0.0, off_confirm_time=0.005, on_confirm_time=0.01)


def test_lift_off_after_the_confirm_time_and_hysteresis_on_the_way_back():
    detector = ForceContactDetector(RAW)
    assert all(detector.step(75.0, DT) for _ in range(10))
    states = [detector.step(-29.0, DT) for _ in range(7)]
    assert states[:4] == [True] * 4 and states[4:] == [False] * 3  # 5 ms to confirm
    # Between the thresholds nothing changes.
    assert not any(detector.step(25.0, DT) for _ in range(50))
    back = [detector.step(60.0, DT) for _ in range(12)]
    assert back[:9] == [False] * 9 and back[9:] == [True] * 3


def test_short_dips_do_not_count():
    detector = ForceContactDetector(RAW)
    for _ in range(30):
        for _ in range(3):
            assert detector.step(0.0, DT)
        for _ in range(3):
            assert detector.step(80.0, DT)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_samples_are_ignored(bad):
    detector = ForceContactDetector(RAW)
    assert detector.step(bad, DT)
    for _ in range(10):
        detector.step(-30.0, DT)
    assert not detector.step(bad, DT)


def test_thresholds_must_leave_a_gap():
    with pytest.raises(ParameterError, match="hysteresis"):
        ForceContactParameters(off_force=40.0, on_force=30.0)
    refused = r"^off_force must be below on_force \(hysteresis\), got 30.0 and 30.0 N$"
    with pytest.raises(ParameterError, match=refused):
        ForceContactParameters(off_force=30.0, on_force=30.0)


SHIPPED = ("baseline", "admittance", "skyhook", "lqr-suspension", "hybrid-suspension")
# CI's short form: each paper terrain once, with a different controller each.
SHORT = (("slope", "admittance"), ("rugged", "lqr-suspension"), ("sine", "hybrid-suspension"))
EVERY = tuple((t, c) for t in ("slope", "rugged", "sine") for c in SHIPPED if (t, c) not in SHORT)


def _force_detector_never_lifts_off(terrain, controller):
    force = run(terrain, controller, {"controller.stabilizer.contact_method": "force"})
    assert force.status == "completed"
    assert force["contact_true"].min() == 1.0  # the simulator: always in contact
    assert force["contact_estimated"].min() == 1.0  # the detector: never a lift-off


@pytest.mark.simulation
@pytest.mark.parametrize(("terrain", "controller"), SHORT)
def test_force_detector_finds_no_lift_off_driving_the_paper_terrains(terrain, controller):
    _force_detector_never_lifts_off(terrain, controller)


@pytest.mark.slow
@pytest.mark.parametrize(("terrain", "controller"), EVERY)
def test_force_detector_finds_no_lift_off_driving_the_paper_terrains_all(terrain, controller):
    _force_detector_never_lifts_off(terrain, controller)


@pytest.mark.simulation
@pytest.mark.parametrize("terrain", ["slope", "rugged"])
def test_table_i_reports_false_lift_offs_where_there_are_none(terrain):
    """The paper's rules, on the same drive: the simulator in contact throughout, Table I
    sees the robot leave the ground at least once (a few % of the samples)."""
    table = run(terrain, "admittance", {})
    assert table.status == "completed"
    assert table["contact_true"].min() == 1.0
    assert np.count_nonzero(np.diff(table["contact_estimated"].min(axis=1)) < 0) >= 1


def test_a_force_exactly_at_a_threshold_changes_nothing():
    """The off threshold is strict (below 25 N), and so is the on threshold (above 50 N)."""
    detector = ForceContactDetector(RAW)
    assert all(detector.step(RAW.off_force, DT) for _ in range(50))
    for _ in range(10):
        detector.step(0.0, DT)
    assert not any(detector.step(RAW.on_force, DT) for _ in range(50))


def test_a_touch_down_right_after_a_lift_off_waits_its_whole_confirm_time():
    """The time pending restarts from zero at each change of verdict."""
    detector = ForceContactDetector(RAW)
    states = [detector.step(0.0, DT) for _ in range(5)]
    assert states[-1] is False and states[:-1] == [True] * 4  # 5 ms
    back = [detector.step(80.0, DT) for _ in range(10)]
    assert back == [False] * 9 + [True]  # 10 ms, counted from the lift-off
