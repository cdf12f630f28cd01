"""The leg lengths a robot can stand at: its knees' working range, and its hips' too.

:meth:`RobotModel.leg_length_range <wbr_dyn.model.robot_model.RobotModel.leg_length_range>`
is the knee's working range. Standing balanced at a leg length L also puts the
hip at the angle q1(L) of the balanced stance (``static_stance``: the CoM over
the wheels), which must lie within the hip's joint range. On DIABLO
(hips +-2 rad) the whole knee range qualifies; Upkie's hips (+-1.26 rad) reach
their stop at a 0.20 m leg, well above the knee's 0.107 m: a controller that
shortens its legs further drives the hip into its stop, and the body, no
longer held level by the hip, pitches over.

The standing range is the knee's range cut where the balanced stance's hip
comes within ``HIP_MARGIN`` of its stop: the room the balance needs to lean
the carried mass (its lean on a 20 deg ramp is 0.09 rad on Upkie) and to
move the legs under it.
"""

import numpy as np
from scipy.optimize import brentq

from ..exceptions import ParameterError
from .robot_model import RobotModel
from .static_stance import balanced_stance

# [rad] the balanced stance's hip keeps this far inside its joint range
HIP_MARGIN = 0.1
# leg lengths sampled over the knee's range to find where the hip's margin changes sign
SAMPLES = 17


def hip_margin(robot: RobotModel, leg_length: float) -> float:
    """[rad] how far inside its joint range the balanced stance puts the left hip.

    At ``leg_length`` [m], less ``HIP_MARGIN``; negative: beyond it.
    """
    stance = balanced_stance(robot, leg_length)
    q1, _ = robot.leg_configuration(stance.q, "left")
    params = robot.parameters
    return min(q1 - params.hip_lower, params.hip_upper - q1) - HIP_MARGIN


def standing_leg_range(robot: RobotModel) -> tuple[float, float]:
    """(shortest, longest) leg [m] the robot stands at (module doc).

    The knee in its working range and the balanced stance's hip ``HIP_MARGIN``
    inside its joint range. Computed once per robot (kept in ``robot.derived``).

    Raises:
        ParameterError: no length of the knee's range qualifies, or the ones that
            do are not one interval.
    """
    cached = robot.derived.get("standing_leg_range")
    if isinstance(cached, tuple):
        return cached
    shortest, longest = robot.leg_length_range()
    lengths = np.linspace(shortest, longest, SAMPLES)
    margins = [hip_margin(robot, float(length)) for length in lengths]
    inside = [i for i, margin in enumerate(margins) if margin >= 0.0]
    if not inside:
        q1_low = robot.parameters.hip_lower
        raise ParameterError(
            f"{robot.name}: no leg length in [{shortest:.3f}, {longest:.3f}] m puts the "
            f"balanced stance's hip {HIP_MARGIN} rad inside its range [{q1_low:.3f}, "
            f"{robot.parameters.hip_upper:.3f}] rad"
        )
    first, last = inside[0], inside[-1]
    if any(margins[i] < 0.0 for i in range(first, last + 1)):
        raise ParameterError(
            f"{robot.name}: the leg lengths where the hip is inside its range are not one "
            "interval; allowed: a hip range the stance enters and leaves once"
        )
    low, high = float(lengths[first]), float(lengths[last])
    if first > 0:  # the hip's stop cuts the short end: where the margin is zero
        low = _crossing(robot, float(lengths[first - 1]), low)
    if last < SAMPLES - 1:
        high = _crossing(robot, high, float(lengths[last + 1]))
    result = (low, high)
    robot.derived["standing_leg_range"] = result
    return result


def _crossing(robot: RobotModel, a: float, b: float) -> float:
    """[m] the leg length between ``a`` and ``b`` where :func:`hip_margin` is zero.

    Their margins have opposite signs.
    """
    return float(brentq(lambda x: hip_margin(robot, x), a, b, xtol=1e-6))
