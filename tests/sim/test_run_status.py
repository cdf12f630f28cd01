"""Each run status (``sim.run_status``) on hand-built channels."""

import numpy as np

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
