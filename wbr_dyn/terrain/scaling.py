"""The paper's terrains and speeds, scaled to a robot's wheels.

The paper's experiments are sized for DIABLO (its wheel radius
``REFERENCE_WHEEL_RADIUS``). For another robot they are scaled by
s = r / r_DIABLO, its wheel radius over DIABLO's: every length of a
parametric terrain (heights, wavelengths, spacings, ramps, where features
start) by s, angles and counts unchanged, and speeds by sqrt(s), so that
the Froude number v^2 / (g r) and the frequency at which the terrain's
features pass under the wheel, times sqrt(r / g), are DIABLO's. A terrain
given as samples or a grid is the user's own and is not scaled.
"""

import dataclasses
import math

from ..validation import require_positive
from .kinds import GridTerrain, SampledTerrain, Terrain

REFERENCE_WHEEL_RADIUS = 0.0935  # [m] DIABLO's, which the paper's terrain sizes fit
_LENGTHS = frozenset(
    {
        "start",
        "ramp_length",
        "top_length",
        "amplitude",
        "wavelength",
        "bump_height",
        "spacing",
        "extent",
        "step_height",
        "edge_width",
        "ledge_height",
        "run_out",
    }
)


def scale_for(wheel_radius: float) -> float:
    """s = r / r_DIABLO [-]."""
    require_positive("wheel_radius", wheel_radius)
    return wheel_radius / REFERENCE_WHEEL_RADIUS


def scaled_terrain(terrain: Terrain, scale: float) -> Terrain:
    """``terrain`` with every length times ``scale`` (samples and grids as they are)."""
    require_positive("scale", scale)
    if scale == 1.0 or isinstance(terrain, SampledTerrain | GridTerrain):
        return terrain
    changes = {
        item.name: getattr(terrain, item.name) * scale
        for item in dataclasses.fields(terrain)
        if item.name in _LENGTHS
    }
    return dataclasses.replace(terrain, **changes)


def scaled_speed(speed: float, scale: float) -> float:
    """[m/s] ``speed`` times sqrt(``scale``)."""
    require_positive("scale", scale)
    return speed * math.sqrt(scale)
