"""A soft suspension's self-protection.

Stiff legs near the end stops, a stiff damper after impacts.

A soft suspension lets the legs travel far from their nominal length. At a
knee's end stop the joint limit, not the controller, stops the body, with a
shock the head feels in full; near full extension the knee also loses its
authority over the leg's length. The guard blends the suspension's common
mode towards DIABLO's stiff legs, spring and damper apart:

u = (1 - beta_s) u_spring,soft + beta_s u_spring,stiff
  + (1 - beta_d) u_damper,soft + beta_d u_damper,stiff,

with the spring's blend from the travel left,

beta_s = clip((m_soft - m) / (m_soft - m_hard), 0, 1),
m = min over legs of (margin to the nearer end stop
                      - the leg's rate towards it x t_preview),

the margin looked ahead by ``preview_time`` at the leg's current rate, so
that a leg closing fast on its stop stiffens earlier; and the damper's
blend the larger of beta_s and, with ``impact_damping``, an impact's: 1 for
``hold_time`` after a wheel's estimated normal force exceeds
``impact_share`` times its static load (the force detector's estimate: a
curb's edge or a landing). An impact brakes the legs' travel but does not
pull a deflected leg back with the stiff spring. Each blend follows a
rising target within
``engage_time`` and returns to the soft law at 1 / ``release_time`` per
second: continuous both ways, so the legs' force has no step (bumpless).
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ..exceptions import ParameterError
from ..model.robot_model import RobotModel
from ..validation import require_nonnegative, require_positive
from . import design_rules


@dataclass(frozen=True)
class TravelGuardParameters:
    """Where and how fast a soft suspension falls back to stiff legs (ours).

    Defaults: the blend starts 40 mm from an end stop (a fifth of DIABLO's
    nominal leg) and is full 15 mm from it; a 0.1 s look-ahead (a leg
    closing at 1 m/s, about a 5 cm drop's landing speed, is fully stiff
    115 mm before its stop: the look-ahead is how an impact that threatens
    the stops is seen); the blends engage in 20 ms (fast against a landing's 0.1 s)
    and return in 0.5 s (slow against the 1-1.4 Hz springs of the shipped
    suspensions, so the return does not excite them). The stiff damper on
    the force detector's impacts is off by default: ``studies/guard_impact.toml``
    measures it against the travel guard alone.
    """

    enabled: bool = True
    soft_margin: float = 0.04  # [m] to an end stop where the blend begins
    hard_margin: float = 0.015  # [m] to an end stop where the legs are fully stiff
    preview_time: float = 0.1  # [s] look-ahead of the margin at the leg's rate
    impact_damping: bool = False  # the stiff damper after an impact
    impact_share: float = 6.0  # [-] of a wheel's static load: an impact
    hold_time: float = 0.2  # [s] the stiff damper after an impact
    engage_time: float = 0.02  # [s] from soft to stiff
    release_time: float = 0.5  # [s] from stiff back to soft

    def __post_init__(self) -> None:
        require_positive("soft_margin", self.soft_margin)
        require_nonnegative("hard_margin", self.hard_margin)
        if not self.hard_margin < self.soft_margin:
            raise ParameterError(
                f"hard_margin must be < soft_margin ({self.soft_margin!r} m), "
                f"got {self.hard_margin!r} m"
            )
        require_nonnegative("preview_time", self.preview_time)
        require_positive("impact_share", self.impact_share)
        require_nonnegative("hold_time", self.hold_time)
        require_positive("engage_time", self.engage_time)
        require_positive("release_time", self.release_time)

    @classmethod
    def for_robot(cls, robot: RobotModel) -> "TravelGuardParameters":
        """The defaults for ``robot``: the margins scaled by s, the look-ahead by sqrt(s).

        s = r / r_DIABLO (:mod:`~wbr_dyn.control.design_rules`): a smaller robot's legs
        travel less, and its motions take sqrt(s) of DIABLO's time (times scale as
        sqrt(L / g)), so a margin of DIABLO's size would hold a small robot's legs stiff
        where they stand.
        """
        scale = design_rules.length_scale(robot)
        return cls(
            soft_margin=scale * cls.soft_margin,
            hard_margin=scale * cls.hard_margin,
            preview_time=math.sqrt(scale) * cls.preview_time,
        )


class TravelGuard:
    """reset() and update(lengths, rates, normal_forces, dt) -> (beta_s, beta_d) in [0, 1]."""

    __slots__ = (
        "_longest",
        "_shortest",
        "_since_impact",
        "_static_load",
        "blend",
        "damping_blend",
        "params",
    )

    def __init__(
        self,
        params: TravelGuardParameters,
        leg_length_range: tuple[float, float],
        static_load: float,
    ) -> None:
        """``leg_length_range``.

        (shortest, longest) leg [m] between the end stops; ``static_load``: a wheel's share of the
        carried weight [N].
        """
        shortest, longest = leg_length_range
        if not shortest < longest:
            raise ParameterError(
                f"leg_length_range must be (shortest, longest) with shortest < longest, "
                f"got {leg_length_range!r} m"
            )
        require_positive("static_load", static_load)
        self.params = params
        self._shortest = shortest  # [m]
        self._longest = longest  # [m]
        self._static_load = static_load  # [N]
        self.reset()

    def reset(self) -> None:
        """Soft legs, no impact seen."""
        self.blend = 0.0  # [-] beta_s, the spring's
        self.damping_blend = 0.0  # [-] beta_d, the damper's
        self._since_impact = math.inf  # [s]

    def margin(self, length: float, rate: float) -> float:
        """[m] the leg's looked-ahead distance to the nearer end stop (may be < 0)."""
        ahead = length + rate * self.params.preview_time
        low, high = (ahead, length) if ahead < length else (length, ahead)
        return min(low - self._shortest, self._longest - high)

    def target(self, lengths: Sequence[float], rates: Sequence[float]) -> float:
        """beta_travel of the module doc; non-finite legs are left out."""
        params = self.params
        nearest = math.inf
        for length, rate in zip(lengths, rates, strict=True):
            if math.isfinite(length + rate):
                nearest = min(nearest, self.margin(length, rate))
        if nearest == math.inf:
            return 0.0
        share = (params.soft_margin - nearest) / (params.soft_margin - params.hard_margin)
        return min(max(share, 0.0), 1.0)

    def update(
        self,
        lengths: Sequence[float],
        rates: Sequence[float],
        normal_forces: Sequence[float],
        dt: float,
    ) -> tuple[float, float]:
        """(beta_s, beta_d) after one period of ``dt`` [s].

        Legs' lengths [m] and rates [m/s], wheels' estimated normal forces [N].
        """
        params = self.params
        if not params.enabled:
            self.blend = self.damping_blend = 0.0
            return 0.0, 0.0
        threshold = params.impact_share * self._static_load
        if params.impact_damping and any(
            force > threshold for force in normal_forces if math.isfinite(force)
        ):
            self._since_impact = 0.0
        else:
            self._since_impact += dt
        spring = self.target(lengths, rates)
        damping = 1.0 if self._since_impact <= params.hold_time else spring
        self.blend = self._follow(self.blend, spring, dt)
        self.damping_blend = self._follow(self.damping_blend, damping, dt)
        return self.blend, self.damping_blend

    def _follow(self, blend: float, target: float, dt: float) -> float:
        """``blend`` moved towards ``target`` at the engage and release rates."""
        if target > blend:
            return min(blend + dt / self.params.engage_time, target)
        return max(blend - dt / self.params.release_time, target)
