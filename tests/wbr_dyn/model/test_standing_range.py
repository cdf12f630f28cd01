"""The leg lengths a robot stands at: the knee's working range cut where the balanced
stance's hip reaches its stop, against the stance Pinocchio balances."""

import dataclasses

import numpy as np
import pytest

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model import standing_range
from wbr_dyn.model.standing_range import HIP_MARGIN, SAMPLES, hip_margin, standing_leg_range
from wbr_dyn.model.static_stance import balanced_stance


def _hip(robot, leg_length):
    return robot.leg_configuration(balanced_stance(robot, leg_length).q, "left")[0]


def _fresh(robot):
    """A copy of ``robot`` with nothing computed yet (``derived`` starts empty)."""
    return dataclasses.replace(robot)


def test_diablos_hips_allow_the_whole_knee_range(robot):
    # DIABLO's hips reach +-2 rad; its balanced stance's hip stays within -1.14..-0.09 rad
    assert standing_leg_range(_fresh(robot)) == robot.leg_length_range()


def test_upkies_hip_stop_cuts_the_short_end_where_the_stance_meets_it(upkie):
    upkie = _fresh(upkie)
    shortest, longest = standing_leg_range(upkie)
    knee_shortest, knee_longest = upkie.leg_length_range()
    assert longest == knee_longest
    assert knee_shortest < shortest < upkie.nominal_leg_length()
    lower = upkie.parameters.hip_lower
    assert _hip(upkie, shortest) == pytest.approx(lower + HIP_MARGIN, abs=1e-7)
    # the margin to the upper stop, with the hip's angle measured from it: far
    assert upkie.parameters.hip_upper - _hip(upkie, shortest) > 2.0
    assert hip_margin(upkie, shortest) == pytest.approx(0.0, abs=1e-7)
    # inside the range the hip clears its stop by the margin, below it does not
    for length in np.linspace(shortest, longest, 7):
        assert _hip(upkie, float(length)) >= lower + HIP_MARGIN - 1e-4
    assert _hip(upkie, shortest - 0.01) < lower + HIP_MARGIN
    assert _hip(upkie, knee_shortest) < lower  # the knee's range alone: beyond the stop


def test_the_nearer_stop_sets_the_margin_with_an_asymmetric_hip_range(upkie):
    """Hips from -1.26 to 1.0 rad: the lower stop still cuts the short end (the stance's
    hip is negative there), as far inside it as with Upkie's own +-1.26 rad."""
    lopsided = dataclasses.replace(
        upkie, parameters=dataclasses.replace(upkie.parameters, hip_upper=1.0)
    )
    shortest, _ = standing_leg_range(lopsided)
    assert _hip(lopsided, shortest) == pytest.approx(
        upkie.parameters.hip_lower + HIP_MARGIN, abs=1e-7
    )


def test_computed_once_per_robot(upkie):
    upkie = _fresh(upkie)
    first = standing_leg_range(upkie)
    assert upkie.derived["standing_leg_range"] == first
    assert standing_leg_range(upkie) is first


def test_a_hip_range_no_stance_fits_is_refused(upkie):
    standing_leg_range(upkie)  # cached on the original: not on its copy
    narrow = dataclasses.replace(
        upkie, parameters=dataclasses.replace(upkie.parameters, hip_lower=-0.1, hip_upper=0.1)
    )
    with pytest.raises(ParameterError, match="no leg length"):
        standing_leg_range(narrow)


def _knee_range(robot):
    return robot.leg_length_range()


@pytest.mark.parametrize(
    ("low_cut", "high_cut"),
    [
        (0.5, 15.5),  # both ends cut between their last two samples
        (1.5, 14.5),  # ... and one sample further in
        (None, None),  # nothing cut
    ],
)
def test_cuts_at_the_margins_zeros_on_hand_built_margins(upkie, monkeypatch, low_cut, high_cut):
    """With hip_margin replaced by a hand-built one, zero at known sample positions (the
    range's SAMPLES samples indexed 0 to 16), the range ends at those zeros."""
    robot = _fresh(upkie)
    shortest, longest = _knee_range(robot)
    step = (longest - shortest) / (SAMPLES - 1)

    def at(index):
        return shortest + index * step

    def margin(asked, length):
        assert asked is robot  # the robot's own margins, at both ends
        below = 1.0 if low_cut is None else length - at(low_cut)
        above = 1.0 if high_cut is None else at(high_cut) - length
        return min(below, above)

    monkeypatch.setattr(standing_range, "hip_margin", margin)
    low, high = standing_leg_range(robot)
    assert low == pytest.approx(shortest if low_cut is None else at(low_cut), abs=1e-6)
    assert high == pytest.approx(longest if high_cut is None else at(high_cut), abs=1e-6)


def test_margins_that_are_not_one_interval_are_refused(upkie, monkeypatch):
    robot = _fresh(upkie)
    shortest, longest = _knee_range(robot)
    step = (longest - shortest) / (SAMPLES - 1)
    # inside at every sample but the one before the last inside one (index 15 of 0..16)
    monkeypatch.setattr(
        standing_range,
        "hip_margin",
        lambda _robot, length: -1.0 if abs(length - (shortest + 15 * step)) < 1e-9 else 1.0,
    )
    with pytest.raises(ParameterError, match="not one interval"):
        standing_leg_range(robot)
