"""The head's vertical velocity filter against hand-integrated cases and the planar leg's
kinematics by finite differences."""

import math

import pytest

from wbr_dyn.estimation.head_velocity_filter import (
    HeadVelocityFilter,
    relative_vertical_velocity,
)
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.model.planar_leg import PlanarLeg

LEG = PlanarLeg(0.14, 0.14)
G = 9.81  # [m/s^2]
TAU = 0.5  # [s]
DT = 0.01  # [s]


def _leg(q1: float, q2: float, dq1: float, dq2: float) -> LegSensors:
    return LegSensors(q1, q2, dq1, dq2, 0.0, 0.0, 0.0)


def _wheel_z_rate_by_differences(q1, q2, dq1, dq2, h=1e-6):
    """d/dt of the wheel's body-frame z, central differences along the joint motion."""
    ahead = LEG.wheel_position(q1 + h * dq1, q2 + h * dq2)
    behind = LEG.wheel_position(q1 - h * dq1, q2 - h * dq2)
    return (ahead[1] - behind[1]) / (2.0 * h)


def test_the_relative_velocity_is_minus_the_axles_mean_vertical_rate_upright():
    """Upright (body z along world z): the head rises as fast as the axles sink in the
    body frame, the mean of the two legs."""
    left, right = _leg(0.4, 0.9, 0.3, -1.2), _leg(0.5, 1.0, -0.2, 0.7)
    expected = -0.5 * (
        _wheel_z_rate_by_differences(0.4, 0.9, 0.3, -1.2)
        + _wheel_z_rate_by_differences(0.5, 1.0, -0.2, 0.7)
    )
    got = relative_vertical_velocity(LEG, (left, right), ImuReading(G))
    assert got == pytest.approx(expected, rel=1e-7)


def test_a_pitched_body_mixes_the_axles_forward_rate_in_by_the_body_x_axis():
    legs = (_leg(0.4, 0.9, 0.3, -1.2),) * 2
    v_x, v_z = LEG.wheel_velocity(0.4, 0.9, 0.3, -1.2)
    pitch = 0.2  # [rad], nose down: the body x axis points down by sin(pitch)
    imu = ImuReading(G, body_x_axis_z=-math.sin(pitch), body_z_axis_z=math.cos(pitch))
    expected = -(-math.sin(pitch) * v_x + math.cos(pitch) * v_z)
    assert relative_vertical_velocity(LEG, legs, imu) == pytest.approx(expected, rel=1e-12)


def test_a_leg_with_a_non_finite_sample_adds_nothing():
    good = _leg(0.4, 0.9, 0.3, -1.2)
    half = relative_vertical_velocity(LEG, (good, _leg(0.4, math.nan, 0.0, 0.0)), ImuReading(G))
    both = relative_vertical_velocity(LEG, (good, good), ImuReading(G))
    assert half == pytest.approx(0.5 * both, rel=1e-12)


def test_reset_holds_the_head_at_rest():
    head = HeadVelocityFilter(LEG, TAU, G)
    assert head.velocity == 0.0
    head.update((_leg(0.4, 0.9, 0.3, -1.2),) * 2, ImuReading(G + 3.0), DT)
    assert head.velocity != 0.0
    head.reset()
    assert head.velocity == 0.0


def test_one_step_on_the_ground_sums_the_integrated_acceleration_and_the_low_passed_rate():
    """From rest: v_hp = dt (s_z - g), v_lp = dt / tau v_rel, v_hat their sum."""
    legs = (_leg(0.4, 0.9, 0.3, -1.2),) * 2
    imu = ImuReading(G + 2.0)
    relative = relative_vertical_velocity(LEG, legs, imu)
    head = HeadVelocityFilter(LEG, TAU, G)
    first = head.update(legs, imu, DT)
    assert first == pytest.approx(DT * 2.0 + DT / TAU * relative, rel=1e-12)
    # The second step leaks the integral by v_hp / tau and pulls v_lp on towards v_rel.
    high = DT * 2.0
    high += DT * (2.0 - high / TAU)
    low = DT / TAU * relative
    low += DT / TAU * (relative - low)
    assert head.update(legs, imu, DT) == pytest.approx(high + low, rel=1e-12)


def test_airborne_integrates_without_the_leak_and_holds_the_leg_rate_part():
    """In the air the legs' rate is not the head's over the ground: the low-passed part
    holds its value, and the acceleration integrates without the leak (free fall)."""
    legs = (_leg(0.4, 0.9, 0.3, -1.2),) * 2
    head = HeadVelocityFilter(LEG, TAU, G)
    for _ in range(20):
        head.update(legs, ImuReading(G), DT)  # at rest on the ground: v_hp stays 0
    low = head.velocity
    assert low != 0.0
    for step in range(1, 11):
        velocity = head.update(legs, ImuReading(0.0), DT, airborne=True)
        assert velocity == pytest.approx(low - G * DT * step, rel=1e-12)


def test_a_non_finite_accelerometer_sample_leaves_the_integral_unchanged():
    legs = (_leg(0.4, 0.9, 0.0, 0.0),) * 2  # joints still: v_rel = 0
    head = HeadVelocityFilter(LEG, TAU, G)
    head.update(legs, ImuReading(G + 1.0), DT)
    assert head.update(legs, ImuReading(math.nan), DT) == pytest.approx(DT * 1.0, rel=1e-12)
