"""The skyhook suspension against its transfer function, and in PyBullet."""

import math

import pytest
from point_mass import head_gain

from sim.runner import run
from wbr_dyn import ParameterError
from wbr_dyn.contact_detection import ContactDetectionParameters
from wbr_dyn.head_stabilizer import (
    HeadStabilizerParameters,
)
from wbr_dyn.skyhook import SkyhookParameters, SkyhookStabilizer


def _predicted(params, mass, spring, sky, frequency):
    """Z_h / Z_g of the module doc's law with the complementary estimate, both legs.

    F = k (z_g - z) + k_i (z_g - z) / s + c_p s (z_g - z) - c_sky (s z - s LP z_g).
    """
    s = 2j * math.pi * frequency
    k, c_p, c_sky = 2 * spring, 2 * params.passive_damping, 2 * sky
    k_i = k / params.integral_time
    low = 1.0 / (params.velocity_time_constant * s + 1.0)
    numerator = k + k_i / s + c_p * s + c_sky * s * low
    denominator = mass * s * s + (c_p + c_sky) * s + k + k_i / s
    return abs(numerator / denominator)


def _simulated(robot, params, frequency):
    """The real SkyhookStabilizer on the point-mass bench; (stabilizer, head gain)."""
    wide = ContactDetectionParameters(head_acceleration_band=1e3, wheel_acceleration_band=1e3)
    stabilizer = SkyhookStabilizer(
        robot.planar_leg, params, HeadStabilizerParameters.for_robot(robot, contact=wide)
    )
    return stabilizer, head_gain(stabilizer, robot, frequency)


@pytest.mark.parametrize("frequency", [0.5, 1.5, 4.0])
def test_point_mass_follows_the_transfer_function(robot, frequency):
    params = SkyhookParameters()
    stabilizer, simulated = _simulated(robot, params, frequency)
    predicted = _predicted(
        params,
        robot.parameters.supported_mass,
        stabilizer.spring,
        stabilizer.sky_damping,
        frequency,
    )
    assert simulated == pytest.approx(predicted, rel=0.05)


def test_skyhook_attenuates_fast_terrain_more_than_the_spring_alone(robot):
    without = SkyhookParameters(sky_damping_ratio=0.0)
    _, passive = _simulated(robot, without, 4.0)
    _, sky = _simulated(robot, SkyhookParameters(), 4.0)
    assert sky < 0.7 * passive


def test_bad_parameters():
    with pytest.raises(ParameterError):
        SkyhookParameters(spring_frequency=0.0)
    with pytest.raises(ParameterError):
        SkyhookParameters(velocity_time_constant=-1.0)


def test_crosses_the_rugged_terrain(robot):
    log = run("rugged", "skyhook", {"scenario.seed": 0})
    assert log.status == "completed"
    assert log["head_position"][-1, 0] > 2.5
    assert log["leg_length"].min() > 0.12 and log["leg_length"].max() < 0.277
