"""The ground every engine builds from a terrain: a plane, boxes or a height field.

The same exact height function gives the same ground in each engine:

- flat ground is a plane;
- a terrain that varies only along x (every paper terrain) is boxes
  (``ground_shape = "boxes"``): its profile sampled every
  ``heightfield_spacing``, samples merged into straight pieces while none is
  more than ``box_tolerance`` off (collinear samples always merge), one box
  per piece with its top face on the piece. Their union is the polyline
  exactly (the end face of one box lies inside its neighbour at every kink,
  so no edge sticks out) and a sphere against a box is an analytic test in
  both engines. The default tolerance, 0.1 mm, is the size of Bullet's own
  rounding of box corners by its collision margin (0.08-0.34 mm); it leaves
  the straight-piece terrains exact. Past ``max_boxes`` pieces the ground
  is a height field;
- otherwise (a height grid, or ``ground_shape = "heightfield"``) a height
  field: samples every ``heightfield_spacing`` along x, in rows across y (5 cm
  apart on a grid, three rows for a profile, which is exact across y).
"""

import math
from dataclasses import dataclass

import numpy as np

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.terrain.kinds import FlatTerrain, Terrain

from ..world_parameters import WorldParameters

BOX_THICKNESS = 0.1  # [m] of each box below the surface


@dataclass(frozen=True)
class GroundBox:
    """A box whose top face is one straight piece of the profile."""

    half_extents: tuple[float, float, float]  # [m] along the piece, across y, thickness
    centre: tuple[float, float, float]  # [m] world
    pitch: float  # [rad] about +y (a rise along +x is a negative pitch)


@dataclass(frozen=True)
class HeightField:
    """Heights on a regular grid: ``heights[i, j]`` at (``x[j]``, ``y[i]``)."""

    x: np.ndarray  # [m] columns
    y: np.ndarray  # [m] rows
    heights: np.ndarray  # [m] (len(y), len(x))


@dataclass(frozen=True)
class Ground:
    """What the ground is built of: ``kind`` is "plane", "boxes" or "heightfield"."""

    kind: str
    boxes: tuple[GroundBox, ...] = ()
    field: HeightField | None = None

    def height_field(self) -> HeightField:
        """The height field of a "heightfield" ground."""
        if self.field is None:
            raise ValueError(f"a {self.kind} ground has no height field")
        return self.field


def profile_pieces(
    x: np.ndarray, z: np.ndarray, tolerance: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The corners (x, z) of straight pieces through samples (x, z), within ``tolerance`` [m].

    Greedy: each piece runs from its first sample as far as every sample in
    between stays within ``tolerance`` of the chord (vertically), plus 1e-9 m
    of rounding. Every sample is within the tolerance of the pieces, and
    collinear samples always merge, so a polyline's own knots are kept
    exactly at zero tolerance.
    """
    limit = tolerance + 1e-9
    keep = [0]
    start, last = 0, len(x) - 1
    while start < last:
        end = start + 1
        while end < last:
            candidate = end + 1
            span = slice(start + 1, candidate)
            chord = z[start] + (z[candidate] - z[start]) * (x[span] - x[start]) / (
                x[candidate] - x[start]
            )
            if np.max(np.abs(z[span] - chord)) > limit:
                break
            end = candidate
        keep.append(end)
        start = end
    return x[keep], z[keep]


def piece_boxes(xs: np.ndarray, zs: np.ndarray, width: float) -> tuple[GroundBox, ...]:
    """Boxes ``width`` [m] across whose top faces are the pieces between corners (xs, zs)."""
    half_thickness = 0.5 * BOX_THICKNESS
    boxes = []
    for x0, z0, x1, z1 in zip(xs[:-1], zs[:-1], xs[1:], zs[1:], strict=True):
        angle = math.atan2(z1 - z0, x1 - x0)
        centre = (
            float(0.5 * (x0 + x1) + math.sin(angle) * half_thickness),
            0.0,
            float(0.5 * (z0 + z1) - math.cos(angle) * half_thickness),
        )
        extents = (0.5 * math.hypot(x1 - x0, z1 - z0), 0.5 * width, half_thickness)
        boxes.append(GroundBox(extents, centre, -angle))
    return tuple(boxes)


def ground_samples(terrain: Terrain, params: WorldParameters) -> int:
    """[-] the heights the largest ground of ``terrain`` holds.

    Its samples along x at ``heightfield_spacing``, times its rows across y as a height field.
    """
    if isinstance(terrain, FlatTerrain):
        return 0
    columns = math.ceil((terrain.length + 4.0) / params.heightfield_spacing) + 1
    return columns * _rows(terrain, params)


def check_ground_size(terrain: Terrain, params: WorldParameters) -> None:
    """Refuse a ground of more than ``max_ground_samples`` heights, before any is sampled.

    Raises:
        ParameterError: the ground would hold more heights than that.
    """
    needed = ground_samples(terrain, params)
    if needed > params.max_ground_samples:
        raise ParameterError(
            f"the ground of this {terrain.kind} terrain ({terrain.length:g} m long, sampled "
            f"every world.heightfield_spacing = {params.heightfield_spacing:g} m) holds "
            f"{needed} heights, more than world.max_ground_samples = "
            f"{params.max_ground_samples}: shorten the terrain or raise either parameter"
        )


def _rows(terrain: Terrain, params: WorldParameters) -> int:
    """Rows across y.

    5 cm apart on a height grid, three for a profile (exact, and 35% cheaper to collide with than a
    fine grid).
    """
    return len(_row_positions(terrain, params))


def _row_positions(terrain: Terrain, params: WorldParameters) -> np.ndarray:
    dy = 0.05 if terrain.varies_across_y else params.heightfield_width / 2
    half = params.heightfield_width / 2
    return np.arange(-half, half + dy / 2, dy)


def build_ground(terrain: Terrain, params: WorldParameters) -> Ground:
    """The ground of ``terrain`` (see the module's description)."""
    if isinstance(terrain, FlatTerrain):
        return Ground("plane")
    check_ground_size(terrain, params)
    dx = params.heightfield_spacing
    x = np.arange(-1.0, terrain.length + 3.0 + dx, dx)
    if params.ground_shape == "boxes" and not terrain.varies_across_y:
        heights = np.asarray(terrain.height(x, 0.0), dtype=float)
        xs, zs = profile_pieces(x, heights, params.box_tolerance)
        if len(xs) - 1 <= params.max_boxes:
            return Ground("boxes", boxes=piece_boxes(xs, zs, params.heightfield_width))
    y = _row_positions(terrain, params)
    grid_x, grid_y = np.meshgrid(x, y)
    heights = np.asarray(terrain.height(grid_x, grid_y), dtype=float)
    return Ground("heightfield", field=HeightField(x, y, heights))


# [-] columns of samples highest_ground takes at a time (a bounded block of memory)
HIGHEST_CHUNK = 20_000


def highest_ground(terrain: Terrain, width: float) -> float:
    """An upper bound [m] of the terrain's height over the world's ground.

    Sampled every 1 cm along x and across the ground's width, plus 1 cm: a
    piecewise-linear profile peaks at a knot, so the samples miss at most a
    slope times 5 mm.
    """
    x = np.arange(-1.0, terrain.length + 3.0, 0.01)
    y = np.arange(-0.5 * width, 0.5 * width + 0.005, 0.01) if terrain.varies_across_y else [0.0]
    highest = 0.0
    for start in range(0, len(x), HIGHEST_CHUNK):  # a bounded block of samples at a time
        grid_x, grid_y = np.meshgrid(x[start : start + HIGHEST_CHUNK], y)
        highest = max(highest, float(np.max(terrain.height(grid_x, grid_y))))
    return highest + 0.01
