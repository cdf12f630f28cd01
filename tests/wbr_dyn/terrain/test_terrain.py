"""Terrains: hand-derived heights, files and their errors, PyBullet's ground."""

import math

import numpy as np
import pybullet as p
import pytest

from analysis.measure.references import wheel_envelope
from sim.backends.ground import profile_pieces
from sim.backends.pybullet_world import create_world, ground_error
from sim.world_parameters import WorldParameters
from wbr_dyn.exceptions import ParameterError, TerrainError
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.terrain.files import build_terrain, load_terrain, terrain_names
from wbr_dyn.terrain.kinds import (
    SIDE_RAMP,
    GridTerrain,
    LedgeTerrain,
    RuggedTerrain,
    SineTerrain,
    SlopeTerrain,
    StepTerrain,
)


def test_slope_is_ten_degrees_up_one_metre_flat_and_down():
    slope = SlopeTerrain()
    rise = slope.ramp_length * math.tan(math.radians(10.0))
    x = np.array(
        [
            0.0,
            slope.start,
            slope.start + 0.15,
            slope.start + 0.3,
            slope.start + 0.8,
            slope.start + 1.3,
        ]
    )
    np.testing.assert_allclose(slope.height(x), [0, 0, rise / 2, rise, rise, rise], atol=1e-12)
    assert slope.height(slope.length + 1.0) == 0.0
    along = np.arange(0.0, slope.length + 1.0, 1e-3)  # the steepest finite difference
    steepest = np.max(np.abs(np.diff(slope.height(along)))) / 1e-3
    assert steepest == pytest.approx(math.tan(math.radians(10.0)), rel=1e-6)


def test_sine_is_one_minus_cosine_with_peak_to_peak_amplitude():
    sine = SineTerrain(amplitude=0.05, wavelength=0.8, cycles=3)
    x = sine.start + np.array([0.0, 0.2, 0.4, 0.8, 2.4])
    np.testing.assert_allclose(sine.height(x), [0.0, 0.025, 0.05, 0.0, 0.0], atol=1e-12)
    assert np.ptp(sine.height(np.linspace(0, 5, 5001))) == pytest.approx(0.05, rel=1e-6)


def test_rugged_is_seeded_and_level_at_its_ends():
    a, b, c = RuggedTerrain(seed=1), RuggedTerrain(seed=1), RuggedTerrain(seed=2)
    x = np.linspace(0, 5, 501)
    np.testing.assert_array_equal(a.height(x), b.height(x))
    assert not np.array_equal(a.height(x), c.height(x))
    knots_x, knots_z = a.knots()
    assert knots_z[0] == knots_z[-1] == 0.0
    assert knots_z.min() >= 0.0 and knots_z.max() <= a.bump_height
    np.testing.assert_allclose(np.diff(knots_x), a.spacing)


def test_step_and_grid():
    step = StepTerrain(step_height=0.04)
    assert step.height(step.start + 0.5) == pytest.approx(0.04)
    grid = GridTerrain(heights=((0.0, 1.0), (2.0, 3.0)), spacing=(1.0, 1.0), origin=(0.0, 0.0))
    assert grid.height(0.5, 0.5) == pytest.approx(1.5)  # bilinear: mean of the corners
    assert grid.height(5.0, 5.0) == pytest.approx(3.0)  # the edge value holds beyond
    assert grid.height(0.25, 0.0) == pytest.approx(0.25)


def test_a_negative_step_is_a_pothole_of_that_depth_and_length():
    pothole = StepTerrain(step_height=-0.02, top_length=0.1)
    x = pothole.start + np.array([-0.1, 0.005, 0.01, 0.06, 0.11, 0.115, 0.2])
    np.testing.assert_allclose(pothole.height(x), [0, -0.01, -0.02, -0.02, -0.02, -0.01, 0])


def test_a_ledge_stays_at_its_new_height():
    drop = LedgeTerrain(ledge_height=-0.04, run_out=0.5)
    x = drop.start + np.array([-0.5, 0.005, 0.01, 0.5, 3.0])
    np.testing.assert_allclose(drop.height(x), [0, -0.02, -0.04, -0.04, -0.04])
    assert drop.length == pytest.approx(drop.start + 0.51)


@pytest.mark.parametrize("kind", [StepTerrain, LedgeTerrain])
def test_a_feature_under_one_wheel_leaves_the_other_on_flat_ground(kind):
    both, left, right = kind(), kind(side="left"), kind(side="right")
    x = both.start + 0.5
    full = float(both.height(x))
    assert not both.varies_across_y and left.varies_across_y
    y = np.array([-0.2, -SIDE_RAMP, 0.0, SIDE_RAMP / 2, SIDE_RAMP, 0.2])
    np.testing.assert_allclose(left.height(x, y), full * np.array([0, 0, 0, 0.5, 1, 1]))
    np.testing.assert_allclose(right.height(x, -y), left.height(x, y))
    np.testing.assert_allclose(both.height(x, y), full)


@pytest.mark.parametrize(
    ("kind", "fields", "message"),
    [
        (StepTerrain, {"step_height": 0.0}, "step_height must be finite and nonzero"),
        (LedgeTerrain, {"ledge_height": math.nan}, "ledge_height must be finite and nonzero"),
        (LedgeTerrain, {"side": "middle"}, "side must be one of both, left, right"),
    ],
)
def test_bad_feature_fields_say_what_is_allowed(kind, fields, message):
    with pytest.raises(ParameterError, match=message):
        kind(**fields)


@pytest.mark.parametrize("name", ["flat", "slope", "rugged", "sine", "step", "ledge"])
def test_names_build_the_defaults(name):
    assert load_terrain(name).kind == name


def test_unknown_name_lists_the_allowed():
    with pytest.raises(TerrainError, match="allowed: flat, ledge, rugged, sine, slope, step"):
        load_terrain("moon")
    assert terrain_names() == ["flat", "ledge", "rugged", "sine", "slope", "step"]


def test_toml_file(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('kind = "sine"\namplitude = 0.02\nwavelength = 0.4\ncycles = 2\n')
    terrain = load_terrain(path)
    assert isinstance(terrain, SineTerrain) and terrain.amplitude == 0.02 and terrain.cycles == 2


def test_the_documented_pothole_file_is_a_pothole_under_the_left_wheel(tmp_path):
    path = tmp_path / "pothole.toml"
    path.write_text('kind = "step"\nstep_height = -0.02\ntop_length = 0.1\nside = "left"\n')
    pothole = load_terrain(path)
    middle = pothole.start + 0.06
    assert pothole.height(middle, 0.2) == pytest.approx(-0.02)
    assert pothole.height(middle, -0.2) == 0.0


def test_csv_profile_and_grid_files(tmp_path):
    profile = tmp_path / "profile.csv"
    profile.write_text("x,z\n0,0\n1,0\n1.5,0.03\n2,0\n")
    terrain = load_terrain(profile)
    assert terrain.height(1.25) == pytest.approx(0.015)
    (tmp_path / "heights.csv").write_text("0,0,0\n0,0.02,0\n")
    (tmp_path / "grid.toml").write_text(
        'kind = "grid"\nfile = "heights.csv"\nspacing = [0.5, 1.0]\norigin = [1.0, -0.5]\n'
    )
    grid = load_terrain(tmp_path / "grid.toml")
    assert grid.height(1.5, 0.5) == pytest.approx(0.02)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("kind = ", "malformed TOML"),
        ("amplitude = 1.0", "needs a field 'kind'"),
        ('kind = "moon"', "unknown terrain kind 'moon'"),
        ('kind = "sine"\nheight = 0.1', "has no parameter 'height'"),
        ('kind = "sine"\namplitude = "big"', "'amplitude' .* must be a finite number"),
        ('kind = "sine"\namplitude = -0.1', "amplitude must be > 0"),
        ('kind = "sine"\ncycles = 1.5', "'cycles' .* must be an integer"),
        ('kind = "profile"', "needs a field 'file'"),
        ('kind = "profile"\nfile = "absent.csv"', "does not exist"),
        ('kind = "grid"\nfile = "h.csv"\nspacing = 0.1', "'spacing' must be a list of two numbers"),
    ],
)
def test_bad_toml_names_the_file_and_field(tmp_path, content, message):
    (tmp_path / "h.csv").write_text("0,0\n0,0\n")
    path = tmp_path / "bad.toml"
    path.write_text(content)
    with pytest.raises(TerrainError, match=message) as info:
        load_terrain(path)
    assert str(path) in str(info.value) or "absent.csv" in str(info.value)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("x,z\n0,0\n1,abc\n", "malformed CSV"),
        ("x,z,w\n0,0,0\n1,0,0\n", "needs two columns"),
        ("x,z\n0,0\n0,0.1\n", "strictly increasing"),
        ("x,z\n0,0\n", ">= 2"),
    ],
)
def test_bad_csv_profiles(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(TerrainError, match=message):
        load_terrain(path)


def test_missing_file_and_bad_suffix(tmp_path):
    with pytest.raises(TerrainError, match="not found"):
        load_terrain(tmp_path / "absent.toml")
    with pytest.raises(TerrainError, match=r"or a \.toml or \.csv file"):
        load_terrain(tmp_path / "terrain.json")


def test_build_rejects_booleans():
    with pytest.raises(TerrainError, match="must be a number"):
        build_terrain("sine", {"amplitude": True})


@pytest.mark.parametrize("shape", ["boxes", "heightfield"])
@pytest.mark.parametrize("name", ["slope", "rugged", "sine", "step"])
def test_pybullet_ground_matches_the_height_function(name, shape):
    """Ray casts down onto PyBullet's ground against the exact heights."""
    params = WorldParameters(ground_shape=shape)
    world = create_world(load_robot_model(), load_terrain(name), params)
    try:
        # Piecewise-linear kinds are exact at the heightfield's 1 cm grid and as
        # boxes, but for Bullet's rounding of box edges by its collision margin
        # (77 um at the step's 72 degree edge); the sine is within its chord
        # error A (pi dx / wavelength)^2 / 2 = 15 um on the heightfield, and
        # as boxes within box_tolerance (100 um) of the samples plus that chord.
        if name == "sine":
            bound = params.box_tolerance + 3e-5 if shape == "boxes" else 3e-5
        else:
            bound = 1e-4 if shape == "boxes" else 3e-5
        assert ground_error(world) < bound
        # Every paper terrain fits in the default max_boxes (the sine: 400 pieces).
        assert world.ground_shape == shape
    finally:
        world.close()


def test_profile_pieces_merge_collinear_samples():
    x = np.arange(0.0, 1.01, 0.1)
    z = np.where(x < 0.5, 0.0, x - 0.5)  # flat, then a 45 degree ramp
    corners_x, corners_z = profile_pieces(x, z)
    np.testing.assert_allclose(corners_x, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(corners_z, [0.0, 0.0, 0.5])


def test_a_profile_past_max_boxes_is_a_heightfield():
    params = WorldParameters(max_boxes=64)  # the sine has 400 pieces
    world = create_world(load_robot_model(), load_terrain("sine"), params)
    try:
        assert world.ground_shape == "heightfield"
        assert ground_error(world) < 3e-5
    finally:
        world.close()


def test_profile_pieces_stay_within_the_tolerance_and_keep_deep_kinks():
    x = np.arange(0.0, 2.0001, 0.01)
    z = 0.03 * np.sin(2.0 * np.pi * x) + np.where(x > 1.505, 0.002, 0.0)  # a 2 mm step
    corners_x, corners_z = profile_pieces(x, z, 1e-4)
    assert np.max(np.abs(np.interp(x, corners_x, corners_z) - z)) <= 1e-4 + 1e-9
    assert 20 < len(corners_x) < 100  # merged, and not into one piece
    assert 1.50 in np.round(corners_x, 6) and 1.51 in np.round(corners_x, 6)


@pytest.mark.parametrize("name", ["slope", "rugged", "sine", "step"])
def test_a_wheel_on_the_envelope_just_touches_pybullets_ground(name):
    """The references' wheel envelope against PyBullet's collision, kinks included.

    A sphere of the wheel's radius centred on the envelope touches the boxes
    everywhere, resting on corners as well as on faces, within 0.5 mm: Bullet
    rounds convex corners by its collision margin (measured: 0.2 mm on the
    rugged ground's peaks, 0.34 mm on the curb's 72 degree edge); 1 mm lower
    it penetrates.
    """
    terrain = load_terrain(name)
    radius = load_robot_model().parameters.wheel_radius
    world = create_world(load_robot_model(), terrain)
    client = world.client
    try:
        shape = p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=client)
        wheel = p.createMultiBody(0, shape, physicsClientId=client)
        xs = np.linspace(terrain.start - 0.2, terrain.length + 0.2, 120)

        def distance(x: float, z: float) -> float:
            centre = (x, 0.24, z)
            p.resetBasePositionAndOrientation(wheel, centre, (0, 0, 0, 1), physicsClientId=client)
            return min(
                point[8]
                for ground in world.ground_ids
                for point in p.getClosestPoints(wheel, ground, 0.01, physicsClientId=client)
            )

        for x, z in zip(xs, wheel_envelope(terrain, xs, radius), strict=True):
            assert distance(float(x), float(z)) == pytest.approx(0.0, abs=5e-4), x
            assert distance(float(x), float(z) - 1e-3) < -1e-4, x
    finally:
        world.close()
