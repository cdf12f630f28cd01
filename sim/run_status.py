"""A run's status, each defined here and only here.

- ``completed``: the run lasted its whole duration, or arrived
  (``scenario.extra_time``), and, if it was told to drive (a non-zero speed
  command at some step), its wheel axle ended past the terrain's end
  (:func:`crossed`). A run never told to drive completes where it stands.
- ``stalled``: told to drive, it did not cross, and in its last
  ``STALL_WINDOW`` [s] its axle got, in the commanded direction, less than
  ``STALL_SHARE`` of the distance the commanded speed covers in that time
  beyond the furthest it had been before (:func:`stalled`). A robot rocking
  against a wall, or rolling back from it, has not advanced.
- ``stopped-short``: told to drive, it did not cross, and it was still
  advancing when its time ran out (too slow, or too short a duration).
- ``fell``: the body's pitch past ``max_pitch`` either way (:func:`pitched_over`),
  or a corner of the body box
  below the terrain while the body is tilted past ``FALL_TILT`` or the
  corner is below the ground the wheels stand on (:func:`body_down`). A
  level body that touches a wall beside it has not fallen.
- ``diverged``: a non-finite state.
- ``interrupted``: Ctrl-C.

The last three end a run early; the log is kept whatever the status.
"""

import math

import numpy as np

from wbr_dyn.terrain.kinds import Terrain

# A run that did not cross its terrain stalled if its axle advanced less than this
# share of the commanded speed's distance over the last window [-], [s].
STALL_SHARE = 0.1
STALL_WINDOW = 1.0
# [rad] a body tilted past this with a corner below the terrain has fallen
FALL_TILT = 0.5


def crossed(axle_x: float, terrain: Terrain) -> bool:
    """The wheel axle at ``axle_x`` [m] is past the terrain's last feature."""
    return axle_x > terrain.length


def stalled(time: np.ndarray, axle_x: np.ndarray, speed: float) -> bool:
    """True if the axle stopped making way in the last ``STALL_WINDOW`` [s].

    It got less than ``STALL_SHARE`` x |speed| x ``STALL_WINDOW`` [m] further, in the
    direction of ``speed`` [m/s], than the furthest it had been before (``axle_x`` [m]
    at ``time`` [s]).
    """
    start = int(np.searchsorted(time, time[-1] - STALL_WINDOW))
    along = math.copysign(1.0, speed) * np.asarray(axle_x, dtype=float)
    advance = float(np.max(along[start:]) - np.max(along[: start + 1]))
    return advance < STALL_SHARE * abs(speed) * STALL_WINDOW


def drive_status(
    time: np.ndarray, axle_x: np.ndarray, speed_command: np.ndarray, terrain: Terrain
) -> str:
    """The status of a run that lasted its whole duration.

    ``completed``, ``stalled`` or ``stopped-short`` (module doc), from its channels ``time`` [s],
    ``axle_x`` [m] and ``speed_command`` [m/s].
    """
    if not len(time) or not np.any(speed_command != 0.0):
        return "completed"
    if crossed(float(axle_x[-1]), terrain):
        return "completed"
    speed = float(speed_command[np.flatnonzero(speed_command)[-1]])
    return "stalled" if stalled(time, axle_x, speed) else "stopped-short"


def pitched_over(pitch: float, max_pitch: float) -> bool:
    """The body's ``pitch`` [rad] past ``max_pitch`` [rad], forward or backward."""
    return abs(pitch) > max_pitch


def body_down(
    corner_heights: np.ndarray,
    ground_at_corners: np.ndarray,
    wheel_ground: float,
    tilt: float,
) -> bool:
    """A fall by the body box (module doc).

    Args:
        corner_heights: z [m] of the box's corners.
        ground_at_corners: the terrain's height [m] under each corner.
        wheel_ground: the higher of the terrain's heights [m] under the two wheels.
        tilt: the body's tilt [rad], its z axis from the vertical.
    """
    below = corner_heights < ground_at_corners
    if not np.any(below):
        return False
    return tilt > FALL_TILT or bool(np.any(corner_heights[below] < wheel_ground))
