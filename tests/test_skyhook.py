"""The skyhook suspension against its transfer function, and in PyBullet."""

import math

import numpy as np
import pytest

from sim.runner import run
from wbr_dyn import ParameterError
from wbr_dyn.contact_detection import ContactDetectionParameters
from wbr_dyn.head_stabilizer import (
    HeadStabilizerObservation,
    HeadStabilizerParameters,
    ImuReading,
    LegSensors,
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


def _simulated(robot, params, frequency, amplitude=0.01, seconds=14.0, dt=0.001):
    """Point mass on two vertical massless legs, driven by the real SkyhookStabilizer."""
    wide = ContactDetectionParameters(head_acceleration_band=1e3, wheel_acceleration_band=1e3)
    base = HeadStabilizerParameters.for_robot(robot, contact=wide)
    stabilizer = SkyhookStabilizer(robot.planar_leg, params, base)
    leg, mass, gravity = robot.planar_leg, robot.parameters.supported_mass, robot.parameters.gravity
    z, v, acceleration = 0.2, 0.0, 0.0
    torques = [(0.0, 0.0), (0.0, 0.0)]
    heights = []
    for k in range(int(seconds / dt)):
        phase = 2 * math.pi * frequency * k * dt
        z_ground = amplitude * math.sin(phase)
        v_ground = amplitude * 2 * math.pi * frequency * math.cos(phase)
        q1, q2 = leg.inverse_kinematics(z - z_ground, 0.0)
        dq2 = (v - v_ground) / (-leg.link_length * math.sin(q2 / 2))
        sensors = tuple(LegSensors(q1, q2, -dq2 / 2, dq2, *torques[i], 0.0) for i in range(2))
        command = stabilizer.step(
            HeadStabilizerObservation(sensors, ImuReading(acceleration + gravity), 0.2), dt
        )
        torques = list(zip(command.hip_torque, command.knee_torque, strict=True))
        force = sum(-tau / (leg.link_length * math.sin(q2 / 2)) for _, tau in torques)
        acceleration = force / mass - gravity
        v += acceleration * dt
        z += v * dt
        heights.append(z)
    last = np.array(heights[-int(4.0 / dt) :])
    return stabilizer, (last.max() - last.min()) / 2 / amplitude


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
