"""First-order low-pass filter on a scalar signal, for the 1 kHz loop."""

import math

from ..validation import require_nonnegative


class LowPassFilter:
    """y[k] = y[k-1] + alpha (x[k] - y[k-1]), alpha = dt / (tau + dt).

    The backward-Euler discretisation of tau dy/dt = x - y, tau = 1 / (2 pi f_c),
    exact in steady state and stable for any dt > 0. A cutoff of 0 disables the
    filter (y = x). The first sample initialises the output.
    """

    __slots__ = ("_time_constant", "value")

    def __init__(self, cutoff_frequency: float) -> None:
        require_nonnegative("cutoff_frequency [Hz]", cutoff_frequency)
        self._time_constant = 1.0 / (2.0 * math.pi * cutoff_frequency) if cutoff_frequency else 0.0
        self.value: float | None = None

    def reset(self) -> None:
        """Forget the past: the next sample initialises the output."""
        self.value = None

    def update(self, sample: float, dt: float) -> float:
        """Filter one sample taken ``dt`` [s] after the previous one."""
        if self.value is None or self._time_constant == 0.0:
            self.value = sample
        else:
            self.value += dt / (self._time_constant + dt) * (sample - self.value)
        return self.value
