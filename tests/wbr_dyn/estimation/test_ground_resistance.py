"""The ground-resistance observer (``estimation.ground_resistance``) against hand-derived cases."""

import math

import pytest

from wbr_dyn.estimation.ground_resistance import GroundResistance, GroundResistanceParameters
from wbr_dyn.exceptions import ParameterError

DT = 0.001  # [s]
RADIUS = 0.1  # [m]
ROLLING_MASS = 20.0  # [kg] m_x
COUPLING = 3.0  # [kg m] M l


def _observer(time_constant=0.2):
    params = GroundResistanceParameters(time_constant=time_constant)
    return GroundResistance(params, ROLLING_MASS, RADIUS)


def test_held_still_under_a_torque_it_rises_to_that_torque_as_a_backward_euler_lag():
    """A wheel held still under tau = 5 N m (a curb): D = tau / r, so r D_hat follows
    5 (1 - (T / (T + dt))^k) k steps after the first sample (which starts the filters),
    the backward-Euler step response."""
    observer = _observer(time_constant=0.2)
    beta = 0.2 / (0.2 + DT)
    for k in range(2001):
        torque = observer.step(5.0, 0.0, 0.0, COUPLING, DT)
        assert torque == pytest.approx(5.0 * (1.0 - beta**k), rel=1e-12, abs=1e-15)
    assert torque == pytest.approx(5.0, rel=1e-4)  # ten time constants


def test_a_torque_that_drives_the_model_exactly_meets_no_resistance():
    """v = 0.3 + a t and thetad = b t under tau = r (m_x a + M l b): D = 0, so D_hat = 0
    at every step (the filters' lags cancel term by term)."""
    observer = _observer()
    acceleration, lean_acceleration = 1.5, -0.8  # [m/s^2], [rad/s^2]
    torque = RADIUS * (ROLLING_MASS * acceleration + COUPLING * lean_acceleration)
    for k in range(2000):
        speed, lean_rate = 0.3 + acceleration * k * DT, lean_acceleration * k * DT
        assert observer.step(torque, speed, lean_rate, COUPLING, DT) == pytest.approx(0.0, abs=1e-9)


def test_a_grade_is_read_as_its_weight_along_the_ground():
    """Rolling at a steady 0.5 m/s up a 10 deg ramp, the wheels hold W r sin(alpha):
    D_hat -> W sin(alpha), m_x g sin(alpha) here."""
    observer = _observer()
    holding = RADIUS * ROLLING_MASS * 9.81 * math.sin(math.radians(10.0))  # [N m]
    for _ in range(3000):
        torque = observer.step(holding, 0.5, 0.0, COUPLING, DT)
    assert torque == pytest.approx(holding, rel=1e-6)


def test_an_unexplained_deceleration_is_resistance():
    """No torque, and the robot slows at 1 m/s^2 (something pushes back on it):
    D = -m_x xdd = 20 N, r D_hat -> 2 N m."""
    observer = _observer()
    for k in range(3000):
        torque = observer.step(0.0, 3.0 - 1.0 * k * DT, 0.0, COUPLING, DT)
    assert torque == pytest.approx(RADIUS * ROLLING_MASS * 1.0, rel=1e-6)


def test_reset_starts_again_at_rest_on_the_next_sample():
    """After reset the first sample starts the filters: a jump in speed across the
    reset reads as no acceleration, and the next torque enters the low-pass alone."""
    observer = _observer()
    for _ in range(500):
        observer.step(4.0, 0.0, 0.0, COUPLING, DT)
    observer.reset()
    assert observer.torque == 0.0
    alpha = DT / (0.2 + DT)
    assert observer.step(0.0, 2.0, 0.1, COUPLING, DT) == 0.0
    assert observer.step(1.0, 2.0, 0.1, COUPLING, DT) == pytest.approx(alpha * 1.0, rel=1e-12)


def test_bad_parameters_are_refused_by_name():
    with pytest.raises(ParameterError, match=r"^time_constant must be > 0, got 0\.0$"):
        GroundResistanceParameters(time_constant=0.0)
    with pytest.raises(ParameterError, match=r"^rolling_mass must be > 0, got 0\.0$"):
        GroundResistance(GroundResistanceParameters(), 0.0, RADIUS)
    with pytest.raises(ParameterError, match=r"^wheel_radius must be > 0, got -0\.1$"):
        GroundResistance(GroundResistanceParameters(), ROLLING_MASS, -0.1)
