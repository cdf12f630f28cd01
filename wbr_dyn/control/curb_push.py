"""The balance's push through an obstacle, and its refusal when the robot cannot.

The LQR alone holds the wheels against a curb with the torque its clipped
position error gives (about 6 N m of DIABLO's 20 at 0.2 m/s, short of the
8.7 N m a 1 cm curb needs). The push adds integral action where the wheels
are held back, a torque tau_p on both wheels with the lean that holds it,

    theta_p = asin(tau_p / (M g l)),

(the wheels' torque reacts on the carried mass, which holds it by leaning,
``wbr_dyn.model.obstacle_limits``) so that the LQR does not fight it:

- **Held back**: the position error e (wheels behind their reference, in
  the commanded direction) past ``threshold``. The reference waits where
  it is, the command the LQR follows ramps to zero at ``stop_deceleration``
  (and back once free), and tau_p grows at ``rate``. Conditional
  integration: on open ground the error stays within the threshold and the
  balance is the LQR alone.
- **Free**: tau_p decays with ``decay_time``.
- **Anti-windup**: |tau_p| is clamped to the least of the motors' share
  ``max_torque``, the torque the lean ``max_lean`` holds, and the torque
  friction ``friction`` holds at the steepest contact it allows,
  W r mu / sqrt(1 + mu^2). The clamp that acts is the push's limit.
- **Refusal**: within ``AT_LIMIT_SHARE`` of that clamp for ``give_up_time``
  (the obstacle is beyond what the motors, the lean or friction allow), or
  the wheels' odometry ``slip_speed`` past the followed command while the
  push acts (they spin on the edge: friction), the push refuses:
  :attr:`CurbPush.refused` names the limit, tau_p decays, and the balance
  comes to a standstill where it is. The refusal holds until the
  operator's command stops.
"""

import math
from dataclasses import dataclass

from ..exceptions import ParameterError
from ..validation import require_nonnegative, require_positive

# Why the push refused: its log code, by name (0: it has not).
REFUSALS = {"torque": 1.0, "lean": 2.0, "friction": 3.0}
# [-] the share of its clamp past which the push is at its limit
AT_LIMIT_SHARE = 0.9


@dataclass(frozen=True)
class PushParameters:
    """The push's thresholds and limits (``controller.balance.push.*``).

    Off by default: it climbs curbs the LQR alone stalls at, but past the
    friction limit the wheels can slip on the edge, and a slip at the push's
    lean throws the robot about before it stops (docs/mobility.md).
    """

    enabled: bool = False  # [-] push through obstacles at all
    threshold: float = 0.05  # [m] position error past which the wheels are held back
    rate: float = 10.0  # [N m/s] the push's growth while the wheels are held back
    decay_time: float = 0.5  # [s] the push's decay once free
    max_torque: float = 16.0  # [N m] both wheels: the push's share of their motors
    max_lean: float = 0.5  # [rad] the most the push leans the carried mass
    friction: float = 1.0  # [-] the ground friction the push assumes
    give_up_time: float = 1.5  # [s] at its limit before the push refuses
    # [m/s] the wheels' odometry this far past the followed command while they push:
    # they spin on the obstacle (slip), and the push refuses
    slip_speed: float = 1.0
    stop_deceleration: float = 0.5  # [m/s^2] the stop a refusal asks for

    def __post_init__(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ParameterError(f"enabled must be true or false, got {self.enabled!r}")
        for name in (
            "threshold",
            "decay_time",
            "friction",
            "give_up_time",
            "stop_deceleration",
            "slip_speed",
        ):
            require_positive(name, getattr(self, name))
        require_nonnegative("rate", self.rate)
        require_nonnegative("max_torque", self.max_torque)
        if not 0.0 < self.max_lean < 0.5 * math.pi:
            raise ParameterError(f"max_lean must be in (0, pi/2) rad, got {self.max_lean!r}")


class CurbPush:
    """reset() and step(error, direction, dt) -> (tau_p [N m], theta_p [rad]); see the
    module doc."""

    def __init__(self, params: PushParameters, weight: float, wheel_radius: float) -> None:
        """``weight``: W [N] of the whole robot; ``wheel_radius``: r [m]."""
        self.parameters = params
        mu = params.friction
        self._friction_torque = weight * wheel_radius * mu / math.sqrt(1.0 + mu * mu)  # [N m]
        self._sin_lean = math.sin(params.max_lean)
        self.reset()

    def reset(self) -> None:
        """No push, no refusal."""
        self.torque = 0.0  # [N m] tau_p
        self.refused = ""  # the limit that made the push refuse; "" while it has not
        self._at_limit = 0.0  # [s]

    def limit(self, gravity_torque: float) -> tuple[float, str]:
        """(the clamp [N m], the condition that sets it) with the carried mass's
        ``gravity_torque`` M g l [N m]."""
        params = self.parameters
        candidates = (
            (params.max_torque, "torque"),
            (gravity_torque * self._sin_lean, "lean"),
            (self._friction_torque, "friction"),
        )
        return min(candidates)

    def held(self, error: float, direction: float) -> bool:
        """True while the wheels are held back: the error ``error`` [m] past the
        threshold against the command's ``direction`` (its sign, 0: none)."""
        params = self.parameters
        return (
            params.enabled
            and direction != 0.0
            and not self.refused
            and -direction * error > params.threshold
        )

    def slipped(self, speed_error: float, direction: float) -> bool:
        """Note a slip, and refuse: the wheels' odometry ``speed_error`` [m/s] past the
        followed command in the push's ``direction`` by more than ``slip_speed`` while
        the push acts. True if the push refused for it now."""
        slip = direction * speed_error > self.parameters.slip_speed
        if self.refused or self.torque == 0.0 or not slip:
            return False
        self.refused = "friction"
        return True

    def step(
        self, held: bool, direction: float, gravity_torque: float, dt: float
    ) -> tuple[float, float]:
        """One period of ``dt`` [s]: the push (tau_p [N m], theta_p [rad]).

        Args:
            held: the wheels are held back (:meth:`held`).
            direction: the sign of the operator's speed command (0: none).
            gravity_torque: M g l [N m] of the carried mass at the present leg length.
            dt: the period [s].
        """
        params = self.parameters
        if self.refused and direction == 0.0:
            self.refused = ""  # the operator stopped: the next command may try again
        if held and not self.refused:
            self.torque += direction * params.rate * dt
        else:
            self.torque *= max(1.0 - dt / params.decay_time, 0.0)
        clamp, name = self.limit(gravity_torque)
        if abs(self.torque) >= clamp:
            self.torque = math.copysign(clamp, self.torque)
        # At the limit: within AT_LIMIT_SHARE of it (the hold toggles as the wheels creep).
        if abs(self.torque) >= AT_LIMIT_SHARE * clamp:
            self._at_limit += dt
            if self._at_limit >= params.give_up_time and not self.refused:
                self.refused = name
        else:
            self._at_limit = 0.0
        return self.torque, math.asin(max(min(self.torque / gravity_torque, 1.0), -1.0))
