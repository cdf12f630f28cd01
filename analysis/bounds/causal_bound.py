"""How close any causal, linear controller can come to a head reference.

A head stabilizer without terrain preview only knows the terrain where its
wheels have already been. With perfect actuation, the best such controller
makes the head's height some causal linear filter of the wheels' path w
(the baseline's rigid legs make it w itself). The reference is a fixed
signal, so the best filter over a set of runs is a least-squares problem:

    minimise  sum over runs of ||r - H w||^2 / ||r - w||^2,
    (H w)[n] = sum_{k=0}^{N-1} h_k w[n - k],

over the taps h of a finite impulse response with ``memory`` seconds of past,
one filter for all runs (one gain set, as the reproduction uses) or one per
run (a filter fitted to each terrain, a looser bound). Normalising by the
baseline's error weighs the runs equally. A third figure, not a bound,
shows how much of the bound on a run comes from having fitted on it: the
filter fitted on all the other runs, applied to this one (held out; none
with a single run), one design that has not seen the run. The bound's RMSE
is a floor: no
causal linear map from the wheels' path to the head does better on these
runs, whatever the robot's dynamics, so an improvement target above it is
out of reach for any suspension without preview.

The fit is at ``rate`` [Hz] (the signals are resampled to it), which bounds
the filter's bandwidth at rate / 2, far above the head's.
"""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.exceptions import ParameterError

DEFAULT_MEMORY = 2.0  # [s] of the wheels' past the filter may use
DEFAULT_RATE = 100.0  # [Hz]


@dataclass(frozen=True)
class BoundSignals:
    """One run: sample times [s], the wheels' path and the reference [m], the window."""

    name: str
    time: np.ndarray
    wheel_path: np.ndarray  # the head of a rigid robot (the ``terrain`` reference)
    reference: np.ndarray
    window: np.ndarray  # bool, the measured samples


@dataclass(frozen=True)
class CausalBound:
    """Baseline RMSE and the best causal filter's RMSE [m] of one run."""

    name: str
    baseline_rmse: float
    joint_rmse: float  # one filter for all runs
    own_rmse: float  # a filter for this run alone
    held_out_rmse: float  # the filter fitted on the other runs (NaN with one run)

    @property
    def joint_improvement(self) -> float:
        """[%] the best one-gain-set improvement over the baseline."""
        return 100.0 * (1.0 - self.joint_rmse / self.baseline_rmse)

    @property
    def own_improvement(self) -> float:
        """[%] the best per-run improvement over the baseline."""
        return 100.0 * (1.0 - self.own_rmse / self.baseline_rmse)

    @property
    def held_out_improvement(self) -> float:
        """[%] the other runs' filter's improvement over the baseline (NaN with one run)."""
        return 100.0 * (1.0 - self.held_out_rmse / self.baseline_rmse)


def _resampled(signals: BoundSignals, rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    time = np.asarray(signals.time, dtype=float)
    grid = np.arange(time[0], time[-1], 1.0 / rate)
    wheel = np.interp(grid, time, signals.wheel_path)
    reference = np.interp(grid, time, signals.reference)
    window = np.interp(grid, time, np.asarray(signals.window, dtype=float)) > 0.5
    return wheel, reference, window


def _delays(wheel: np.ndarray, taps: int) -> np.ndarray:
    """Columns w[n - k], k = 0..taps-1, the path held at its first value before it."""
    padded = np.concatenate([np.full(taps - 1, wheel[0]), wheel])
    view = np.lib.stride_tricks.sliding_window_view(padded, taps)
    return view[:, ::-1]


def causal_bounds(
    runs: list[BoundSignals], memory: float = DEFAULT_MEMORY, rate: float = DEFAULT_RATE
) -> list[CausalBound]:
    """The module's bound for every run, in order."""
    if not runs:
        raise ParameterError("causal_bounds needs at least one run")
    if not (memory > 0.0 and rate > 0.0):
        raise ParameterError(f"memory and rate must be > 0, got {memory!r} s and {rate!r} Hz")
    taps = max(1, round(memory * rate))
    systems = []
    for run in runs:
        wheel, reference, window = _resampled(run, rate)
        if np.count_nonzero(window) <= taps:
            raise ParameterError(
                f"run {run.name!r}: {np.count_nonzero(window)} samples in the window at "
                f"{rate:g} Hz, need more than the filter's {taps} taps"
            )
        baseline = float(np.sqrt(np.mean((wheel - reference)[window] ** 2)))
        if not baseline > 0.0:
            raise ParameterError(f"run {run.name!r}: the baseline already meets the reference")
        systems.append((_delays(wheel, taps)[window], reference[window], baseline))
    joint = _fit(systems)
    bounds = []
    for index, (run, (a, r, b)) in enumerate(zip(runs, systems, strict=True)):
        own = np.linalg.lstsq(a, r, rcond=None)[0]
        joint_rmse, own_rmse = (_rmse(a, r, h) for h in (joint, own))
        others = systems[:index] + systems[index + 1 :]
        held_out = _rmse(a, r, _fit(others)) if others else float("nan")
        bounds.append(CausalBound(run.name, b, joint_rmse, own_rmse, held_out))
    return bounds


def _fit(systems: list[tuple[np.ndarray, np.ndarray, float]]) -> np.ndarray:
    """The taps of one filter for all ``systems``, each weighed by its baseline's error."""
    stacked = np.vstack([a / b for a, _, b in systems])
    target = np.concatenate([r / b for _, r, b in systems])
    return np.linalg.lstsq(stacked, target, rcond=None)[0]


def _rmse(delays: np.ndarray, reference: np.ndarray, taps: np.ndarray) -> float:
    return float(np.sqrt(np.mean((delays @ taps - reference) ** 2)))
