"""The travel guard (self-protection of a soft suspension) against hand-derived cases,
and the head velocity filter through an airborne spell against free fall."""

import re

import numpy as np
import pytest

from wbr_dyn.control.travel_guard import TravelGuard, TravelGuardParameters
from wbr_dyn.estimation.head_velocity_filter import HeadVelocityFilter
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.standing_range import standing_leg_range

RANGE = (0.06, 0.28)  # [m] shortest, longest leg
LOAD = 75.0  # [N] a wheel's static load
DT = 0.001  # [s]


def _guard(**fields) -> TravelGuard:
    return TravelGuard(TravelGuardParameters(**fields), RANGE, LOAD)


def test_target_is_linear_between_the_soft_and_hard_margins_by_hand():
    guard = _guard(soft_margin=0.04, hard_margin=0.015, preview_time=0.0)
    shortest, longest = RANGE
    assert guard.target((0.17, 0.17), (0.0, 0.0)) == 0.0  # far from both stops
    assert guard.target((shortest + 0.04, 0.17), (0.0, 0.0)) == pytest.approx(0.0)
    assert guard.target((shortest + 0.0275, 0.17), (0.0, 0.0)) == pytest.approx(0.5)
    assert guard.target((0.17, longest - 0.015), (0.0, 0.0)) == pytest.approx(1.0)
    assert guard.target((0.17, longest + 0.01), (0.0, 0.0)) == 1.0  # past the stop: clipped


def test_the_margin_looks_ahead_at_the_legs_rate():
    guard = _guard(soft_margin=0.04, hard_margin=0.015, preview_time=0.1)
    # 60 mm from the short stop, closing at 0.5 m/s: 10 mm looked ahead, full blend.
    assert guard.margin(RANGE[0] + 0.06, -0.5) == pytest.approx(0.01)
    assert guard.target((RANGE[0] + 0.06, 0.17), (-0.5, 0.0)) == 1.0
    # Moving away from it: the margin is today's.
    assert guard.margin(RANGE[0] + 0.06, 0.5) == pytest.approx(0.06)


def test_blend_engages_and_releases_at_its_rates_by_hand():
    guard = _guard(engage_time=0.02, release_time=0.5, preview_time=0.0)
    at_stop = (RANGE[0], 0.17)
    assert guard.update(at_stop, (0.0, 0.0), (LOAD, LOAD), DT) == pytest.approx(
        (DT / 0.02, DT / 0.02)
    )
    for _ in range(19):
        guard.update(at_stop, (0.0, 0.0), (LOAD, LOAD), DT)
    assert guard.blend == pytest.approx(1.0)
    assert guard.damping_blend == pytest.approx(1.0)  # the damper follows the travel too
    for _ in range(250):  # back in the middle: down at 1 / release_time per second
        guard.update((0.17, 0.17), (0.0, 0.0), (LOAD, LOAD), DT)
    assert guard.blend == pytest.approx(0.5)


def test_an_impact_holds_the_stiff_damper_not_the_spring_then_releases():
    guard = _guard(
        impact_damping=True, impact_share=6.0, hold_time=0.2, engage_time=0.02, release_time=0.5
    )
    middle, still = (0.17, 0.17), (0.0, 0.0)
    guard.update(middle, still, (6.5 * LOAD, LOAD), DT)  # above 6 x the static load
    for _ in range(199):
        guard.update(middle, still, (LOAD, LOAD), DT)
    assert guard.damping_blend == pytest.approx(1.0)  # 0.2 s after the impact: still held
    assert guard.blend == 0.0  # far from the stops: the soft spring stays
    for _ in range(100):
        guard.update(middle, still, (LOAD, LOAD), DT)
    assert 0.75 < guard.damping_blend < 0.85  # 0.1 s of release at 2 per second, less a step
    guard.reset()
    guard.update(middle, still, (5.5 * LOAD, LOAD), DT)  # below the threshold
    assert guard.damping_blend == 0.0
    quiet = _guard(impact_share=6.0)  # impact_damping off, the default
    quiet.update(middle, still, (60.0 * LOAD, LOAD), DT)
    assert quiet.damping_blend == 0.0


def test_blend_never_steps_faster_than_its_rates_on_random_input():
    rng = np.random.default_rng(0)
    guard = _guard(impact_damping=True)
    previous = (guard.blend, guard.damping_blend)
    for _ in range(5000):
        lengths = tuple(rng.uniform(RANGE[0] - 0.01, RANGE[1] + 0.01, 2))
        rates = tuple(rng.normal(0.0, 0.5, 2))
        forces = tuple(rng.uniform(0.0, 10.0 * LOAD, 2))
        blends = guard.update(lengths, rates, forces, DT)
        for blend, before in zip(blends, previous, strict=True):
            assert 0.0 <= blend <= 1.0
            assert blend - before <= DT / guard.params.engage_time + 1e-12
            assert before - blend <= DT / guard.params.release_time + 1e-12
        assert blends[1] >= blends[0]  # the damper is at least as stiff as the spring
        previous = blends


def test_disabled_guard_and_non_finite_legs_give_soft_legs():
    off = _guard(enabled=False)
    assert off.update((RANGE[0], RANGE[0]), (0, 0), (1e4, 1e4), DT) == (0.0, 0.0)
    guard = _guard()
    assert guard.target((float("nan"), float("nan")), (0.0, 0.0)) == 0.0


def test_bad_guard_parameters():
    with pytest.raises(
        ParameterError, match=re.escape("hard_margin must be < soft_margin (0.04 m), got 0.05 m")
    ):
        TravelGuardParameters(hard_margin=0.05)
    with pytest.raises(ParameterError, match="engage_time must be > 0"):
        TravelGuardParameters(engage_time=0.0)
    with pytest.raises(ParameterError, match="leg_length_range must be"):
        TravelGuard(TravelGuardParameters(), (0.3, 0.1), LOAD)
    with pytest.raises(ParameterError, match="hard_margin must be < soft_margin"):
        TravelGuardParameters(hard_margin=0.04)  # equal margins: no blend between
    with pytest.raises(ParameterError, match="leg_length_range must be"):
        TravelGuard(TravelGuardParameters(), (0.2, 0.2), LOAD)  # no travel
    with pytest.raises(ParameterError, match=r"^static_load must be > 0"):
        TravelGuard(TravelGuardParameters(), RANGE, 0.0)


def test_a_disabled_guard_keeps_the_legs_soft_and_says_so():
    """Off, the blends are 0 whatever the legs do, and the guard's state says so."""
    guard = _guard(enabled=False)
    assert guard.update((RANGE[0], RANGE[0]), (-1.0, -1.0), (1e4, 1e4), 0.01) == (0.0, 0.0)
    assert (guard.blend, guard.damping_blend) == (0.0, 0.0)


def test_head_velocity_filter_keeps_the_free_fall_through_an_airborne_spell():
    # Legs still, the IMU reads no specific force for 0.1 s of free fall: the
    # head's velocity at touchdown is -g t, whatever the ground did before.
    gravity = 9.81
    leg = _planar_leg()
    legs = (LegSensors(-0.7, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0),) * 2
    velocity = HeadVelocityFilter(leg, 2.0, gravity)
    for _ in range(100):
        velocity.update(legs, ImuReading(0.0), DT, airborne=True)
    assert velocity.velocity == pytest.approx(-gravity * 0.1, rel=1e-9)
    # The landing: 0.05 s at 3 g of specific force takes 2 g x 0.05 s off the fall.
    for _ in range(50):
        velocity.update(legs, ImuReading(3.0 * gravity), DT)
    expected = -gravity * 0.1 + 2.0 * gravity * 0.05
    assert velocity.velocity == pytest.approx(expected, abs=0.02 * gravity * 0.1)


def _planar_leg():
    from wbr_dyn.model.robot_model import load_robot_model

    return load_robot_model().planar_leg


def test_a_robots_guard_scales_its_margins_with_the_wheel_and_its_look_ahead_with_its_root(
    robot, upkie
):
    """DIABLO keeps the defaults exactly; Upkie (r = 0.05 m of DIABLO's 0.0935 m) gets
    s = 0.535 of each margin and sqrt(s) of the look-ahead, by hand. Its standing range
    leaves 23 mm below its nominal leg, inside DIABLO's 40 mm soft margin: unscaled, the
    guard would stiffen its legs where they stand."""
    assert TravelGuardParameters.for_robot(robot) == TravelGuardParameters()
    scale = 0.05 / 0.0935
    guard = TravelGuardParameters.for_robot(upkie)
    assert guard.soft_margin == pytest.approx(0.04 * scale, rel=1e-9)
    assert guard.hard_margin == pytest.approx(0.015 * scale, rel=1e-9)
    assert guard.preview_time == pytest.approx(0.1 * scale**0.5, rel=1e-9)
    standing = standing_leg_range(upkie)[0]
    assert upkie.nominal_leg_length() - standing < TravelGuardParameters().soft_margin
    assert upkie.nominal_leg_length() - standing > guard.soft_margin
