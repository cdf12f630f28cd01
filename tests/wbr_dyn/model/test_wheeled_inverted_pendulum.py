"""The wheeled inverted pendulum's linear model against hand-derived cases."""

import numpy as np
import pytest

from wbr_dyn import ParameterError
from wbr_dyn.model.wheeled_inverted_pendulum import PendulumParameters, pendulum_parameters

G = 9.81
# m = 1 kg at l = 0.5 m with I_p = 0.25 kg m^2; wheels m_w = 1 kg, I_w = 0.25 kg m^2,
# r = 0.5 m: the mass matrix of (x, theta) is [[m_w + I_w / r^2 + m, m l], [m l, m l^2 +
# I_p]] = [[3, 0.5], [0.5, 0.5]], its determinant 1.25.
HAND = PendulumParameters(0.3, 1.0, 0.5, 0.25, 1.0, 0.25, 0.5, G)


def test_the_falling_mode_is_the_hand_derived_one():
    """At rest the wheel free, theta grows as exp(lambda t) with lambda^2 = m g l A /
    det = 0.5 g x 3 / 1.25 = 1.2 g; x and its rate add two zero poles."""
    a, _ = HAND.linear_model()
    poles = np.sort_complex(np.linalg.eigvals(a))
    rate = np.sqrt(1.2 * G)
    np.testing.assert_allclose(poles, [-rate, 0.0, 0.0, rate], atol=1e-9)
    np.testing.assert_allclose(a[:2], [[0, 0, 1, 0], [0, 0, 0, 1]], atol=0.0)


def test_a_wheel_torque_accelerates_as_the_hand_solve():
    """1 N m on the wheels pushes the ground with 1 / r = 2 N and the body back with -1 N m:
    [3, 0.5; 0.5, 0.5] [xdd, thetadd] = [2, -1] gives xdd = 1.2 m/s^2, thetadd = -3.2
    rad/s^2."""
    _, b = HAND.linear_model()
    np.testing.assert_allclose(b[:, 0], [0.0, 0.0, 1.2, -3.2], atol=1e-12)


def test_the_robots_pendulum_has_both_wheels(robot):
    """Both wheels' mass and axial inertia, at the leg length asked for."""
    params = robot.parameters
    length = robot.nominal_leg_length()
    pendulum = pendulum_parameters(robot, length)
    assert pendulum.leg_length == length
    assert pendulum.wheel_mass == pytest.approx(2.0 * params.wheel_mass, rel=1e-12)
    assert pendulum.wheel_inertia == pytest.approx(2.0 * params.wheel_axial_inertia, rel=1e-12)


def test_a_smaller_wheel_weighs_its_inertia_by_one_over_r_squared_by_hand():
    """r = 0.25 m: M = [[m_w + I_w / r^2 + m, m l], [m l, m l^2 + I_p]] = [[6, 0.5],
    [0.5, 0.5]] and the wheel torque's forces (1 / r, -1) = (4, -1): the accelerations
    per N m are M^-1 (4, -1) = (10, -32) / 11."""
    small = PendulumParameters(0.3, 1.0, 0.5, 0.25, 1.0, 0.25, 0.25, G)
    _, b = small.linear_model()
    np.testing.assert_allclose(b[:, 0], [0.0, 0.0, 10.0 / 11.0, -32.0 / 11.0], atol=1e-12)


def test_a_bad_parameter_is_refused_by_name():
    with pytest.raises(ParameterError, match=r"^pendulum_mass must be > 0"):
        PendulumParameters(0.3, 0.0, 0.5, 0.25, 1.0, 0.25, 0.5, G)
