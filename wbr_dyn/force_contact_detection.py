"""Contact detection from the estimated support force, with hysteresis.

An alternative to Table I's acceleration rules. The planar estimator's
support force through the leg (``contact_force_estimator``) is about the
carried weight per leg while the wheel is on the ground, and turns negative
when it hangs in the air (the leg then holds the wheel up: about -m_w g).
The force is low-passed, and the decision switches to "off the ground" when
it stays below ``off_force`` for ``off_confirm_time``, back "on" when it
stays above ``on_force`` for ``on_confirm_time``. The gap between the two
thresholds is the hysteresis. A NaN or infinite sample is ignored.
"""

import math
from dataclasses import dataclass

from .exceptions import ParameterError
from .low_pass_filter import LowPassFilter
from .validation import require_finite, require_nonnegative


@dataclass(frozen=True)
class ForceContactParameters:
    """Thresholds and timing of the force-based detector (per leg)."""

    off_force: float = 15.0  # [N] below it (filtered) the wheel counts as lifting off
    on_force: float = 35.0  # [N] above it the wheel counts as touching down
    filter_cutoff: float = 30.0  # [Hz] first-order low-pass on the support force
    off_confirm_time: float = 0.005  # [s]
    on_confirm_time: float = 0.01  # [s]

    def __post_init__(self) -> None:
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
    """step(support_force, dt) -> on the ground, for one leg."""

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

    def step(self, support_force: float, dt: float) -> bool:
        """Update with one support force [N] sample ``dt`` [s] after the last."""
        if not math.isfinite(support_force):
            return self.on_ground
        force = self._filter.update(support_force, dt)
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
