"""The slip-aware ground speed (``estimation.ground_speed``) against hand-derived cases."""

import pytest

from wbr_dyn.estimation.ground_speed import GroundSpeed, GroundSpeedParameters
from wbr_dyn.exceptions import ParameterError

DT = 0.001  # [s]


def test_starts_from_odometry_and_follows_a_consistent_acceleration_exactly():
    """Odometry v = a t and the IMU's a agree: no slip, and v_hat = a t at every step
    (the odometry term is zero)."""
    estimator = GroundSpeed()
    acceleration = 2.0  # [m/s^2]
    assert estimator.step(0.3, acceleration, DT) == 0.3
    for k in range(1, 1000):
        speed = estimator.step(0.3 + acceleration * k * DT, acceleration, DT)
        assert speed == pytest.approx(0.3 + acceleration * k * DT, abs=1e-12)
    assert not estimator.slipping


def test_accelerometer_bias_leaves_the_steady_error_tau_times_the_bias():
    """v_hat' = b + (v - v_hat) / tau with v constant: v_hat - v -> tau b."""
    tau, bias = 0.2, 0.05  # [s], [m/s^2]
    estimator = GroundSpeed(GroundSpeedParameters(time_constant=tau))
    for _ in range(round(5.0 / DT)):  # 25 time constants
        speed = estimator.step(1.0, bias, DT)
    assert speed - 1.0 == pytest.approx(tau * bias, rel=1e-2)


def test_a_wheel_spin_is_a_slip_and_the_estimate_keeps_the_robots_speed():
    """The wheels' odometry jumps 2 m/s (a free spin) while the accelerometer reads the
    robot at rest: slipping from the first step, and v_hat stays at 0; the spin's end
    (odometry back to 0) ends the slip."""
    estimator = GroundSpeed(GroundSpeedParameters(slip_speed=0.5))
    estimator.step(0.0, 0.0, DT)
    for _ in range(300):
        assert estimator.step(2.0, 0.0, DT) == 0.0
        assert estimator.slipping
        assert estimator.slip == 2.0
    estimator.step(0.0, 0.0, DT)
    assert not estimator.slipping


def test_the_slip_ends_once_within_half_the_slip_speed():
    estimator = GroundSpeed(GroundSpeedParameters(slip_speed=0.5))
    estimator.step(0.0, 0.0, DT)
    estimator.step(0.6, 0.0, DT)
    assert estimator.slipping
    estimator.step(0.3, 0.0, DT)  # 0.3 > 0.25: still off
    assert estimator.slipping
    estimator.step(0.2, 0.0, DT)  # within half: odometry again
    assert not estimator.slipping


def test_a_slip_longer_than_max_slip_time_takes_odometry_again():
    """Past max_slip_time the disagreement is the accelerometer's drift: v_hat = v_odo."""
    estimator = GroundSpeed(GroundSpeedParameters(slip_speed=0.5, max_slip_time=0.1))
    estimator.step(0.0, 0.0, DT)
    estimator.step(1.0, 0.0, DT)  # the slip starts
    for _ in range(99):  # 0.099 s into it
        estimator.step(1.0, 0.0, DT)
    assert estimator.slipping and estimator.speed == 0.0
    speeds = [estimator.step(1.0, 0.0, DT) for _ in range(2)]  # 0.1 s, to the sum's rounding
    assert not estimator.slipping
    assert speeds[-1] == 1.0


def test_reset_starts_again_from_odometry():
    estimator = GroundSpeed()
    estimator.step(0.0, 0.0, DT)
    estimator.step(3.0, 0.0, DT)
    estimator.reset()
    assert estimator.step(0.7, 5.0, DT) == 0.7
    assert not estimator.slipping


@pytest.mark.parametrize("name", ["time_constant", "slip_speed", "max_slip_time"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_parameters_must_be_positive(name, value):
    with pytest.raises(ParameterError, match=name):
        GroundSpeedParameters(**{name: value})


# The thresholds' edges, on numbers exact in binary floating point (no acceleration, so
# the slip is exactly v_odo - v_hat): slip_speed 0.5 m/s, half of it 0.25 m/s.
EDGES = GroundSpeedParameters(time_constant=0.2, slip_speed=0.5, max_slip_time=0.5)


def test_the_slip_reads_zero_after_the_first_step_and_after_a_reset():
    """The first step takes odometry as it is: no slip yet, whatever the reset left."""
    estimate = GroundSpeed(EDGES)
    assert estimate.slip == 0.0 and estimate.slipping is False
    estimate.step(3.0, 0.0, 0.25)
    assert estimate.slip == 0.0
    estimate.step(0.0, 0.0, 0.25)  # 3 m/s off: a slip
    assert estimate.slip == -3.0 and estimate.slipping
    estimate.reset()
    assert estimate.slip == 0.0 and estimate.slipping is False


def test_odometry_exactly_slip_speed_off_is_not_a_slip():
    estimate = GroundSpeed(EDGES)
    estimate.step(0.0, 0.0, 0.001)
    estimate.step(0.5, 0.0, 0.001)
    assert not estimate.slipping


def test_a_slip_ends_at_exactly_half_the_slip_speed():
    estimate = GroundSpeed(EDGES)
    estimate.step(0.0, 0.0, 0.001)
    estimate.step(1.0, 0.0, 0.001)
    assert estimate.slipping and estimate.speed == 0.0  # the wheels are not trusted
    estimate.step(0.25, 0.0, 0.001)
    assert not estimate.slipping


def test_a_slip_lasting_exactly_max_slip_time_takes_odometry_again():
    """0.25 s steps: the slip's time reaches 0.5 s exactly at the third step."""
    estimate = GroundSpeed(EDGES)
    estimate.step(0.0, 0.0, 0.25)
    estimate.step(2.0, 0.0, 0.25)  # the slip starts, its time at 0
    estimate.step(2.0, 0.0, 0.25)  # 0.25 s
    assert estimate.slipping and estimate.speed == 0.0
    assert estimate.step(2.0, 0.0, 0.25) == 2.0  # 0.5 s: odometry again
    assert not estimate.slipping


def test_a_step_longer_than_the_time_constant_lands_on_odometry_without_overshoot():
    """dt >= tau: the pull's gain min(dt / tau, 1) is 1, v_hat = v_odo."""
    estimate = GroundSpeed(EDGES)
    estimate.step(0.0, 0.0, 0.001)
    assert estimate.step(0.3, 0.0, 0.4) == 0.3
