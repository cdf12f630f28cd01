"""The balance's push through an obstacle, and its refusal when the robot cannot.

The LQR alone holds the wheels against a curb with the torque its clipped
position error gives (about 6 N m of DIABLO's 20 at 0.2 m/s, short of the
8.7 N m a 1 cm curb needs). The push adds integral action where the wheels
are held back, a torque tau_p on both wheels with the lean that holds it,

    theta_p = asin(tau_p / (M g l)),

(the wheels' torque reacts on the carried mass, which holds it by leaning,
``wbr_dyn.model.obstacle_limits``) so that the LQR does not fight it:

- **Held back**: the position error e (wheels behind their reference, in
  the commanded direction) past ``threshold`` with the wheels all but
  stopped (``stopped_speed``). The reference waits where
  it is, the command the LQR follows ramps to zero at ``stop_deceleration``
  (and back once free), and tau_p grows at ``rate``. Conditional
  integration: on open ground the error stays within the threshold and the
  balance is the LQR alone.
- **Off pace**: the wheels roll, but ``lag_threshold`` or more from their
  reference and away from it (behind and slower than the command up a
  ramp, ahead and faster down one). The LQR holds a grade only through its
  position error: at rest its torque is S e, with S = k_x / (1 + k_theta /
  (M g l)) (DIABLO: about 10 N m per metre, so 2.6 N m at 0.25 m, where a
  10 deg ramp asks for 3.4 N m). tau_p moves towards the torque the ground
  resists with (``estimation.ground_resistance``), only the way that brings
  the wheels back: up at ``rate``, down with ``decay_time``.
- **Free**: tau_p decays with ``decay_time`` towards that resistance, never
  above tau_p: a push that got the wheels rolling up a ramp's foot stays for
  the climb, and one that got them over a curb lets go. A refused push
  decays to zero, and so does one facing a resistance within
  ``AT_LIMIT_SHARE`` of its limit (a face too steep to hold on to: the
  wheels roll back off it and the push starts again, or refuses, held).
- **Anti-windup**: |tau_p| is clamped to the least of the motors' share
  ``max_torque``, the torque the lean ``max_lean`` holds, and the torque
  friction ``friction`` holds at the steepest contact it allows,
  W r mu / sqrt(1 + mu^2). The clamp that acts is the push's limit.
- **What the robot does, not what the model says**: theta_p comes from the
  model's M g l. A body heavier than the model (a payload) leans further
  than theta_p to hold tau_p, and the wheels then apply more than tau_p
  (held still, tau = M' g l sin(theta)). So tau_p also stops growing, and
  counts as at its limit, when the wheels' applied torque reaches the
  least of ``max_torque`` and the friction torque, or the measured lean
  reaches ``max_lean``.
- **Refusal**: within ``AT_LIMIT_SHARE`` of a limit for ``give_up_time``
  (the obstacle is beyond what the motors, the lean or friction allow), or
  the wheels' odometry ``slip_speed`` past the robot's speed (the IMU's,
  ``estimation.ground_speed``) for ``slip_time`` while the push acts (they
  spin on the edge: friction), the push refuses:
  :attr:`CurbPush.refused` names the limit, tau_p decays, and the balance
  comes to a standstill where it is (the lean held while the wheels stay
  stopped, the LQR's once they roll). The refusal holds until the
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
# [s] a refused push hands the wheels back to the LQR below this many seconds of its rate
RELEASE_SHARE = 0.05


def blocked_torque(
    push_torque: float, push_lean: float, lean: float, lean_rate: float, gains: tuple
) -> float:
    """[N m] both wheels' torque that holds the lean against an obstacle.

    The push plus a PD on the lean, tau = tau_p + k (theta - theta_p) + d thetad, with
    ``gains`` = (k, d).

    With the wheels held, the carried mass is an inverted pendulum on the axle,
    I thetadd = M g l theta - tau; :func:`blocked_gains` place its mode. Unlike the
    LQR it reads no wheel speed: a wheel that slips on the edge does not pull
    the torque away from the lean.
    """
    stiffness, damping = gains
    return push_torque + stiffness * (lean - push_lean) + damping * lean_rate


def blocked_gains(gravity_torque: float, inertia: float, frequency: float, damping_ratio: float):
    """(k [N m/rad], d [N m s/rad]) of :func:`blocked_torque`.

    The pendulum's mode at ``frequency`` [rad/s] and ``damping_ratio``, k = M g l + I w^2, d = 2
    zeta I w, with ``gravity_torque`` M g l [N m] and ``inertia`` I [kg m^2] about the axle.
    """
    return (
        gravity_torque + inertia * frequency * frequency,
        2.0 * damping_ratio * inertia * frequency,
    )


@dataclass(frozen=True)
class PushParameters:
    """The push's thresholds and limits (``controller.balance.push.*``).

    On by default; it acts only where the wheels stop behind their reference,
    so on open ground the balance is the LQR alone (docs/mobility.md).
    """

    enabled: bool = True  # [-] push through obstacles at all
    threshold: float = 0.05  # [m] position error past which the wheels are held back
    stopped_speed: float = 0.05  # [m/s] ... when they have all but stopped
    # [m] position error past which rolling wheels are off pace (5/6 of the balance's
    # position_error_limit: the LQR's position error all but spent on a grade)
    lag_threshold: float = 0.25
    rate: float = 10.0  # [N m/s] the push's growth while the wheels are held back
    decay_time: float = 0.5  # [s] the push's decay once free
    max_torque: float = 16.0  # [N m] both wheels: the push's share of their motors
    max_lean: float = 0.5  # [rad] the most the push leans the carried mass
    friction: float = 1.0  # [-] the ground friction the push assumes
    give_up_time: float = 1.5  # [s] at its limit before the push refuses
    # [m/s] the wheels' odometry this far past the robot's speed while they push:
    # they spin on the obstacle (slip), and the push refuses
    slip_speed: float = 1.0
    slip_time: float = 0.02  # [s] ... for this long
    stop_deceleration: float = 0.5  # [m/s^2] the stop a refusal asks for
    blocked_frequency: float = 8.0  # [rad/s] the lean's mode while the wheels are held
    blocked_damping_ratio: float = 0.7  # [-]

    def __post_init__(self) -> None:
        if not isinstance(self.enabled, bool):
            raise ParameterError(f"enabled must be true or false, got {self.enabled!r}")
        for name in (
            "threshold",
            "lag_threshold",
            "stopped_speed",
            "decay_time",
            "friction",
            "give_up_time",
            "stop_deceleration",
            "slip_speed",
            "slip_time",
            "blocked_frequency",
            "blocked_damping_ratio",
        ):
            require_positive(name, getattr(self, name))
        require_nonnegative("rate", self.rate)
        require_nonnegative("max_torque", self.max_torque)
        if not 0.0 < self.max_lean < 0.5 * math.pi:
            raise ParameterError(f"max_lean must be in (0, pi/2) rad, got {self.max_lean!r}")


class CurbPush:
    """reset() and step(held, direction, ...) -> (tau_p [N m], theta_p [rad]).

    See the module doc.
    """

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
        self.holding = False  # the wheels are held back (hysteresis of :meth:`held`)
        self.rolling = False  # the wheels roll faster than stopped_speed (:meth:`held`)
        self.pace = 0.0  # the torque's sign that brings wheels off pace back (:meth:`off_pace`)
        self._at_limit = 0.0  # [s]
        self._slipping = 0.0  # [s]

    def applied_limit(self) -> tuple[float, str]:
        """The most both wheels may apply while they push [N m], and the limit that sets it.

        The least of the motors' share ``max_torque`` and the friction torque: unlike
        :meth:`limit` it does not depend on the model's mass.
        """
        return min((self.parameters.max_torque, "torque"), (self._friction_torque, "friction"))

    def limit(self, gravity_torque: float) -> tuple[float, str]:
        """The push's clamp with the carried mass's ``gravity_torque`` M g l [N m].

        Returns:
            (the clamp [N m], the condition that sets it).
        """
        params = self.parameters
        candidates = (
            (params.max_torque, "torque"),
            (gravity_torque * self._sin_lean, "lean"),
            (self._friction_torque, "friction"),
        )
        return min(candidates)

    def held(self, error: float, speed: float, direction: float) -> bool:
        """Whether the wheels are held back.

        From when they are ``threshold`` behind their reference (``error`` [m]) and all but stopped
        (``speed`` [m/s] below ``stopped_speed`` in the command's ``direction``, its sign, 0: none)
        until they have made up half of it (the reference waits), or roll back off the obstacle
        faster than ``stopped_speed``. Wheels that lag but roll (a ramp, a wave) are not held.
        """
        params = self.parameters
        behind = -direction * error
        self.rolling = abs(speed) > params.stopped_speed
        if not params.enabled or direction == 0.0 or self.refused:
            self.holding = False
        elif self.holding:  # until made up, or rolling back off the obstacle
            self.holding = (
                behind > 0.5 * params.threshold and direction * speed > -params.stopped_speed
            )
        else:
            self.holding = behind > params.threshold and direction * speed < params.stopped_speed
        return self.holding

    def off_pace(self, error: float, speed: float, command: float) -> float:
        """Which way the wheels fall off their reference's pace: +1, -1, or 0 if they do not.

        They roll ``lag_threshold`` or more from their reference (``error`` [m], as :meth:`held`'s:
        negative behind) and away from it: slower than the ``command`` [m/s] while behind (a ramp
        up), faster while ahead (a ramp down). The sign is the torque's that brings them back.
        Wheels already on their way back are on pace.
        """
        params = self.parameters
        away = error * (speed - command) > 0.0
        off = params.enabled and not self.refused and abs(error) > params.lag_threshold and away
        self.pace = (-1.0 if error > 0.0 else 1.0) if off else 0.0
        return self.pace

    @property
    def blocked(self) -> bool:
        """The balance holds the lean against the obstacle (:func:`blocked_torque`).

        While held back, and after a refusal, while the wheels stay stopped, until the push has
        decayed to ``RELEASE_SHARE`` of its rate's second. Wheels that roll after a refusal are the
        LQR's to stop: the lean's hold reads no speed and would let them run.
        """
        return self.holding or (
            bool(self.refused)
            and not self.rolling
            and abs(self.torque) > RELEASE_SHARE * self.parameters.rate
        )

    def slipped(self, speed_error: float, direction: float, dt: float) -> bool:
        """Note a slip, and refuse.

        The wheels' odometry ``speed_error`` [m/s] past the robot's speed in the push's
        ``direction`` by more than ``slip_speed`` for ``slip_time`` while the push acts (a wheel's
        bounce on the edge is shorter). True if the push refused for it now.
        """
        params = self.parameters
        slip = direction * speed_error > params.slip_speed
        if self.refused or self.torque == 0.0 or not slip:
            self._slipping = 0.0
            return False
        self._slipping += dt
        if self._slipping < params.slip_time:
            return False
        self.refused = "friction"
        return True

    def step(
        self,
        held: bool,
        direction: float,
        gravity_torque: float,
        applied: tuple[float, float],
        resistance: float,
        dt: float,
    ) -> tuple[float, float]:
        """One period of ``dt`` [s]: the push (tau_p [N m], theta_p [rad]).

        Args:
            held: the wheels are held back (:meth:`held`).
            direction: the sign of the operator's speed command (0: none).
            gravity_torque: M g l [N m] of the carried mass at the present leg length.
            applied: (both wheels' torque [N m] the balance applied last period, the measured
                lean [rad]): tau_p stops growing at :meth:`applied_limit` or ``max_lean``.
            resistance: the torque [N m] the ground resists the wheels with (positive against
                forward motion): a free push decays towards it, between 0 and tau_p, and one off
                pace moves towards it; one within ``AT_LIMIT_SHARE`` of the clamp or past it is
                more than the push holds for long, and counts as none.
            dt: the period [s].
        """
        params = self.parameters
        if self.refused and direction == 0.0:
            self.refused = ""  # the operator stopped: the next command may try again
        applied_torque, lean = applied
        applied_clamp, applied_name = self.applied_limit()
        torque_share = abs(applied_torque) / applied_clamp if applied_clamp > 0.0 else math.inf
        lean_share = abs(lean) / params.max_lean
        room = torque_share < 1.0 and lean_share < 1.0
        clamp, name = self.limit(gravity_torque)
        if abs(resistance) >= AT_LIMIT_SHARE * clamp:
            resistance = 0.0  # more than the push holds for long: nothing to hold on to
        if held and not self.refused:
            if room:
                self.torque += direction * params.rate * dt
        elif self.pace and not self.refused:  # off pace: towards the resistance, its way only
            pace = self.pace
            target = pace * max(pace * resistance, 0.0)
            torque = self.torque
            if pace * (target - torque) > 0.0:
                self.torque = torque + pace * min(pace * (target - torque), params.rate * dt)
            else:
                self.torque = target + (torque - target) * max(1.0 - dt / params.decay_time, 0.0)
        else:
            torque = self.torque
            floor = 0.0
            if not self.refused and torque != 0.0:
                sign = 1.0 if torque > 0.0 else -1.0
                floor = sign * min(max(sign * resistance, 0.0), sign * torque)
            self.torque = floor + (torque - floor) * max(1.0 - dt / params.decay_time, 0.0)
        if abs(self.torque) >= clamp:
            self.torque = math.copysign(clamp, self.torque)
        # The nearest limit, as a share of it (the hold toggles as the wheels creep).
        share, name = max(
            (abs(self.torque) / clamp if clamp > 0.0 else math.inf, name),
            (torque_share, applied_name),
            (lean_share, "lean"),
        )
        if held and share >= AT_LIMIT_SHARE:
            self._at_limit += dt
            if self._at_limit >= params.give_up_time and not self.refused:
                self.refused = name
        else:
            self._at_limit = 0.0
        return self.torque, math.asin(max(min(self.torque / gravity_torque, 1.0), -1.0))
