"""Each run status (``sim.run_status``) on hand-built channels."""

import numpy as np

from sim import run_status
from sim.run_status import (
    FALL_TILT,
    STALL_SHARE,
    body_down,
    crossed,
    drive_status,
    pitched_over,
    stalled,
)
from wbr_dyn.terrain.kinds import StepTerrain

TIME = np.arange(0.0, 3.0, 0.001)  # [s]


def _axle(advance_last_second: float) -> np.ndarray:
    """An axle that stood still, then moved ``advance_last_second`` [m] in the last second."""
    return np.clip(TIME - 2.0, 0.0, 1.0) * advance_last_second


def test_stall_is_less_than_a_tenth_of_the_commanded_distance():
    # 0.5 m/s over the 1 s window: 0.05 m is the edge
    assert STALL_SHARE * 0.5 == 0.05
    assert stalled(TIME, _axle(0.04), 0.5)
    assert not stalled(TIME, _axle(0.06), 0.5)


def test_rolling_back_is_not_advancing():
    assert stalled(TIME, _axle(-0.2), 0.5)
    assert not stalled(TIME, _axle(-0.2), -0.5)  # reversing: back is forward


def test_rocking_against_a_wall_is_not_advancing():
    # back 3 cm and up to the wall again, twice a second: 3 cm of net motion in the
    # window, none beyond where the wall stopped it
    rocking = 0.9 - 0.015 * (1.0 - np.cos(4.0 * np.pi * TIME))
    assert stalled(TIME, rocking, 0.2)


def test_drive_status():
    terrain = StepTerrain(step_height=0.03, top_length=0.5)  # ends at 1.52 m
    command = np.full_like(TIME, 0.5)
    assert drive_status(TIME, 1.6 + _axle(0.0), command, terrain) == "completed"
    assert drive_status(TIME, 0.9 + _axle(0.0), command, terrain) == "stalled"
    assert drive_status(TIME, 0.9 + _axle(0.3), command, terrain) == "stopped-short"
    # never told to move: completed where it stands
    assert drive_status(TIME, _axle(0.0), np.zeros_like(TIME), terrain) == "completed"


def test_a_level_body_beside_a_wall_has_not_fallen():
    corners = np.array([0.30, 0.30, 0.45, 0.45])  # [m] the box, level, its front in a wall
    wall = np.array([0.5, 0.0, 0.5, 0.0])  # a 0.5 m wall under the front corners
    assert not body_down(corners, wall, wheel_ground=0.0, tilt=0.001)
    assert body_down(corners, wall, wheel_ground=0.0, tilt=FALL_TILT + 0.01)


def test_a_body_on_the_ground_under_its_wheels_has_fallen():
    corners = np.array([-0.01, 0.2, -0.01, 0.2])
    assert body_down(corners, np.zeros(4), wheel_ground=0.0, tilt=0.0)
    assert not body_down(corners + 0.02, np.zeros(4), wheel_ground=0.0, tilt=1.0)


def test_crossed_on_both_sides_of_the_terrains_end():
    """Past the last feature by a millimetre crosses; a millimetre short does not."""
    terrain = StepTerrain(step_height=0.03, top_length=0.5)
    assert crossed(terrain.length + 1e-3, terrain)
    assert not crossed(terrain.length - 1e-3, terrain)
    command = np.full_like(TIME, 0.5)
    short = drive_status(TIME, terrain.length - 1e-3 + _axle(0.0), command, terrain)
    assert short == "stalled"


def test_a_pitch_past_max_pitch_either_way_is_a_fall():
    assert pitched_over(0.81, 0.8) and pitched_over(-0.81, 0.8)
    assert not pitched_over(0.79, 0.8) and not pitched_over(-0.79, 0.8)


def test_a_robot_that_drove_far_then_stopped_has_stalled():
    """1 m in the first two seconds, then standing for the last one: its advance in the
    window is zero, whatever it did before."""
    axle = np.clip(TIME, 0.0, 2.0) * 0.5
    assert stalled(TIME, axle, 0.5)
    terrain = StepTerrain(step_height=0.03, top_length=0.5)
    assert drive_status(TIME, axle, np.full_like(TIME, 0.5), terrain) == "stalled"


# A coarse clock (4 samples a second) puts each edge of the stall window on a sample.
COARSE = np.arange(0.0, 3.01, 0.25)  # [s], 0 to 3 s; the window is [2, 3] s


def _coarse(points: dict[float, float]) -> np.ndarray:
    """The axle [m] at each COARSE sample: 0, then the given values from their time on."""
    axle = np.zeros_like(COARSE)
    for start, value in sorted(points.items()):
        axle[start <= COARSE] = value
    return axle


def test_the_window_is_exactly_the_last_second():
    """6 cm gained by the window's first sample (2 s), then standing: no advance in it
    beyond the furthest before; gained at its second sample (2.25 s), an advance."""
    assert stalled(COARSE, _coarse({2.0: 0.06}), 0.5)
    assert not stalled(COARSE, _coarse({2.25: 0.06}), 0.5)


def test_the_furthest_before_counts_up_to_the_windows_first_sample():
    """Furthest at 1.75 s (10 cm), back to 0 at 2 s, 8 cm in the window: not beyond it."""
    assert stalled(COARSE, _coarse({1.75: 0.1, 2.0: 0.0, 2.25: 0.08}), 0.5)


def test_a_lurch_forward_inside_the_window_is_an_advance():
    """10 cm beyond the furthest at the window's second sample, then back: it advanced."""
    assert not stalled(COARSE, _coarse({2.25: 0.1, 2.5: 0.0}), 0.5)


def test_a_run_that_crosses_at_its_last_sample_completed():
    terrain = StepTerrain(step_height=0.03, top_length=0.5)
    axle = _coarse({3.0: terrain.length + 0.01}) + np.where(COARSE < 3.0, 1.0, 0.0)
    command = np.full_like(COARSE, 0.5)
    assert drive_status(COARSE, axle, command, terrain) == "completed"


def test_the_last_non_zero_command_sets_the_direction_and_the_threshold():
    """Forward, then the last command reverses: backing 30 cm is advancing. A command
    that ends on 1 cm/s asks for 1 mm in the window, and 1 cm is more."""
    terrain = StepTerrain(step_height=0.03, top_length=0.5)
    reverse = np.where(COARSE < 2.0, 0.5, -0.5)
    backing = _coarse({0.0: 1.0, 2.5: 0.85, 3.0: 0.7})
    assert drive_status(COARSE, backing, reverse, terrain) == "stopped-short"
    slowing = np.where(COARSE < 2.75, 0.5, np.where(COARSE < 3.0, 0.01, 0.0))
    creeping = _coarse({0.0: 1.0, 2.5: 1.01})
    assert drive_status(COARSE, creeping, slowing, terrain) == "stopped-short"


def test_the_threshold_is_the_share_of_the_distance_covered_in_a_window_of_any_length(
    monkeypatch,
):
    """A 2 s window at 0.5 m/s: the commanded distance is 1 m, its tenth 10 cm; 8 cm in
    the last 2 s is a stall, 12 cm is not."""
    monkeypatch.setattr(run_status, "STALL_WINDOW", 2.0)
    rising = np.clip(TIME - 1.0, 0.0, 2.0) / 2.0  # from 0 at 1 s to 1 at 3 s
    assert stalled(TIME, 0.08 * rising, 0.5)
    assert not stalled(TIME, 0.12 * rising, 0.5)


def test_each_status_edge_is_strict_as_documented():
    """The module says "past", "below" and "less than": a value exactly at an edge is on
    the safe side of it (exact floats, chosen so that every comparison is exact)."""
    terrain = StepTerrain(step_height=0.03, top_length=0.5)
    assert not crossed(terrain.length, terrain)  # at the end is not past it
    assert not pitched_over(0.8, 0.8) and not pitched_over(-0.8, 0.8)
    # an advance of exactly 0.1 x 0.5 m/s x 1 s = 0.05 m is not less than the threshold
    assert not stalled(np.array([0.0, 0.5, 1.0]), np.array([0.0, 0.0, 0.05]), 0.5)
    assert stalled(np.array([0.0, 0.5, 1.0]), np.array([0.0, 0.0, 0.0499]), 0.5)
    # a corner exactly on the ground is not below it, a tilt exactly at FALL_TILT not past it
    level = np.zeros(4)
    assert not body_down(level, level, wheel_ground=0.0, tilt=FALL_TILT + 0.1)
    wall = np.array([0.5, 0.0, 0.5, 0.0])  # under the front corners, above the wheels' ground
    assert not body_down(np.array([0.3, 0.3, 0.45, 0.45]), wall, wheel_ground=0.3, tilt=FALL_TILT)
    # a corner below a wall, exactly at the wheels' ground: not below the ground they stand on
    assert not body_down(np.array([0.3, 0.3, 0.45, 0.45]), wall, wheel_ground=0.3, tilt=0.0)
