"""The sensor model (``sim.sensors``) on hand-made readings: its delay, its biases,
its noise against the standard deviations asked for, and its seed."""

import math

import numpy as np
import pytest

from sim.sensors import SensorParameters, Sensors

JOINTS = 6
IDENTITY = (0.0, 0.0, 0.0, 1.0)


def _reading(k: float):
    """A reading whose every value names the step ``k`` it was taken at."""
    joints = tuple(k + 0.01 * i for i in range(JOINTS))
    return (joints, joints, joints, IDENTITY, (k, k, k), (k, k, k + 9.81))


def _ideal(**fields) -> SensorParameters:
    return SensorParameters(
        **{
            "encoder_noise": 0.0,
            "joint_velocity_noise": 0.0,
            "joint_torque_noise": 0.0,
            "gyro_noise": 0.0,
            "accelerometer_noise": 0.0,
            "orientation_noise": 0.0,
            "delay_steps": 0,
            **fields,
        }
    )


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_the_controller_reads_the_sensors_delay_steps_periods_old(delay):
    """With ideal sensors, the k-th read returns the reading of step k - delay (the
    first one until there is an older one)."""
    sensors = Sensors(_ideal(delay_steps=delay), seed=0, joints=JOINTS)
    for k in range(8):
        observation = sensors.read(*_reading(float(k)))
        expected = max(k - delay, 0)
        assert observation.joint_positions == _reading(float(expected))[0]
        assert observation.angular_velocity == (expected,) * 3


def test_commands_are_current_whatever_the_delay():
    sensors = Sensors(_ideal(delay_steps=2), seed=0, joints=JOINTS)
    for k in range(4):
        observation = sensors.read(*_reading(float(k)), speed_command=0.1 * k)
    assert observation.speed_command == pytest.approx(0.3)


def test_each_bias_is_added_to_its_own_sensor_only():
    gyro, accelerometer = (0.1, 0.2, 0.3), (1.0, 2.0, 3.0)
    sensors = Sensors(
        _ideal(gyro_bias=gyro, accelerometer_bias=accelerometer), seed=0, joints=JOINTS
    )
    observation = sensors.read(*_reading(5.0))
    assert observation.angular_velocity == pytest.approx((5.1, 5.2, 5.3))
    assert observation.linear_acceleration == pytest.approx((6.0, 7.0, 17.81))
    joints = _reading(5.0)[0]
    assert observation.joint_positions == joints
    assert observation.joint_velocities == joints
    assert observation.joint_torques == joints
    assert observation.orientation == IDENTITY


def test_the_noise_has_the_standard_deviations_asked_for():
    """20000 draws per channel: each sample standard deviation within 3% of the one
    asked for (the sample's relative error is about 1/sqrt(2 N) = 0.5%)."""
    params = SensorParameters(delay_steps=0)
    sensors = Sensors(params, seed=1, joints=JOINTS)
    zero = ((0.0,) * JOINTS, (0.0,) * JOINTS, (0.0,) * JOINTS, IDENTITY, (0.0,) * 3, (0.0,) * 3)
    rows = []
    for _ in range(20000):
        o = sensors.read(*zero)
        rows.append(
            (
                o.joint_positions[0],
                o.joint_velocities[1],
                o.joint_torques[2],
                o.angular_velocity[0],
                o.linear_acceleration[2],
                2.0 * o.orientation[0],  # a small rotation about x: 2 q_x [rad]
            )
        )
    sample = np.std(np.array(rows), axis=0)
    asked = (
        params.encoder_noise,
        params.joint_velocity_noise,
        params.joint_torque_noise,
        params.gyro_noise,
        params.accelerometer_noise,
        params.orientation_noise,
    )
    np.testing.assert_allclose(sample, asked, rtol=0.03)


def test_the_same_seed_gives_the_same_noise_and_another_seed_other_noise():
    def draws(seed):
        sensors = Sensors(SensorParameters(), seed=seed, joints=JOINTS)
        return [sensors.read(*_reading(0.0)).joint_positions for _ in range(5)]

    assert draws(3) == draws(3)
    assert draws(3) != draws(4)
    assert all(math.isfinite(v) for row in draws(3) for v in row)


def test_rows_are_the_noise_rows_advance_gives_across_blocks():
    """A loop that takes a chunk of rows at once reads what step-by-step reads would."""
    params = SensorParameters(encoder_noise=0.01, gyro_bias=(0.1, 0.0, -0.2))
    one, chunked = Sensors(params, seed=4), Sensors(params, seed=4)
    expected = []
    for _ in range(3000):
        index = one.advance()  # draws a block into one.block when the last is spent
        expected.append(one.block[index])
    taken = [chunked.rows(count) for count in (1000, 30, 1, 1969)]
    np.testing.assert_array_equal(np.vstack(taken), expected)
    assert chunked.advance() == one.advance()
