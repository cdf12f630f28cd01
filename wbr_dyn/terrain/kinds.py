"""Terrains as exact height functions z = h(x, y) [m].

The paper's terrains are profiles along the direction of travel x, extruded
across y, so both wheels meet the same height and the planar analysis is
exact; a user's grid can vary across y too. Each kind is a frozen, validated
dataclass with a vectorised :meth:`height`; the simulator builds its ground
from the same numbers, and ``analysis`` computes references from them
without PyBullet. The robot starts at x = 0 on flat ground; every feature of
the parametric kinds begins at ``start`` [m] ahead of it.
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ParameterError
from ..validation import require_nonnegative, require_positive

# The most a terrain may be: its length [m] and the values it holds. The longest log
# the default log.max_bytes allows is about 2000 s, 3.2 km at DIABLO's top speed of
# 1.6 m/s: a run never reaches ground further on. A million values is 8 MB, and a
# million rugged knots at the paper's 0.15 m span 150 km.
MAX_LENGTH = 10_000.0  # [m]
MAX_SAMPLES = 1_000_000  # [-]


def check_size(terrain: "Terrain") -> None:
    """Refuse a terrain too large to run.

    Raises:
        ParameterError: the terrain is longer than ``MAX_LENGTH`` or holds more
            than ``MAX_SAMPLES`` values (the memory a run's ground takes grows with both).
    """
    if not terrain.length <= MAX_LENGTH:
        raise ParameterError(
            f"a {terrain.kind} terrain {terrain.length:g} m long is more than a run can drive; "
            f"a terrain may be at most MAX_LENGTH = {MAX_LENGTH:g} m long "
            "(wbr_dyn.terrain.kinds): shorten its start, extent, cycles or lengths"
        )
    samples = terrain.samples()
    if samples > MAX_SAMPLES:
        raise ParameterError(
            f"a {terrain.kind} terrain of {samples} values holds more than MAX_SAMPLES = "
            f"{MAX_SAMPLES} (wbr_dyn.terrain.kinds): coarsen it (a rugged terrain's spacing, "
            "a profile's or grid's samples)"
        )


def _along(x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """x broadcast against y, for profiles that do not vary across y."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return np.broadcast_to(x, np.broadcast(x, y).shape).astype(float)


@dataclass(frozen=True)
class Terrain:
    """Base class: flat ground at z = 0."""

    start: float = 1.0  # [m] where the feature begins, ahead of the start point

    kind = "flat"

    def __post_init__(self) -> None:
        require_nonnegative("start", self.start)

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """Ground height [m] at ``x`` [m] (forward) and ``y`` [m] (left)."""
        return np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape)

    @property
    def length(self) -> float:
        """Where the feature ends [m]; flat ground beyond."""
        return self.start

    @property
    def varies_across_y(self) -> bool:
        """False for the profiles: the same height under both wheels."""
        return False

    def samples(self) -> int:
        """[-] the values the terrain holds (knots, samples, grid heights); 0: a formula."""
        return 0


@dataclass(frozen=True)
class FlatTerrain(Terrain):
    """Flat ground."""


@dataclass(frozen=True)
class SlopeTerrain(Terrain):
    """Experiment 1: a ramp up, a flat top, a ramp down (the paper: 10 deg, 1 m).

    The ramp length is ours (the paper gives none): 0.3 m at 10 deg rises 53 mm.
    """

    angle: float = math.radians(10.0)  # [rad]
    ramp_length: float = 0.3  # [m] horizontal length of each ramp
    top_length: float = 1.0  # [m]

    kind = "slope"

    def __post_init__(self) -> None:
        super().__post_init__()
        require_positive("angle", self.angle)
        if self.angle >= math.radians(45.0):
            raise ParameterError(
                f"slope angle must be below 45 deg, got {math.degrees(self.angle):.1f} deg"
            )
        require_positive("ramp_length", self.ramp_length)
        require_nonnegative("top_length", self.top_length)
        check_size(self)

    @property
    def rise(self) -> float:
        """Height of the top [m]."""
        return self.ramp_length * math.tan(self.angle)

    @property
    def length(self) -> float:
        """[m] the start, both ramps and the top."""
        return self.start + 2.0 * self.ramp_length + self.top_length

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] up the first ramp, flat on top, down the second."""
        s = _along(x, y) - self.start
        up = np.clip(s, 0.0, self.ramp_length)
        down = np.clip(s - self.ramp_length - self.top_length, 0.0, self.ramp_length)
        return (up - down) * math.tan(self.angle)


@dataclass(frozen=True)
class SineTerrain(Terrain):
    """Experiment 3: continuous sinusoidal undulation over ``cycles`` wavelengths.

    h = amplitude (1 - cos(2 pi s / wavelength)) / 2 for 0 < s < cycles
    wavelength (s = x - start): it starts and ends at 0 with zero slope, and
    ``amplitude`` is the peak-to-peak height.
    """

    amplitude: float = 0.06  # [m] peak to peak
    wavelength: float = 1.0  # [m] 0.5 Hz under the wheel at 0.5 m/s
    cycles: int = 4

    kind = "sine"

    def __post_init__(self) -> None:
        super().__post_init__()
        require_positive("amplitude", self.amplitude)
        require_positive("wavelength", self.wavelength)
        if not isinstance(self.cycles, int) or self.cycles < 1:
            raise ParameterError(f"cycles must be an integer >= 1, got {self.cycles!r}")
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the start and ``cycles`` wavelengths."""
        return self.start + self.cycles * self.wavelength

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] the class doc's h, 0 outside the cycles."""
        s = _along(x, y) - self.start
        inside = (s > 0.0) & (s < self.cycles * self.wavelength)
        wave = 0.5 * self.amplitude * (1.0 - np.cos(2.0 * math.pi * s / self.wavelength))
        return np.where(inside, wave, 0.0)


@dataclass(frozen=True)
class RuggedTerrain(Terrain):
    """Experiment 2: high-frequency rugged ground, seeded.

    Piecewise-linear between knots every ``spacing`` [m], with heights drawn
    uniformly in [0, ``bump_height``] from ``seed``, over ``extent`` [m]; the
    first and last knots are 0, so it starts and ends level.
    """

    bump_height: float = 0.04  # [m]
    spacing: float = 0.15  # [m] 3.3 knots per second at 0.5 m/s
    extent: float = 3.0  # [m]
    seed: int = 0

    kind = "rugged"

    def __post_init__(self) -> None:
        super().__post_init__()
        require_positive("bump_height", self.bump_height)
        require_positive("spacing", self.spacing)
        require_positive("extent", self.extent)
        if self.extent < 2.0 * self.spacing:
            raise ParameterError(
                f"extent {self.extent} m must span at least two spacings ({2 * self.spacing} m)"
            )
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the start and the extent."""
        return self.start + self.extent

    @functools.cached_property
    def _knots(self) -> tuple[np.ndarray, np.ndarray]:
        count = self.samples()
        x = self.start + self.spacing * np.arange(count)
        z = np.random.default_rng(self.seed).uniform(0.0, self.bump_height, count)
        z[0] = z[-1] = 0.0
        return x, z

    def samples(self) -> int:
        """[-] the knots: one per spacing over the extent, both ends included."""
        return math.floor(self.extent / self.spacing + 1e-9) + 1

    def knots(self) -> tuple[np.ndarray, np.ndarray]:
        """Knot positions [m] and heights [m] (computed once)."""
        return self._knots

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] linear between the knots, 0 outside them."""
        knot_x, knot_z = self.knots()
        return np.interp(_along(x, y), knot_x, knot_z, left=0.0, right=0.0)


SIDES = ("both", "left", "right")
SIDE_RAMP = 0.05  # [m] across y, from no feature at y = 0 to the full feature beyond


def _across(y: np.ndarray | float, side: str) -> np.ndarray:
    """[-] how much of a feature under ``side``'s wheels lies at ``y`` (left: y > 0).

    1 everywhere for ``both``; for one side, 0 at and beyond the centre line
    and 1 from ``SIDE_RAMP`` on, linear between (one row of the simulator's
    5 cm height field across y), so the other wheel stays on flat ground.
    """
    y = np.asarray(y, dtype=float)
    if side == "both":
        return np.ones_like(y)
    sign = 1.0 if side == "left" else -1.0
    return np.clip(sign * y / SIDE_RAMP, 0.0, 1.0)


def _require_side(side: str) -> None:
    if side not in SIDES:
        raise ParameterError(f"side must be one of {', '.join(SIDES)}, got {side!r}")


def _require_nonzero(name: str, value: float) -> None:
    if not math.isfinite(value) or value == 0.0:
        raise ParameterError(f"{name} must be finite and nonzero, got {value!r}")


@dataclass(frozen=True)
class StepTerrain(Terrain):
    """A curb up, a flat top, a curb down; negative ``step_height``: a pothole.

    The edges are ramps of ``edge_width``: a vertical edge has no height
    function; 10 mm (one heightfield cell of the simulator) is nearly a step
    for a 93.5 mm wheel. ``side``: under both wheels, or under the left or
    the right one only (see :func:`_across`).
    """

    step_height: float = 0.03  # [m] up (> 0) or down (< 0, a pothole's depth)
    top_length: float = 0.8  # [m]
    edge_width: float = 0.01  # [m]
    side: str = "both"

    kind = "step"

    def __post_init__(self) -> None:
        super().__post_init__()
        _require_nonzero("step_height", self.step_height)
        require_positive("top_length", self.top_length)
        require_positive("edge_width", self.edge_width)
        _require_side(self.side)
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the start, both edges and the top."""
        return self.start + 2.0 * self.edge_width + self.top_length

    @property
    def varies_across_y(self) -> bool:
        """True for a step under one wheel (``side`` not both)."""
        return self.side != "both"

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] up the first edge, ``step_height`` on top, down the second; on ``side``."""
        s = _along(x, y) - self.start
        up = np.clip(s / self.edge_width, 0.0, 1.0)
        down = np.clip((s - self.edge_width - self.top_length) / self.edge_width, 0.0, 1.0)
        return self.step_height * (up - down) * _across(y, self.side)


@dataclass(frozen=True)
class LedgeTerrain(Terrain):
    """One edge that stays: a curb up (``ledge_height`` > 0) or a drop-off (< 0).

    The edge is a ramp of ``edge_width`` (as :class:`StepTerrain`'s), then
    ``run_out`` of level ground at the new height; ``side`` as for the step.
    """

    ledge_height: float = -0.03  # [m]
    run_out: float = 1.0  # [m] level ground after the edge
    edge_width: float = 0.01  # [m]
    side: str = "both"

    kind = "ledge"

    def __post_init__(self) -> None:
        super().__post_init__()
        _require_nonzero("ledge_height", self.ledge_height)
        require_positive("run_out", self.run_out)
        require_positive("edge_width", self.edge_width)
        _require_side(self.side)
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the start, the edge and the run-out beyond it."""
        return self.start + self.edge_width + self.run_out

    @property
    def varies_across_y(self) -> bool:
        """True for a ledge under one wheel (``side`` not both)."""
        return self.side != "both"

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] ``ledge_height`` past the edge, on ``side``."""
        edge = np.clip((_along(x, y) - self.start) / self.edge_width, 0.0, 1.0)
        return self.ledge_height * edge * _across(y, self.side)


@dataclass(frozen=True, eq=False)
class SampledTerrain(Terrain):
    """A user's profile: heights ``z`` [m] at increasing positions ``x`` [m].

    Linear between samples, the end values held beyond them. ``start`` is
    unused (the samples say where the features are).
    """

    x: tuple[float, ...] = (0.0, 1.0)
    z: tuple[float, ...] = (0.0, 0.0)
    name: str = "sampled"

    kind = "sampled"

    def __post_init__(self) -> None:
        super().__post_init__()
        x, z = np.asarray(self.x, dtype=float), np.asarray(self.z, dtype=float)
        if x.ndim != 1 or x.shape != z.shape or len(x) < 2:
            raise ParameterError(
                "a sampled terrain needs >= 2 (x, z) pairs of equal length, "
                f"got {len(x)} and {len(z)}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise ParameterError("sampled terrain heights and positions must be finite")
        if np.any(np.diff(x) <= 0.0):
            raise ParameterError("sampled terrain positions x must be strictly increasing")
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the last sample's x."""
        return float(self.x[-1])

    def samples(self) -> int:
        """[-] the profile's samples."""
        return len(self.x)

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] linear between the samples, the same across y."""
        heights = np.interp(np.asarray(x, dtype=float), self.x, self.z)
        return np.broadcast_to(heights, np.broadcast(np.asarray(x), np.asarray(y)).shape).copy()


@dataclass(frozen=True, eq=False)
class GridTerrain(Terrain):
    """A user's height grid: ``heights[i, j]`` [m] at x = x0 + j dx, y = y0 + i dy.

    Bilinear between grid points; outside the grid the nearest edge value
    holds. ``start`` is unused.
    """

    heights: tuple[tuple[float, ...], ...] = ((0.0, 0.0), (0.0, 0.0))
    spacing: tuple[float, float] = (0.01, 0.01)  # (dx, dy) [m]
    origin: tuple[float, float] = (0.0, -1.0)  # (x0, y0) [m]
    name: str = "grid"

    kind = "grid"

    def __post_init__(self) -> None:
        super().__post_init__()
        grid = np.asarray(self.heights, dtype=float)
        if grid.ndim != 2 or min(grid.shape) < 2:
            raise ParameterError(
                f"a height grid needs at least 2 x 2 values, got shape {grid.shape}"
            )
        if not np.all(np.isfinite(grid)):
            raise ParameterError("grid heights must be finite")
        require_positive("grid spacing dx", self.spacing[0])
        require_positive("grid spacing dy", self.spacing[1])
        check_size(self)

    @property
    def length(self) -> float:
        """[m] the grid's last column's x."""
        return self.origin[0] + (len(self.heights[0]) - 1) * self.spacing[0]

    def samples(self) -> int:
        """[-] the grid's heights."""
        return len(self.heights) * len(self.heights[0])

    @property
    def varies_across_y(self) -> bool:
        """True: a grid holds heights across y."""
        return True

    def height(self, x: np.ndarray | float, y: np.ndarray | float = 0.0) -> np.ndarray:
        """[m] bilinear between the grid's heights, the nearest edge's outside."""
        grid = np.asarray(self.heights, dtype=float)
        rows, cols = grid.shape
        u = np.clip((np.asarray(x, dtype=float) - self.origin[0]) / self.spacing[0], 0.0, cols - 1)
        v = np.clip((np.asarray(y, dtype=float) - self.origin[1]) / self.spacing[1], 0.0, rows - 1)
        j = np.minimum(np.floor(u).astype(int), cols - 2)
        i = np.minimum(np.floor(v).astype(int), rows - 2)
        fu, fv = u - j, v - i
        return (
            grid[i, j] * (1 - fu) * (1 - fv)
            + grid[i, j + 1] * fu * (1 - fv)
            + grid[i + 1, j] * (1 - fu) * fv
            + grid[i + 1, j + 1] * fu * fv
        )


TERRAIN_KINDS: dict[str, type[Terrain]] = {
    cls.kind: cls
    for cls in (FlatTerrain, SlopeTerrain, RuggedTerrain, SineTerrain, StepTerrain, LedgeTerrain)
}
