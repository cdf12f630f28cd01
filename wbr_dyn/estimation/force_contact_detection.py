"""Contact detection from the estimated normal force on the wheel, with hysteresis.

An alternative to Table I's acceleration rules. The ground's normal force
on the wheel, estimated from the leg and the wheel's Newton equation
(``leg_sensing``), is the wheel's share of the weight on the ground and zero
in the air. It is low-passed, and the decision switches to "off the ground"
when it stays below ``off_force`` for ``off_confirm_time``, back "on" when
it stays above ``on_force`` for ``on_confirm_time``. The gap between the
two thresholds is the hysteresis. A NaN or infinite sample is ignored.

The defaults follow the wheel's contact: a wheel that touches down bounces
on its tyre (m_w = 2.95 kg on 1e5 N/m: 29 Hz, contacts of 10-20 ms), so the
filter passes 80 Hz and a verdict needs only 2-3 ms to stand; while
driving the paper's terrains the estimated force never drops below 77 N,
three times the lift-off threshold, so the fast filter cries no lift-off.
"""

import math
from dataclasses import dataclass

from ..exceptions import ParameterError
from ..validation import require_finite, require_nonnegative
from .low_pass_filter import LowPassFilter


@dataclass(frozen=True)
class ForceContactParameters:
    """Thresholds and timing of the force-based detector (per leg)."""

    off_force: float = 25.0  # [N] below it (filtered) the wheel counts as lifting off
    on_force: float = 50.0  # [N] above it the wheel counts as touching down
    filter_cutoff: float = 80.0  # [Hz] first-order low-pass on the normal force
    off_confirm_time: float = 0.003  # [s]
    on_confirm_time: float = 0.002  # [s]
    wheel_mass: float = 0.0  # [kg] m_w of the normal force (the robot's, from for_robot)

    def __post_init__(self) -> None:
        require_nonnegative("wheel_mass", self.wheel_mass)
        require_finite("off_force", self.off_force)
        require_finite("on_force", self.on_force)
        if not self.off_force < self.on_force:
            raise ParameterError(
                "off_force must be below on_force (hysteresis), "
                f"got {self.off_force} and {self.on_force} N"
            )
        require_nonnegative("filter_cutoff", self.filter_cutoff)
        require_nonnegative("off_confirm_time", self.off_confirm_time)
        require_nonnegative("on_confirm_time", self.on_confirm_time)


class ForceContactDetector:
    """step(normal_force, dt) -> on the ground, for one leg."""

    __slots__ = ("_filter", "_pending", "on_ground", "parameters")

    def __init__(self, parameters: ForceContactParameters | None = None) -> None:
        self.parameters = parameters or ForceContactParameters()
        self._filter = LowPassFilter(self.parameters.filter_cutoff)
        self.reset()

    def reset(self) -> None:
        """On the ground, filter empty."""
        self._filter.reset()
        self._pending = 0.0
        self.on_ground = True

    def step(self, normal_force: float, dt: float) -> bool:
        """Update with one normal force [N] sample ``dt`` [s] after the last."""
        if not math.isfinite(normal_force):
            return self.on_ground
        force = self._filter.update(normal_force, dt)
        params = self.parameters
        if self.on_ground:
            wants_change, confirm = force < params.off_force, params.off_confirm_time
        else:
            wants_change, confirm = force > params.on_force, params.on_confirm_time
        if not wants_change:
            self._pending = 0.0
            return self.on_ground
        self._pending += dt
        if self._pending >= confirm - 1e-12:
            self.on_ground = not self.on_ground
            self._pending = 0.0
        return self.on_ground
