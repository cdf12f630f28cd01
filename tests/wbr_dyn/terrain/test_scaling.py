"""Scaling the paper's terrains and speeds to a robot's wheels, against similarity."""

import math

import numpy as np
import pytest

from wbr_dyn.terrain.files import load_terrain, terrain_names
from wbr_dyn.terrain.scaling import REFERENCE_WHEEL_RADIUS, scale_for, scaled_speed, scaled_terrain

SCALE = 0.535


@pytest.mark.parametrize("name", terrain_names())
def test_a_scaled_terrain_is_the_same_shape_scaled(name):
    """Geometric similarity: h_s(s x) = s h(x) everywhere, and the length scales; so
    every length field is scaled and nothing else (angles, counts, the seed)."""
    terrain = load_terrain(name)
    scaled = scaled_terrain(terrain, SCALE)
    x = np.linspace(-0.5, terrain.length + 0.5, 4001)
    np.testing.assert_allclose(scaled.height(SCALE * x), SCALE * terrain.height(x), atol=1e-12)
    assert scaled.length == pytest.approx(SCALE * terrain.length)


def test_scaled_speed_keeps_the_froude_number_and_the_feature_rate():
    """v^2 / (g r) equal, and the rate features pass, v / L, times sqrt(r / g), equal."""
    radius = SCALE * REFERENCE_WHEEL_RADIUS
    assert scale_for(radius) == pytest.approx(SCALE)
    speed = scaled_speed(0.5, SCALE)
    assert speed**2 / radius == pytest.approx(0.5**2 / REFERENCE_WHEEL_RADIUS)
    wavelength = 0.5  # [m] any length of the terrain, scaled with it
    assert speed / (SCALE * wavelength) * math.sqrt(radius) == pytest.approx(
        0.5 / wavelength * math.sqrt(REFERENCE_WHEEL_RADIUS)
    )
