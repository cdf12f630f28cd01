"""The WIP model and LQR against scipy, and the gain schedule."""

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn.control.balance_controller import (
    BalanceController,
    BalanceInput,
    BalanceParameters,
    GainSchedule,
)
from wbr_dyn.control.lqr import lqr_gain
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.model.wheeled_inverted_pendulum import PendulumParameters, pendulum_parameters


@pytest.mark.parametrize(("a", "b", "q", "r"), [(2.0, 0.5, 3.0, 0.1), (-1.0, 2.0, 1.0, 4.0)])
def test_lqr_gain_of_a_scalar_system_by_hand(a, b, q, r):
    """x' = a x + b u: the Riccati equation 2 a P - P^2 b^2 / r + q = 0 gives
    P = r (a + sqrt(a^2 + b^2 q / r)) / b^2 and K = b P / r."""
    p = r * (a + np.sqrt(a * a + b * b * q / r)) / (b * b)
    gain = lqr_gain(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]))
    assert gain[0, 0] == pytest.approx(b * p / r, rel=1e-10)


def test_lqr_gain_refuses_an_unstabilisable_system():
    """An unstable mode the input cannot reach: no stabilising solution."""
    a = np.diag([1.0, -1.0])
    b = np.array([[0.0], [1.0]])
    with pytest.raises(ParameterError, match="no stabilising solution"):
        lqr_gain(a, b, np.eye(2), np.eye(1))


@pytest.mark.parametrize("leg_length", [0.1, 0.2, 0.26])
def test_pendulum_is_unstable_and_the_lqr_stabilises_it(robot, leg_length):
    pendulum = pendulum_parameters(robot, leg_length)
    assert pendulum.pendulum_mass == pytest.approx(robot.parameters.supported_mass)
    a, b = pendulum.linear_model()
    assert np.max(np.linalg.eigvals(a).real) > 1.0  # falls over
    gain = lqr_gain(a, b, np.eye(4), np.eye(1))
    assert np.max(np.linalg.eigvals(a - b @ gain).real) < 0.0


def test_pendulum_height_grows_with_leg_length(robot):
    heights = [pendulum_parameters(robot, length).com_height for length in (0.1, 0.15, 0.2, 0.25)]
    assert np.all(np.diff(heights) > 0.04)


def test_linear_model_against_a_hand_derived_case():
    """No wheel inertia, point pendulum: thetadd = (M + m) g theta / (m_w l) for tau = 0."""
    pendulum = PendulumParameters(0.2, 10.0, 0.3, 1e-12, 2.0, 1e-12, 0.1, 9.81)
    a, _ = pendulum.linear_model()
    assert a[3, 1] == pytest.approx((10.0 + 2.0) * 9.81 / (2.0 * 0.3), rel=1e-6)
    assert a[2, 1] == pytest.approx(-10.0 * 9.81 / 2.0, rel=1e-6)


def test_schedule_interpolates_between_grid_points(robot):
    schedule = GainSchedule(robot, BalanceParameters())
    lengths = schedule.lengths
    middle = 0.5 * (lengths[3] + lengths[4])
    gains, feedforward = schedule.at(middle)
    np.testing.assert_allclose(gains, 0.5 * (schedule.gains[3] + schedule.gains[4]), rtol=1e-12)
    np.testing.assert_allclose(
        feedforward, 0.5 * (schedule.feedforwards[3] + schedule.feedforwards[4]), rtol=1e-12
    )
    below, _ = schedule.at(0.0)
    np.testing.assert_allclose(below, schedule.gains[0])


def test_yaw_gains_place_the_yaw_mode_of_the_model(robot):
    """Yaw inertia summed link by link (not Pinocchio's centroidal routine), then
    (b / r) Y = I_eff psi'' closed with the gains has its mode at the bandwidth."""
    controller = BalanceController(robot)
    middle = 0.5 * (controller.schedule.lengths[0] + controller.schedule.lengths[-1])
    model, data = robot.model, robot.model.createData()
    q = balanced_stance(robot, middle).q
    pin.forwardKinematics(model, data, q)
    com = pin.centerOfMass(model, data, q)
    yaw_inertia = 0.0
    for joint in range(1, model.njoints):
        inertia = data.oMi[joint].act(model.inertias[joint])
        offset = inertia.lever - com
        yaw_inertia += inertia.inertia[2, 2] + inertia.mass * (offset[0] ** 2 + offset[1] ** 2)
    params = robot.parameters
    half_track = params.hip_lateral_offset + params.wheel_lateral_offset
    ratio = params.wheel_radius / half_track
    effective = yaw_inertia + 2 * params.wheel_axial_inertia / ratio**2
    k_yaw, k_rate = controller.yaw_gains
    # psi'' = (1 / ratio) (k_yaw e - k_rate psi') / I_eff
    stiffness, damping = k_yaw / (ratio * effective), k_rate / (ratio * effective)
    assert np.sqrt(stiffness) == pytest.approx(BalanceParameters().yaw_bandwidth, rel=1e-6)
    assert damping / (2 * np.sqrt(stiffness)) == pytest.approx(0.7, rel=1e-6)


def test_feedforward_is_the_linear_models_steady_acceleration(robot):
    """x = [0, theta_ref, 0, 0], u = tau_ref per m/s^2: xdd = 1, thetadd = 0."""
    schedule = GainSchedule(robot, BalanceParameters())
    for index in (0, len(schedule.lengths) // 2, len(schedule.lengths) - 1):
        a, b = pendulum_parameters(robot, float(schedule.lengths[index])).linear_model()
        lean, torque = schedule.feedforwards[index]
        derivative = a @ np.array([0.0, lean, 0.0, 0.0]) + b[:, 0] * torque
        np.testing.assert_allclose(derivative, [0.0, 0.0, 1.0, 0.0], atol=1e-12)


def _standing_input(robot, wheel_velocity: float = 0.0, speed_command: float = 0.0):
    stance = balanced_stance(robot, robot.nominal_leg_length())
    left = robot.leg_configuration(stance.q, "left")
    right = robot.leg_configuration(stance.q, "right")
    return BalanceInput(
        hip_angles=(left[0], right[0]),
        knee_angles=(left[1], right[1]),
        hip_velocities=(0.0, 0.0),
        knee_velocities=(0.0, 0.0),
        wheel_angles=(0.0, 0.0),
        wheel_velocities=(wheel_velocity, wheel_velocity),
        rotation=tuple(pin.Quaternion(stance.q[3:7]).toRotationMatrix().reshape(-1)),
        angular_velocity=(0.0, 0.0, 0.0),
        speed_command=speed_command,
    )


def test_a_speed_ramp_asks_for_the_feedforward_torque(upkie):
    """A command rising by a dt per period, the robot at rest: the second step's total
    torque changes by tau_ref a, the lean term's k_theta theta_ref a, the speed term's
    k_v a dt and the position term's k_x a dt^2."""
    controller = BalanceController(upkie, BalanceParameters.for_robot(upkie))
    acceleration, dt = 0.2, 1e-3  # [m/s^2], [s]
    first = controller.step(_standing_input(upkie, speed_command=0.0), dt)
    second = controller.step(_standing_input(upkie, speed_command=acceleration * dt), dt)
    gains, (lean_per, torque_per) = controller.schedule.at(upkie.nominal_leg_length())
    k_x, k_lean, k_speed, _ = gains
    expected = acceleration * (torque_per + k_lean * lean_per + k_speed * dt + k_x * dt * dt)
    total = sum(second.wheel_torque) - sum(first.wheel_torque)
    assert total == pytest.approx(expected, rel=1e-9)
