"""The wheels' path velocity estimate against hand-derived responses and scipy's."""

import math

import numpy as np
import pytest
from scipy import signal

from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.estimation.wheel_path_velocity import WheelPathVelocity

DT = 0.001  # [s]
TAU = 2.0  # [s]
G = 9.81  # [m/s^2]


@pytest.fixture
def leg(robot):
    return robot.planar_leg


def _legs(leg, length: float, rate: float) -> tuple[LegSensors, LegSensors]:
    """Both legs at ``length`` [m] growing at ``rate`` [m/s], the wheel under the hip."""
    q1, q2 = leg.inverse_kinematics(length, 0.0)
    ahead = leg.inverse_kinematics(length + rate * 1e-6, 0.0)
    dq1, dq2 = ((a - b) / 1e-6 for a, b in zip(ahead, (q1, q2), strict=True))
    sensors = LegSensors(q1, q2, dq1, dq2, 0.0, 0.0, 0.0)
    return sensors, sensors


def _run(leg, time, wheel_velocity, length, length_rate, bias=0.0, estimator=None):
    """V_hat at each sample for a wheel path of ``wheel_velocity`` [m/s] and legs of
    ``length`` [m]: the head's acceleration is the derivative of both."""
    estimator = estimator or WheelPathVelocity(leg, TAU, G)
    head_velocity = wheel_velocity + length_rate
    acceleration = np.gradient(head_velocity, time)
    out = np.empty(len(time))
    for k in range(len(time)):
        imu = ImuReading(G + acceleration[k] + bias, 0.0, 1.0)
        out[k] = estimator.update(_legs(leg, length[k], length_rate[k]), imu, DT)
    return out


def test_wheel_motion_with_rigid_legs_is_v_through_two_washouts(leg):
    """Legs fixed, the wheels (and the head) rising and falling: V_hat = E v_w, E the
    two washouts, as scipy's lsim gives it."""
    time = np.arange(0.0, 12.0, DT)
    velocity = 0.05 * np.sin(2.0 * math.pi * 0.5 * time)
    length = np.full(len(time), 0.2)
    found = _run(leg, time, velocity, length, np.zeros(len(time)))
    washouts = signal.lti([TAU * TAU, 0.0, 0.0], np.polymul([TAU, 1.0], [TAU, 1.0]))
    expected = signal.lsim(washouts, velocity, time)[1]
    assert np.max(np.abs(found - expected)) < 2e-4  # [m/s] of a 50 mm/s swing


def test_legs_moving_over_still_wheels_give_no_wheel_velocity(leg):
    """The head rides up and down on its legs over still wheels: the IMU and the
    encoders see the same motion, and the wheels' path does not move."""
    time = np.arange(0.0, 6.0, DT)
    omega = 2.0 * math.pi * 1.0  # [rad/s]; from rest, as the estimator starts
    length = 0.2 + 0.02 * (1.0 - np.cos(omega * time))
    rate = 0.02 * omega * np.sin(omega * time)
    found = _run(leg, time, np.zeros(len(time)), length, rate)
    assert np.max(np.abs(found)) < 1e-3  # [m/s], against a 126 mm/s leg rate


def test_an_uncalibrated_bias_leaves_no_offset_hand_derived(leg):
    """A bias b from t = 0: the first washout gives b tau (1 - e^(-t/tau)), the second
    takes it out: V_hat = b t e^(-t/tau), peak b tau / e at t = tau, then zero."""
    time = np.arange(0.0, 30.0, DT)
    zero = np.zeros(len(time))
    found = _run(leg, time, zero, np.full(len(time), 0.2), zero, bias=0.3)
    expected = 0.3 * time * np.exp(-time / TAU)
    assert np.max(np.abs(found - expected)) < 2e-3  # [m/s] of a 0.22 m/s peak
    assert abs(found[-1]) < 0.3 * 30.0 * math.exp(-15.0) + 1e-4


def test_calibration_finds_the_bias_while_the_head_still_settles(leg):
    """Standing with the head bobbing on its legs (its velocity changes over the window),
    the mean of s_z - g is off; the regression of its integral less v_rel is not."""
    estimator = WheelPathVelocity(leg, TAU, G)
    time = np.arange(0.0, 0.5, DT)
    length = 0.2 + 0.003 * np.exp(-time / 0.1) * np.cos(20.0 * time)
    rate = np.gradient(length, time)
    acceleration = np.gradient(rate, time)
    for k in range(len(time)):
        imu = ImuReading(G + acceleration[k] + 0.25, 0.0, 1.0)
        estimator.calibrate(_legs(leg, length[k], rate[k]), imu, DT)
    assert estimator.bias == pytest.approx(0.25, abs=2e-3)
    mean_reading = 0.25 + np.mean(acceleration)
    assert abs(mean_reading - 0.25) > 0.05  # what a plain mean would have taken


def test_non_finite_readings_change_nothing(leg):
    estimator = WheelPathVelocity(leg, TAU, G)
    legs = _legs(leg, 0.2, 0.0)
    estimator.update(legs, ImuReading(G + 1.0, 0.0, 1.0), DT)
    before = estimator.velocity
    bad = LegSensors(math.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert estimator.update((bad, bad), ImuReading(math.nan, 0.0, 1.0), DT) == before
    assert estimator.calibrate((bad, bad), ImuReading(math.nan, 0.0, 1.0), DT) == 0.0


def test_restart_empties_the_filters_and_keeps_the_calibrated_bias(leg):
    estimator = WheelPathVelocity(leg, TAU, G)
    legs = _legs(leg, 0.2, 0.0)
    for _ in range(300):
        estimator.calibrate(legs, ImuReading(G + 0.1, 0.0, 1.0), DT)
    estimator.update(legs, ImuReading(G + 2.0, 0.0, 1.0), DT)
    assert estimator.velocity != 0.0
    estimator.restart()
    assert estimator.velocity == 0.0
    assert estimator.bias == pytest.approx(0.1, abs=1e-9)
    # At rest after the restart, the bias is taken out: nothing moves.
    assert estimator.update(legs, ImuReading(G + 0.1, 0.0, 1.0), DT) == pytest.approx(
        0.0, abs=1e-12
    )


def test_in_the_air_the_integrator_does_not_leak_hand_derived(leg):
    """Free fall (s_z = 0) over still legs, two steps from rest: the first washout's input
    is the integral itself, -g dt then -2 g dt in the air, -2 g dt + g dt^2 / tau on the
    ground (the leak); each output is that step's change less dt / tau of the last one."""
    still = _legs(leg, 0.2, 0.0)
    falling = ImuReading(0.0, 0.0, 1.0)
    dt = 0.1  # [s], long enough for the leak to show far above rounding
    air = WheelPathVelocity(leg, TAU, G)
    assert air.update(still, falling, dt, airborne=True) == pytest.approx(-G * dt, rel=1e-12)
    second = air.update(still, falling, dt, airborne=True)
    assert second == pytest.approx(-2 * G * dt + G * dt * dt / TAU, rel=1e-12)
    ground = WheelPathVelocity(leg, TAU, G)
    ground.update(still, falling, dt)
    leaked = -2 * G * dt + G * dt * dt / TAU  # the integral after two steps
    expected = -G * dt + (leaked + G * dt) + dt / TAU * G * dt
    assert ground.update(still, falling, dt) == pytest.approx(expected, rel=1e-12)


def test_the_bias_is_the_least_squares_slope_once_three_samples_are_in(leg):
    """Standing still with a 0.3 m/s^2 bias: y(t) = 0.3 t, the slope of three points is
    exactly 0.3; with two it is not yet estimated (0)."""
    still = _legs(leg, 0.2, 0.0)
    estimator = WheelPathVelocity(leg, TAU, G)
    biased = ImuReading(G + 0.3, 0.0, 1.0)
    assert estimator.calibrate(still, biased, DT) == 0.0
    assert estimator.calibrate(still, biased, DT) == 0.0
    assert estimator.calibrate(still, biased, DT) == pytest.approx(0.3, rel=1e-9)


def test_calibration_skips_a_sample_with_a_non_finite_leg(leg):
    still = _legs(leg, 0.2, 0.0)
    broken = (LegSensors(math.nan, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0), still[1])
    estimator = WheelPathVelocity(leg, TAU, G)
    biased = ImuReading(G + 0.3, 0.0, 1.0)
    for _ in range(3):
        estimator.calibrate(still, biased, DT)
    assert estimator.calibrate(broken, biased, DT) == pytest.approx(0.3, rel=1e-9)
    assert estimator.calibrate(still, biased, DT) == pytest.approx(0.3, rel=1e-9)


def test_calibration_samples_at_one_instant_leave_the_bias_unestimated(leg):
    """A zero period (repeated time stamps): the times have no spread, no slope is fitted."""
    still = _legs(leg, 0.2, 0.0)
    estimator = WheelPathVelocity(leg, TAU, G)
    for _ in range(5):
        assert estimator.calibrate(still, ImuReading(G + 0.3, 0.0, 1.0), 0.0) == 0.0


def test_calibration_skips_a_sample_with_a_non_finite_accelerometer(leg):
    still = _legs(leg, 0.2, 0.0)
    estimator = WheelPathVelocity(leg, TAU, G)
    biased = ImuReading(G + 0.3, 0.0, 1.0)
    for _ in range(3):
        estimator.calibrate(still, biased, DT)
    assert estimator.calibrate(still, ImuReading(math.nan, 0.0, 1.0), DT) == pytest.approx(0.3)
    assert estimator.calibrate(still, biased, DT) == pytest.approx(0.3, rel=1e-9)
