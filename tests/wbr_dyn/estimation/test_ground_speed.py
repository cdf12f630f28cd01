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
