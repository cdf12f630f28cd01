"""What the head's height is measured against, from the terrain and the run's start.

The paper reports MAE, RMSE and peak-to-peak of the head's height and
vertical velocity but never says against what. Three explicit references,
all from the terrain's exact height function and the run's own start:

- ``world``: the settled initial head height, a constant (the paper speaks of
  head height "in the world frame"); the velocity reference is zero.
- ``terrain``: the head of a rigid robot with constant leg length rolling over
  the terrain: the settled head height plus the rise of the wheel centre's
  path, the envelope of a wheel of radius r rolling on the profile (not the
  raw profile), along the robot's own forward position.
- ``lowpass`` (primary): ``terrain`` through a zero-phase second-order
  Butterworth low-pass (``DEFAULT_CUTOFF``): follow slow terrain, reject fast.

**The primary reference is ``lowpass``**, chosen on physical grounds before
looking at results: a robot with finite leg travel cannot keep its head at
a world-constant height over a terrain that rises by more than its travel
(the slope's top is 53 mm up and stays there), so a constant reference mostly
measures the terrain, not the controller; and following the terrain rigidly
is what the baseline already does. A head stabilizer should follow the
terrain's slow changes and reject its fast ones. The cutoff, 0.5 Hz (2 m of
terrain at 0.5 m/s), sits below the leg's own vertical mode (3.1 Hz) and the
paper's "high-frequency" rugged ground (3.3 knots per second), and above the
slope's 2.6 s plateau.
"""

from dataclasses import dataclass

import numpy as np

from wbr_dyn.control.wiener_target import REFERENCE_CUTOFF
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

REFERENCES = ("lowpass", "world", "terrain")
PRIMARY_REFERENCE = "lowpass"
DEFAULT_CUTOFF = REFERENCE_CUTOFF  # [Hz]
_ENVELOPE_SAMPLES = 1001  # contact points tried across the wheel's width


@dataclass(frozen=True)
class HeadReference:
    """Reference height [m] and vertical velocity [m/s] at each sample of a run."""

    name: str
    height: np.ndarray
    velocity: np.ndarray


def wheel_envelope(terrain: Terrain, x: np.ndarray, radius: float, y: float = 0.0) -> np.ndarray:
    """Height [m] of the centre of a wheel of ``radius`` resting on the terrain at ``x``.

    z_c(x) = max over |d| <= r of h(x + d) + sqrt(r^2 - d^2), over
    ``_ENVELOPE_SAMPLES`` contact offsets (spacing dd = 2 r / 1000), on a grid
    of spacing dd in x, interpolated linearly. Grid and offsets share the
    spacing, so the terrain is sampled once, every offset of every grid point
    is one of its samples, and the maximum is a running max-plus over the
    offsets. Errors: below r dd^2 / 8 on smooth ground, up to |d| dd /
    (2 sqrt(r^2 - d^2)) where the wheel rests on a corner at offset d (0.05
    mm for the DIABLO wheel on a curb's edge at d = 50 mm), and dd^2 / (8 r)
    from the interpolation (5e-8 m).
    """
    x = np.asarray(x, dtype=float)
    step = 2.0 * radius / (_ENVELOPE_SAMPLES - 1)
    count = int(np.ceil((x.max() - x.min()) / step)) + 3
    first = x.min() - step
    grid = first + step * np.arange(count)
    samples = terrain.height(first - radius + step * np.arange(count + _ENVELOPE_SAMPLES - 1), y)
    offsets = np.linspace(-radius, radius, _ENVELOPE_SAMPLES)
    rise = np.sqrt(np.maximum(radius**2 - offsets**2, 0.0))
    envelope, lifted = np.full(count, -np.inf), np.empty(count)
    for k in range(_ENVELOPE_SAMPLES):  # grid point j, offset k: sample j + k
        np.add(samples[k : k + count], rise[k], out=lifted)  # no array made per offset
        np.maximum(envelope, lifted, out=envelope)
    return np.interp(x, grid, envelope)


def wheel_contact(terrain: Terrain, x: np.ndarray, radius: float, y: float = 0.0) -> np.ndarray:
    """Forward offset [m] of the ground contact from the wheel centre at each ``x``.

    The contact offset d maximising h(x + d) + sqrt(r^2 - d^2), the point the
    resting wheel touches, over :func:`wheel_envelope`'s offsets, at each ``x``
    itself (no grid: the contact is not interpolated).
    """
    x = np.asarray(x, dtype=float)
    offsets = np.linspace(-radius, radius, _ENVELOPE_SAMPLES)
    rise = np.sqrt(np.maximum(radius**2 - offsets**2, 0.0))
    result = np.empty(len(x))
    for start in range(0, len(x), 2048):
        chunk = x[start : start + 2048]
        heights = terrain.height(chunk[:, None] + offsets[None, :], y)
        result[start : start + 2048] = offsets[np.argmax(heights + rise[None, :], axis=1)]
    return result


def drive_start(log: RunLog) -> int:
    """Index of the first sample with a non-zero speed command (the end if none)."""
    moving = np.flatnonzero(log["speed_command"] > 0.0)
    return int(moving[0]) if moving.size else len(log) - 1


def settled_head_height(log: RunLog) -> float:
    """Mean head height [m] over the last 0.2 s before the drive starts."""
    time = log.time
    start = drive_start(log)
    window = (time >= time[start] - 0.2) & (time <= time[start])
    return float(np.mean(log["head_position"][window, 2]))


def axle_position(log: RunLog) -> np.ndarray:
    """Forward position [m] of the wheel axle's midpoint at each sample."""
    wheels = log["wheel_position"]
    return 0.5 * (wheels[:, 0] + wheels[:, 3])


def head_reference(
    log: RunLog,
    terrain: Terrain,
    radius: float,
    name: str = PRIMARY_REFERENCE,
    cutoff: float = DEFAULT_CUTOFF,
) -> HeadReference:
    """One of ``REFERENCES`` for every sample of ``log`` (module doc)."""
    return head_references(log, terrain, radius, (name,), cutoff)[name]


def head_references(
    log: RunLog,
    terrain: Terrain,
    radius: float,
    names: tuple[str, ...] = REFERENCES,
    cutoff: float = DEFAULT_CUTOFF,
) -> dict[str, HeadReference]:
    """Several of ``REFERENCES`` for one run, the wheel envelope computed once."""
    unknown = [name for name in names if name not in REFERENCES]
    if unknown:
        raise ParameterError(f"unknown reference {unknown[0]!r}; allowed: {', '.join(REFERENCES)}")
    base = settled_head_height(log)
    count = len(log)
    time = log.time
    references = {}
    if "world" in names:
        references["world"] = HeadReference("world", np.full(count, base), np.zeros(count))
    if "terrain" in names or "lowpass" in names:
        envelope = wheel_envelope(terrain, axle_position(log), radius)
        height = base + envelope - envelope[drive_start(log)]
        if "terrain" in names:
            references["terrain"] = HeadReference("terrain", height, np.gradient(height, time))
        if "lowpass" in names:
            if not cutoff > 0.0:
                raise ParameterError(f"low-pass cutoff must be > 0 Hz, got {cutoff!r}")
            # scipy.signal takes a second to import: only where a low-pass is asked for, so
            # that `wbr run`'s summary (the world reference) does not wait for it
            from scipy import signal

            rate = 1.0 / float(np.median(np.diff(time)))
            sos = signal.butter(2, cutoff, fs=rate, output="sos")
            smooth = signal.sosfiltfilt(sos, height - base) + base
            references["lowpass"] = HeadReference("lowpass", smooth, np.gradient(smooth, time))
    return {name: references[name] for name in names}
