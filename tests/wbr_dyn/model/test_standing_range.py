"""The leg lengths a robot stands at: the knee's working range cut where the balanced
stance's hip reaches its stop, against the stance Pinocchio balances."""

import dataclasses

import numpy as np
import pytest

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.standing_range import HIP_MARGIN, standing_leg_range
from wbr_dyn.model.static_stance import balanced_stance


def _hip(robot, leg_length):
    return robot.leg_configuration(balanced_stance(robot, leg_length).q, "left")[0]


def test_diablos_hips_allow_the_whole_knee_range(robot):
    # DIABLO's hips reach +-2 rad; its balanced stance's hip stays within -1.14..-0.09 rad
    assert standing_leg_range(robot) == robot.leg_length_range()


def test_upkies_hip_stop_cuts_the_short_end_where_the_stance_meets_it(upkie):
    shortest, longest = standing_leg_range(upkie)
    knee_shortest, knee_longest = upkie.leg_length_range()
    assert longest == knee_longest
    assert knee_shortest < shortest < upkie.nominal_leg_length()
    lower = upkie.parameters.hip_lower
    assert _hip(upkie, shortest) == pytest.approx(lower + HIP_MARGIN, abs=1e-4)
    # inside the range the hip clears its stop by the margin, below it does not
    for length in np.linspace(shortest, longest, 7):
        assert _hip(upkie, float(length)) >= lower + HIP_MARGIN - 1e-4
    assert _hip(upkie, shortest - 0.01) < lower + HIP_MARGIN
    assert _hip(upkie, knee_shortest) < lower  # the knee's range alone: beyond the stop


def test_computed_once_per_robot(upkie):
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
