"""How still any causal linear estimate from the accelerometer can hold the head in the world.

The hold intent keeps the head at its world height. With perfect actuation
and unlimited travel the head's world error is d - d_hat: the rise of the
wheels' path since the drive started, d = w - w(t_0), minus the
stabilizer's estimate of it. No sensor measures d; the head's accelerometer
measures its second derivative with white noise of ``accelerometer_noise``
sigma per control period T (the leg encoders, which give the head's motion
relative to the wheels, are far less noisy and left out). At ``rate`` the
noise of a sample is sigma_s = sigma sqrt(T rate). The best causal linear
estimate d_hat = F (a + n) on one run, F a filter with the run's whole past
since t_0 (taps f_0..f_{N-1}), minimises the expected squared error over the
measured window W,

    E ||d - F (a + n)||^2 = ||d - F a||^2 + sigma_s^2 sum_k c_k f_k^2,

c_k the samples of W at least k after t_0 (tap k acts on noise only there): a
ridge problem. A bias b that the stabilizer had to learn standing still for
T_s before the drive is known at best to sigma_b = sigma sqrt(T / T_s) (the
mean of T_s / T samples); it reaches the estimate at sample i as
b sum_{k <= i} f_k, which adds sigma_b^2 f^T S f, S_kl = c_max(k, l). Fitted on
the run itself, with perfect legs and no travel limit, the RMSE is a floor
for any linear stabilizer with this accelerometer: with sigma_b = 0 (a
stabilizer that may take the bias as zero, as the simulated sensors have it
by default), and with the bias learnt from the run's own standstill (any
bias, as a real IMU has). A world-frame target below a floor is out of reach
on those terms.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.run_log import RunLog

from ..measure.metrics import logged_window
from ..measure.references import drive_start

DEFAULT_RATE = 100.0  # [Hz]


@dataclass(frozen=True)
class HoldRecord:
    """One run's world-frame z RMSE [m], its own and the floor's, and the noise."""

    name: str
    accelerometer_noise: float  # [m/s^2] sigma per control period
    run_rmse: float  # [m] the run's head against its settled start height
    bound_rmse: float  # [m] the best causal linear estimate's, perfect actuation, bias known
    standstill: float  # [s] T_s, the run's standing before the drive
    calibrated_rmse: float  # [m] the same with the bias learnt over T_s


@dataclass(frozen=True)
class HoldFit:
    """The floor's filter on one run's grid at ``rate``."""

    rise: np.ndarray  # d [m] per grid sample since t_0
    acceleration: np.ndarray  # its second derivative [m/s^2]
    inside: np.ndarray  # bool, the measured window's samples
    taps: np.ndarray  # f_k
    rmse: float  # [m] the expected RMSE over the window, the floor


def hold_fit(
    time: np.ndarray,
    path: np.ndarray,
    window: np.ndarray,
    start: int,
    noise: float,
    rate: float = DEFAULT_RATE,
    bias: float = 0.0,
) -> HoldFit:
    """The module's filter for one run.

    ``time`` [s], the wheels' ``path`` [m] and the measured ``window`` (bool) per sample, the
    drive's ``start`` index, the noise sigma_s [m/s^2] of one sample at ``rate`` [Hz] and the bias's
    uncertainty sigma_b [m/s^2].
    """
    if not (rate > 0.0 and noise >= 0.0 and bias >= 0.0):
        raise ParameterError(
            f"rate must be > 0 and noise and bias >= 0, got {rate!r} Hz, {noise!r}, {bias!r}"
        )
    grid = np.arange(time[start], time[-1], 1.0 / rate)
    inside = np.interp(grid, time, window.astype(float)) > 0.5
    if not inside.any():
        raise ParameterError("no sample of the measured window after the drive's start")
    rise = np.interp(grid, time, path) - np.interp(time[start], time, path)
    acceleration = np.gradient(np.gradient(rise, grid), grid)
    delays = linalg.toeplitz(acceleration, np.zeros(len(grid)))[inside]
    target = rise[inside]
    rows = np.flatnonzero(inside)
    counts = len(rows) - np.searchsorted(rows, np.arange(len(grid)))  # c_k
    weights = noise**2 * counts
    index = np.arange(len(grid))
    spread = bias**2 * counts[np.maximum.outer(index, index)]  # sigma_b^2 S
    normal = delays.T @ delays + np.diag(weights) + spread
    taps = linalg.lstsq(normal, delays.T @ target)[0]
    squared = np.sum((target - delays @ taps) ** 2) + weights @ (taps * taps) + taps @ spread @ taps
    return HoldFit(rise, acceleration, inside, taps, math.sqrt(squared / len(target)))


def hold_record(name: str, log: RunLog, radius: float, rate: float = DEFAULT_RATE) -> HoldRecord:
    """The floor of a logged run with the accelerometer noise its log records.

    Beside the run's own world-frame z RMSE over the measured window.
    """
    found = logged_window(log, radius, ("terrain", "world"))
    if found is None:
        raise ParameterError(f"{name}: the run never reached its terrain")
    window, paths = found
    parameters = log.metadata["parameters"]
    sigma = float(parameters["sensors"]["accelerometer_noise"])
    period = float(parameters["world"]["time_step"])
    start = drive_start(log)
    own = log["head_position"][window, 2] - paths["world"].height[window]
    standstill = float(parameters["scenario"]["stand_time"])
    if not standstill > 0.0:
        raise ParameterError(f"{name}: no standstill before the drive to learn the bias on")
    noise = sigma * math.sqrt(period * rate)
    path = paths["terrain"].height
    known = hold_fit(log.time, path, window, start, noise, rate)
    bias = sigma * math.sqrt(period / standstill)
    learnt = hold_fit(log.time, path, window, start, noise, rate, bias)
    return HoldRecord(
        name, sigma, float(np.sqrt(np.mean(own**2))), known.rmse, standstill, learnt.rmse
    )
