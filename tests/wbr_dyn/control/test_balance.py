"""The WIP model and LQR against scipy, the gain schedule, and the balance's lean and hip
feedforward against Pinocchio."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn import load_robot_model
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
    gains, feedforward, _ = schedule.at(middle)
    np.testing.assert_allclose(gains, 0.5 * (schedule.gains[3] + schedule.gains[4]), rtol=1e-12)
    np.testing.assert_allclose(
        feedforward, 0.5 * (schedule.feedforwards[3] + schedule.feedforwards[4]), rtol=1e-12
    )
    below, _, _ = schedule.at(0.0)
    np.testing.assert_allclose(below, schedule.gains[0])
    above, _, gravity = schedule.at(10.0)
    np.testing.assert_allclose(above, schedule.gains[-1])
    assert gravity == schedule.gravity_torques[-1]
    last = 0.5 * (lengths[-2] + lengths[-1])
    gains, _, gravity = schedule.at(last)
    np.testing.assert_allclose(gains, 0.5 * (schedule.gains[-2] + schedule.gains[-1]), rtol=1e-12)
    expected = 0.5 * (schedule.gravity_torques[-2] + schedule.gravity_torques[-1])
    assert gravity == pytest.approx(expected, rel=1e-12)


def test_the_schedule_is_scipys_lqr_with_brysons_weights_on_the_fewest_grid(any_robot):
    """At the grid's ends and middle: K = R^-1 B^T P, P from scipy's Riccati solver, with
    Q = diag(x_max^-2, theta_max^-2, v_max^-2, thetad_max^-2) and R = tau_max^-2, and the
    gravity torque M g l of the pendulum; the grid spans the leg-length range with the
    fewest points no farther apart than schedule_step."""
    from scipy import linalg

    robot = any_robot
    params = dataclasses.replace(BalanceParameters.for_robot(robot), max_lean_rate=2.0)
    schedule = GainSchedule(robot, params)
    shortest, longest = robot.leg_length_range()
    lengths = schedule.lengths
    assert (lengths[0], lengths[-1]) == (shortest, longest)
    assert np.diff(lengths).max() <= params.schedule_step * (1 + 1e-12)
    assert (longest - shortest) / (len(lengths) - 2) > params.schedule_step
    bryson = [params.max_position_error, params.max_lean]
    bryson += [params.max_speed_error, params.max_lean_rate]
    q = np.diag(np.array(bryson) ** -2.0)
    r = np.array([[params.max_wheel_torque**-2.0]])
    for index in (0, len(lengths) // 2, len(lengths) - 1):
        pendulum = pendulum_parameters(robot, float(lengths[index]))
        a, b = pendulum.linear_model()
        expected = np.linalg.solve(r, b.T @ linalg.solve_continuous_are(a, b, q, r))[0]
        np.testing.assert_allclose(schedule.gains[index], expected, rtol=1e-6)
        mgl = pendulum.pendulum_mass * pendulum.gravity * pendulum.com_height
        assert schedule.gravity_torques[index] == pytest.approx(mgl, rel=1e-12)


def test_the_parameters_for_a_robot_scale_the_written_ones(robot, upkie):
    """DIABLO (s = 1) keeps the written defaults but for what its own figures give (the
    push's rate and largest torque, the wheels' effort); Upkie (r = 0.05 of 0.0935 m)
    gets lengths times s, speeds times sqrt(s) and the push's blocked frequency over
    sqrt(s), by hand."""
    from wbr_dyn.control import design_rules

    written = BalanceParameters()
    diablo = BalanceParameters.for_robot(robot)
    robot_own = {
        "rate": design_rules.push_rate(robot),
        "max_torque": design_rules.PUSH_TORQUE_SHARE * design_rules.wheel_torque(robot),
    }
    assert diablo == dataclasses.replace(
        written,
        push=dataclasses.replace(written.push, **robot_own),
        max_wheel_torque=robot.parameters.wheel_effort_limit,
    )
    small = BalanceParameters.for_robot(upkie)
    s = 0.05 / 0.0935
    ratios = {"max_position_error": s, "position_error_limit": s, "max_speed_error": s**0.5}
    for name, ratio in ratios.items():
        assert getattr(small, name) == pytest.approx(getattr(written, name) * ratio, rel=1e-9)
    ratios = {"threshold": s, "lag_threshold": s, "stopped_speed": s**0.5}
    ratios |= {"slip_speed": s**0.5, "blocked_frequency": s**-0.5}
    for name, ratio in ratios.items():
        expected = getattr(written.push, name) * ratio
        assert getattr(small.push, name) == pytest.approx(expected, rel=1e-9), name
    expected = written.ground_speed.slip_speed * s**0.5
    assert small.ground_speed.slip_speed == pytest.approx(expected, rel=1e-9)
    assert small.max_wheel_torque == upkie.parameters.wheel_effort_limit
    assert small.push.rate == design_rules.push_rate(upkie)
    upkie_torque = design_rules.PUSH_TORQUE_SHARE * design_rules.wheel_torque(upkie)
    assert small.push.max_torque == upkie_torque != written.push.max_torque


def test_a_bad_first_sample_holds_zero_torques(robot):
    """Nothing was commanded before: a NaN in the first sample gives zeros throughout."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    sensed = dataclasses.replace(_standing_input(robot), wheel_velocities=(math.nan, 0.0))
    output = controller.step(sensed, 1e-3)
    assert (output.hip_torque, output.wheel_torque) == ((0.0, 0.0), (0.0, 0.0))
    assert output.leg_length_offset == (0.0, 0.0)
    assert (output.lean, output.pitch, output.speed, output.position) == (0.0,) * 4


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
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    return BalanceInput(
        hip_angles=(left[0], right[0]),
        knee_angles=(left[1], right[1]),
        hip_velocities=(0.0, 0.0),
        knee_velocities=(0.0, 0.0),
        wheel_angles=(0.0, 0.0),
        wheel_velocities=(wheel_velocity, wheel_velocity),
        rotation=tuple(rotation.reshape(-1)),
        angular_velocity=(0.0, 0.0, 0.0),
        linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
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
    gains, (lean_per, torque_per), _ = controller.schedule.at(upkie.nominal_leg_length())
    k_x, k_lean, k_speed, _ = gains
    expected = acceleration * (torque_per + k_lean * lean_per + k_speed * dt + k_x * dt * dt)
    total = sum(second.wheel_torque) - sum(first.wheel_torque)
    assert total == pytest.approx(expected, rel=1e-9)


def test_lean_and_its_rate_against_pinocchio(any_robot):
    """Body pitched, legs apart, joints moving: the controller's lean is the angle from
    the world vertical of the line from the axles' midpoint to the carried CoM
    (Pinocchio's placements), and its lean rate that angle's finite difference."""
    from wbr_dyn.model.carried_com import carried_inertia

    robot = any_robot
    model, data = robot.model, robot.model.createData()
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    low, high = robot.knee_range()
    angles = {"left": (-0.5, 0.6 * low + 0.4 * high), "right": (-0.3, 0.45 * low + 0.55 * high)}
    rates = {"left": (0.4, -0.7), "right": (-0.2, 0.5)}
    pitch, pitch_rate = 0.15, -0.3

    def world_lean(t: float) -> float:
        q = pin.neutral(model)
        q[3:7] = [
            0.0,
            math.sin((pitch + pitch_rate * t) / 2),
            0.0,
            math.cos((pitch + pitch_rate * t) / 2),
        ]
        for side in robot.legs:
            (q1, q2), (dq1, dq2) = angles[side], rates[side]
            robot.set_leg_configuration(q, side, q1 + dq1 * t, q2 + dq2 * t)
        pin.framesForwardKinematics(model, data, q)
        com = carried_inertia(robot, data).lever
        axle = np.mean(
            [data.oMf[leg.wheel_center_frame_id].translation for leg in robot.legs.values()],
            axis=0,
        )
        return math.atan2(com[0] - axle[0], com[2] - axle[2])

    rotation = pin.rpy.rpyToMatrix(0.0, pitch, 0.0)
    output = controller.step(
        BalanceInput(
            hip_angles=(angles["left"][0], angles["right"][0]),
            knee_angles=(angles["left"][1], angles["right"][1]),
            hip_velocities=(rates["left"][0], rates["right"][0]),
            knee_velocities=(rates["left"][1], rates["right"][1]),
            wheel_angles=(0.0, 0.0),
            wheel_velocities=(0.0, 0.0),
            rotation=tuple(rotation.reshape(-1)),
            angular_velocity=(0.0, pitch_rate, 0.0),
            linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
        ),
        1e-3,
    )
    assert output.lean == pytest.approx(world_lean(0.0), abs=1e-12)
    step = 1e-6
    lean_rate = (world_lean(step) - world_lean(-step)) / (2 * step)
    assert output.lean_rate == pytest.approx(lean_rate, abs=1e-6)


@pytest.mark.parametrize("name", ["diablo", "upkie"])
def test_hip_feedforward_is_the_static_stances_hip_torque(request, name):
    """Standing balanced and level, still: each hip's torque is the one Pinocchio's
    static stance needs (the body's weight about the hips' axis, not the body
    frame's origin: Upkie's is above its hips)."""
    robot = request.getfixturevalue("robot" if name == "diablo" else "upkie")
    stance = balanced_stance(robot, robot.nominal_leg_length())
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    output = controller.step(_standing_input(robot), 1e-3)
    expected = [stance.joint_torques[side][0] for side in ("left", "right")]
    # Each half to 1e-4: the statics leave the split free (Upkie's legs differ by grams).
    assert sum(output.hip_torque) == pytest.approx(sum(expected), rel=1e-9)
    assert output.hip_torque == pytest.approx(expected, rel=1e-4)


def _moving_input(robot, pitch, pitch_rate, dq, spin):
    """Standing angles, a pitched body at ``pitch_rate``, both legs at ``dq`` = (dq1,
    dq2), wheels at ``spin`` [rad/s] and the accelerometer at rest (gravity only)."""
    stance = balanced_stance(robot, robot.nominal_leg_length())
    q1, q2 = robot.leg_configuration(stance.q, "left")
    rotation = pin.rpy.rpyToMatrix(0.0, pitch, 0.0)
    return BalanceInput(
        hip_angles=(q1, q1),
        knee_angles=(q2, q2),
        hip_velocities=(dq[0], dq[0]),
        knee_velocities=(dq[1], dq[1]),
        wheel_angles=(0.0, 0.0),
        wheel_velocities=(spin, spin),
        rotation=tuple(rotation.reshape(-1)),
        angular_velocity=(0.0, pitch_rate, 0.0),
        linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
    )


IMU_AT_ORIGIN = '<child link="imu"/>\n    <origin xyz="0 0 0"'


def test_odometry_moved_to_the_imu_by_the_legs_kinematics_against_finite_differences(
    any_robot,
):
    """The IMU at rest, the body pitching and the legs swinging: the wheels roll at the
    axle's world-x rate relative to the IMU, (d/dt) [R_y(theta) (axle - imu)]_x, taken
    here by central differences of the planar leg's positions. The estimator reads no
    disagreement from rest on, so the lever and the legs' rates move odometry to the
    IMU exactly."""
    _check_odometry_at_the_imu(any_robot)


def test_odometry_moved_to_an_imu_ahead_of_and_above_the_hips(modified_urdf):
    """The same with DIABLO's IMU 60 mm ahead of and 40 mm above the hips' axis."""
    path = modified_urdf((IMU_AT_ORIGIN, IMU_AT_ORIGIN.replace("0 0 0", "0.06 0 0.04")))
    _check_odometry_at_the_imu(load_robot_model(path))


def _check_odometry_at_the_imu(robot, spinning: bool = False) -> None:
    """``spinning``: the wheels turn 2 m/s faster than the legs' motion rolls them, so the
    LQR reads the IMU's speed (0) plus the axle's relative to it, not the wheels'."""
    stance = balanced_stance(robot, robot.nominal_leg_length())
    q1, q2 = robot.leg_configuration(stance.q, "left")
    pitch, pitch_rate, dq = 0.05, 0.3, (1.0, 0.5)
    hips = robot.hips_in_body()
    imu = robot.model.frames[robot.imu_frame_id].placement.translation - hips

    def relative_x(t: float) -> float:
        x, z = robot.planar_leg.wheel_position(q1 + dq[0] * t, q2 + dq[1] * t)
        theta = pitch + pitch_rate * t
        return math.cos(theta) * (x - imu[0]) + math.sin(theta) * (z - imu[2])

    h = 1e-5
    axle_speed = (relative_x(h) - relative_x(-h)) / (2 * h)  # [m/s] the IMU at rest
    radius = robot.parameters.wheel_radius
    spin = axle_speed / radius - pitch_rate + dq[0] + dq[1] + (2.0 / radius if spinning else 0.0)
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    controller.step(_moving_input(robot, pitch, 0.0, (0.0, 0.0), 0.0), 1e-3)  # at rest
    for _ in range(2):  # then moving, the IMU still at rest: v_hat stays 0
        output = controller.step(_moving_input(robot, pitch, pitch_rate, dq, spin), 1e-3)
    assert abs(axle_speed) > 0.05
    if not spinning:
        assert controller.ground_speed.slip == pytest.approx(0.0, abs=1e-7)
    assert output.speed == pytest.approx(axle_speed, rel=1e-9)


def test_in_a_wheel_spin_the_speed_is_the_imus_plus_the_axles_relative_to_it(any_robot):
    """The IMU at rest, the body pitching and the legs swinging, the wheels 2 m/s faster:
    the LQR reads the axle's speed relative to the IMU (finite differences), not the
    wheels' odometry."""
    _check_odometry_at_the_imu(any_robot, spinning=True)


def test_a_wheel_spin_reads_the_imus_speed_not_the_wheels(any_robot):
    """Still and level with the accelerometer at rest, the wheels spin at 2 m/s: the
    LQR reads the robot's speed (0), and below the slip speed odometry bit for bit."""
    robot = any_robot
    radius = robot.parameters.wheel_radius
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    controller.step(_moving_input(robot, 0.0, 0.0, (0.0, 0.0), 0.0), 1e-3)
    for _ in range(50):
        output = controller.step(_moving_input(robot, 0.0, 0.0, (0.0, 0.0), 2.0 / radius), 1e-3)
        assert output.speed == pytest.approx(0.0, abs=1e-9)
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    crawl = 0.2 / radius  # [rad/s] 0.2 m/s from the start: no disagreement
    for _ in range(50):
        output = controller.step(_moving_input(robot, 0.0, 0.0, (0.0, 0.0), crawl), 1e-3)
        assert output.speed == radius * crawl


def test_a_touchdown_reset_keeps_the_speed_estimate_and_a_full_reset_forgets_it(any_robot):
    """Still, the wheels spin at 2 m/s (a flight's spin): after reset(keep_speed=True)
    the LQR still reads the robot's speed (0), after reset() the spinning odometry."""
    robot = any_robot
    radius = robot.parameters.wheel_radius
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    controller.step(_moving_input(robot, 0.0, 0.0, (0.0, 0.0), 0.0), 1e-3)
    spinning = _moving_input(robot, 0.0, 0.0, (0.0, 0.0), 2.0 / radius)
    controller.step(spinning, 1e-3)
    controller.reset(keep_speed=True)
    assert controller.step(spinning, 1e-3).speed == pytest.approx(0.0, abs=1e-9)
    controller.reset()
    assert controller.step(spinning, 1e-3).speed == pytest.approx(2.0, rel=1e-9)


def _turn(rotation: np.ndarray, reference: np.ndarray) -> float:
    """The angle [rad] about the world's y axis from ``reference`` to ``rotation``: the
    base pitched only and every joint axis along y, R = R_y(phi) R_0 for a wheel's frame
    whatever the URDF's R_0, so R R_ref^T = R_y(phi - phi_ref)."""
    relative = rotation @ reference.T
    return math.atan2(relative[0, 2], relative[2, 2])


def test_the_position_is_the_wheels_rolled_distance_against_pinocchio(any_robot):
    """Each wheel rolls r times its turn about the world's y axis: with the body pitched
    and the legs and wheels at random angles, the position the LQR reads is r
    times the mean of the wheels' turns that Pinocchio's forward kinematics give from
    the paper's zero (level, legs and wheels at 0), each leg and wheel on its own; the
    first step reads no slip."""
    robot = any_robot
    radius, data = robot.parameters.wheel_radius, robot.model.createData()
    stance = balanced_stance(robot, robot.nominal_leg_length())
    base = {side: robot.leg_configuration(stance.q, side) for side in robot.legs}
    rng = np.random.default_rng(2)
    q = stance.q.copy()
    q[3:7] = (0.0, 0.0, 0.0, 1.0)  # level
    for side, leg in robot.legs.items():  # the paper's zero: legs and wheels at 0
        robot.set_leg_configuration(q, side, 0.0, 0.0)
        if robot.model.joints[leg.wheel_joint_id].nq == 2:
            q[leg.wheel_q_index : leg.wheel_q_index + 2] = (1.0, 0.0)
        else:
            q[leg.wheel_q_index] = 0.0
    pin.framesForwardKinematics(robot.model, data, q)
    references = [data.oMf[leg.wheel_frame_id].rotation.copy() for leg in robot.legs.values()]
    turns, positions = [], []
    for _ in range(12):
        pitch = rng.uniform(-0.2, 0.2)
        angles = {side: np.add(base[side], rng.uniform(-0.1, 0.1, 2)) for side in robot.legs}
        wheels = dict(zip(robot.legs, rng.uniform(-0.5, 0.5, 2), strict=True))
        q = stance.q.copy()
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, pitch, 0.0)).coeffs()
        for side, leg in robot.legs.items():
            robot.set_leg_configuration(q, side, *angles[side])
            urdf = leg.wheel_sign * wheels[side]
            if robot.model.joints[leg.wheel_joint_id].nq == 2:  # continuous: (cos, sin)
                q[leg.wheel_q_index : leg.wheel_q_index + 2] = (math.cos(urdf), math.sin(urdf))
            else:
                q[leg.wheel_q_index] = urdf
        pin.framesForwardKinematics(robot.model, data, q)
        frames = [data.oMf[leg.wheel_frame_id].rotation.copy() for leg in robot.legs.values()]
        turns.append(np.mean([_turn(r, r0) for r, r0 in zip(frames, references, strict=True)]))
        rotation = pin.rpy.rpyToMatrix(0.0, pitch, 0.0)
        sensed = BalanceInput(
            hip_angles=(angles["left"][0], angles["right"][0]),
            knee_angles=(angles["left"][1], angles["right"][1]),
            hip_velocities=(0.0, 0.0),
            knee_velocities=(0.0, 0.0),
            wheel_angles=(wheels["left"], wheels["right"]),
            wheel_velocities=(0.0, 0.0),
            rotation=tuple(rotation.reshape(-1)),
            angular_velocity=(0.0, 0.0, 0.0),
            linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
        )
        controller = BalanceController(robot, BalanceParameters.for_robot(robot))
        positions.append(controller.step(sensed, 1e-3).position)
    expected = radius * np.array(turns)
    np.testing.assert_allclose(positions, expected, atol=1e-12)
    assert np.ptp(expected) > 0.5 * radius  # the samples turned the wheels


def test_in_a_wheel_spin_the_position_advances_by_the_speed_read_not_the_wheels_turn(
    any_robot,
):
    """Level with the accelerometer at rest, the robot crawls at 0.2 m/s for 50 ms, then
    its wheels spin up to 2 m/s for 50 ms; the wheels turn by their rate times dt a step.
    The position advances by the sum of the speeds the LQR read times dt (the slip taken
    out), which is the crawl's 0.2 m/s throughout (20 mm), not the wheels' 110 mm."""
    robot = any_robot
    radius, dt = robot.parameters.wheel_radius, 1e-3
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    angle, read, start = 0.0, 0.0, None
    for k in range(101):
        spin = (0.2 if k <= 50 else 2.0) / radius
        angle += spin * dt if k else 0.0
        sensed = dataclasses.replace(
            _moving_input(robot, 0.0, 0.0, (0.0, 0.0), spin), wheel_angles=(angle, angle)
        )
        output = controller.step(sensed, dt)
        if start is None:
            start = output.position
        else:
            read += output.speed * dt
    assert output.position - start == pytest.approx(read, abs=1e-12)
    assert read == pytest.approx(0.02, abs=1e-6)
    assert radius * angle == pytest.approx(0.11, abs=1e-12)


def test_the_yaw_rate_is_the_world_vertical_rate_on_a_tilted_body(any_robot):
    """Rolled, pitched and yawed, the gyro reading body rates: the yaw damping acts on
    the world-vertical rate (R omega)_z, by numpy, the first step's heading error 0: the
    wheels' torques differ by -k_yaw_rate (R omega)_z, right less left."""
    robot = any_robot
    rotation = pin.rpy.rpyToMatrix(0.15, -0.1, 0.4)
    omega = np.array([0.7, -0.4, 0.9])  # [rad/s] body frame
    sensed = dataclasses.replace(
        _standing_input(robot),
        rotation=tuple(rotation.reshape(-1)),
        angular_velocity=tuple(omega),
        linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
    )
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    left, right = controller.step(sensed, 1e-3).wheel_torque
    _, k_yaw_rate = controller.yaw_gains
    assert right - left == pytest.approx(-k_yaw_rate * (rotation @ omega)[2], rel=1e-12)


@pytest.mark.parametrize("dt", [0.0, -1e-3])
def test_a_period_that_is_not_positive_is_refused_by_name(robot, dt):
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    with pytest.raises(ParameterError, match=r"^dt must be > 0"):
        controller.step(_standing_input(robot), dt)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_against_blocked_wheels_the_reference_runs_at_the_command_then_waits(robot, direction):
    """Commanded 0.3 m/s either way, the wheels do not turn: the reference moves 0.3 m/s
    times dt a period until it is the push's threshold (50 mm) ahead of them, the wheels
    stopped; from the next period they are held back, the reference waits there and the
    speed the LQR follows ramps down to 0 at the push's stop_deceleration."""
    params = BalanceParameters.for_robot(robot)
    controller = BalanceController(robot, params)
    sensed = _standing_input(robot, speed_command=0.3 * direction)
    dt, threshold = 1e-3, params.push.threshold
    references, followed = [], []
    for _ in range(250):
        output = controller.step(sensed, dt)
        references.append(controller.position_reference)
        followed.append(output.speed_command)
        assert output.refusal == 0.0
    steps = np.diff([0.0, *references])
    start = int(np.argmax(direction * np.array(references) > threshold)) + 1  # held from
    np.testing.assert_allclose(steps[:start], 0.3 * direction * dt, rtol=1e-9)
    np.testing.assert_array_equal(steps[start:], 0.0)
    assert controller.push.holding
    assert abs(references[start - 1]) == pytest.approx(threshold, abs=0.3 * dt)
    ramp = 0.3 - params.push.stop_deceleration * dt * np.arange(1, len(followed) - start + 1)
    expected = [0.3] * start + list(np.maximum(ramp, 0.0))
    np.testing.assert_allclose(followed, direction * np.array(expected), atol=1e-12)


@pytest.mark.parametrize("moved", [-0.08, 0.08])
def test_standing_pushed_away_is_not_held(robot, moved):
    """No command, the wheels 80 mm behind or ahead of where the robot stood (past the
    push's threshold): the push holds nothing (it acts in a command's direction only),
    the LQR reads the whole error and asks no push torque."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    sensed = _standing_input(robot)
    origin = controller.step(sensed, 1e-3).position
    angle = moved / robot.parameters.wheel_radius
    for _ in range(5):
        output = controller.step(dataclasses.replace(sensed, wheel_angles=(angle, angle)), 1e-3)
        assert not controller.push.holding and output.push_torque == 0.0
    error = output.position - origin - controller.position_reference
    assert error == pytest.approx(moved, rel=1e-9)


def test_the_hips_place_the_body_pitch_and_the_leg_split_modes_on_pinocchios_inertias(
    any_robot,
):
    """Both hips hold the body: I_b s^2 + 2 k_d s + 2 k_p has the pitch bandwidth and
    damping ratio, I_b the body's pitch inertia about the hips' axis (Pinocchio's
    spatial inertia moved there); the split q1_l - q1_r: I_l s^2 + 2 d_s s + 2 k_s has
    the split's, I_l a leg's inertia about its hip at mid leg length (the hip's diagonal
    of Pinocchio's joint-space inertia matrix)."""
    robot = any_robot
    params = BalanceParameters.for_robot(robot)
    controller = BalanceController(robot, params)
    body = robot.model.inertias[1]
    at_hips = pin.Inertia(body.mass, body.lever - robot.hips_in_body(), body.inertia)
    inertia = at_hips.matrix()[4, 4]  # the rotational block's yy, about the hips
    kp, kd = controller.pitch_gains
    omega = math.sqrt(2.0 * kp / inertia)
    assert omega == pytest.approx(params.pitch_bandwidth, rel=1e-9)
    assert 2.0 * kd / (2.0 * inertia * omega) == pytest.approx(params.pitch_damping_ratio)
    lengths = controller.schedule.lengths
    q = pin.neutral(robot.model)
    middle = 0.5 * (lengths[0] + lengths[-1])
    robot.set_leg_configuration(q, "left", *robot.planar_leg.inverse_kinematics(middle, 0.0))
    hip = robot.legs["left"].hip_v_index
    leg_inertia = pin.crba(robot.model, robot.model.createData(), q)[hip, hip]
    ks, ds = controller.split_gains
    omega = math.sqrt(2.0 * ks / leg_inertia)
    assert omega == pytest.approx(params.split_bandwidth, rel=1e-9)
    assert 2.0 * ds / (2.0 * leg_inertia * omega) == pytest.approx(params.split_damping_ratio)


@pytest.mark.parametrize("yaw", [0.7, 2.5, -2.0])
def test_in_a_wheel_spin_the_speed_is_the_imus_horizontal_acceleration_integrated(robot, yaw):
    """Rolled, pitched and yawed, the wheels spinning at 2 m/s from rest while the robot
    accelerates at 1 m/s^2 along its heading (the accelerometer reads R^T (a h + g z)):
    the LQR reads a k dt after k periods, whichever way the robot faces."""
    rotation = pin.rpy.rpyToMatrix(0.05, 0.1, yaw)
    heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    gravity = np.array([0.0, 0.0, robot.parameters.gravity])
    level = _moving_input(robot, 0.0, 0.0, (0.0, 0.0), 0.0)
    rest = dataclasses.replace(
        level, rotation=tuple(rotation.reshape(-1)), linear_acceleration=tuple(rotation.T @ gravity)
    )
    spinning = dataclasses.replace(
        rest,
        wheel_velocities=(2.0 / robot.parameters.wheel_radius,) * 2,
        linear_acceleration=tuple(rotation.T @ (1.0 * heading + gravity)),
    )
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    controller.step(rest, 1e-3)
    for k in range(1, 101):
        output = controller.step(spinning, 1e-3)
        assert output.speed == pytest.approx(1.0 * k * 1e-3, rel=1e-9)


def test_a_yaw_rate_command_turns_the_heading_reference_and_wraps_through_pi(robot):
    """Still, commanded 0.5 rad/s: the heading reference turns 0.5 dt a period, so the
    wheels' torques differ (right less left) by k_yaw k 0.5 dt + k_yaw_rate 0.5 after k
    periods; the heading error is taken the short way round through +-pi."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    k_yaw, k_yaw_rate = controller.yaw_gains
    still = dataclasses.replace(_standing_input(robot), yaw_rate_command=0.5)
    for k in range(1, 21):
        left, right = controller.step(still, 1e-3).wheel_torque
        expected = k_yaw * k * 0.5e-3 + k_yaw_rate * 0.5
        assert right - left == pytest.approx(expected, rel=1e-9)

    def facing(yaw: float) -> BalanceInput:
        rotation = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
        return dataclasses.replace(_standing_input(robot), rotation=tuple(rotation.reshape(-1)))

    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    controller.step(facing(-3.1), 1e-3)  # the reference: -3.1 rad
    left, right = controller.step(facing(3.1), 1e-3).wheel_torque  # 2 pi - 6.2 rad past
    assert right - left == pytest.approx(k_yaw * (2.0 * math.pi - 6.2), rel=1e-9)


def test_the_wheels_torque_is_the_lqr_law_on_the_state_read(robot):
    """Standing, the body leaning forward at 0.2 rad/s: the wheels' total torque is
    -K x with x = (x - x_ref, theta - theta_ref, xd - v_ref, thetad) as the output reads
    them (no reference motion, no push), K the schedule's at the leg length."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    sensed = dataclasses.replace(_standing_input(robot), angular_velocity=(0.0, 0.2, 0.0))
    output = controller.step(sensed, 1e-3)
    assert output.lean_rate != 0.0 and output.push_torque == 0.0
    gains, _, _ = controller.schedule.at(robot.nominal_leg_length())
    _, k_lean, k_speed, k_rate = gains  # the position error is 0 at the first period
    law = -(k_lean * output.lean + k_speed * output.speed + k_rate * output.lean_rate)
    assert sum(output.wheel_torque) == pytest.approx(law, rel=1e-6)


def test_the_hips_hold_the_pitched_body_with_its_weight_and_a_pd_on_pitch(any_robot):
    """Pitched by p and pitching at pd: each hip gives half the body's weight moment about
    the hips' axis, -m_b g (c_x cos p + c_z sin p) / 2 with c the body's CoM from the
    hips (Pinocchio's), less k_p p + k_d pd; the legs held together (no split)."""
    robot = any_robot
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    body = robot.model.inertias[1]
    c_x, _, c_z = body.lever - robot.hips_in_body()
    pitch, rate = 0.12, -0.4
    rotation = pin.rpy.rpyToMatrix(0.0, pitch, 0.0)
    sensed = dataclasses.replace(
        _standing_input(robot),
        rotation=tuple(rotation.reshape(-1)),
        angular_velocity=(0.0, rate, 0.0),
        linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
    )
    output = controller.step(sensed, 1e-3)
    kp, kd = controller.pitch_gains
    weight = -0.5 * body.mass * robot.parameters.gravity
    expected = weight * (c_x * math.cos(pitch) + c_z * math.sin(pitch)) - kp * pitch - kd * rate
    assert output.hip_torque == pytest.approx((expected, expected), rel=1e-9)
    assert output.pitch == pytest.approx(pitch, rel=1e-12)


def test_the_hips_pull_split_legs_together_and_the_legs_level_a_rolled_body(robot):
    """Hips 0.1 rad apart and parting at 0.5 rad/s: the hips' torques' half-difference
    (left less right) is -(k_s split + d_s split rate); rolled by 0.1 rad, the legs'
    offsets are -+ roll_gain (track / 2) sin(0.1), by hand."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    standing = _standing_input(robot)
    (left, right), (d_left, d_right) = standing.hip_angles, (0.3, -0.2)
    split = dataclasses.replace(
        standing, hip_angles=(left + 0.05, right - 0.05), hip_velocities=(d_left, d_right)
    )
    output = controller.step(split, 1e-3)
    ks, ds = controller.split_gains
    half = 0.5 * (output.hip_torque[0] - output.hip_torque[1])
    assert half == pytest.approx(-ks * 0.1 - ds * (d_left - d_right), rel=1e-9)
    rotation = pin.rpy.rpyToMatrix(0.1, 0.0, 0.0) @ np.array(standing.rotation).reshape(3, 3)
    rolled = dataclasses.replace(
        standing,
        rotation=tuple(rotation.reshape(-1)),
        linear_acceleration=tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
    )
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    output = controller.step(rolled, 1e-3)
    params = BalanceParameters.for_robot(robot)
    offset = params.roll_gain * robot.parameters.half_track * math.sin(0.1)
    assert output.leg_length_offset == pytest.approx((-offset, offset), rel=1e-9)
    assert output.resistance_torque == 0.0 and output.refusal == 0.0


def test_a_speed_ramp_keeps_asking_for_the_feedforward_torque(upkie):
    """Three periods into a ramp of a = 0.2 m/s^2 (v_k = a k dt, the reference x_k =
    a dt^2 k (k + 1) / 2 after its update): from the first period the total torque has
    changed by the feedforward tau_ref a + k_theta theta_ref a, k_v times the speed
    command and k_x times the reference, by hand; from the second to the third by
    k_v a dt + 3 k_x a dt^2 (the acceleration read is the command's change over dt)."""
    controller = BalanceController(upkie, BalanceParameters.for_robot(upkie))
    a, dt = 0.2, 1e-3
    outputs = [
        controller.step(_standing_input(upkie, speed_command=a * k * dt), dt) for k in range(4)
    ]
    gains, (lean_per, torque_per), _ = controller.schedule.at(upkie.nominal_leg_length())
    k_x, k_lean, k_speed, _ = gains
    change = sum(outputs[3].wheel_torque) - sum(outputs[2].wheel_torque)
    assert change == pytest.approx(a * (k_speed * dt + 3 * k_x * dt * dt), rel=1e-9)
    total = sum(outputs[3].wheel_torque) - sum(outputs[0].wheel_torque)
    feedforward = a * (torque_per + k_lean * lean_per)
    assert total == pytest.approx(feedforward + a * (3 * k_speed * dt + 6 * k_x * dt * dt))


def test_the_resistance_estimator_rolls_the_whole_mass_and_the_wheels_inertia(robot):
    """Its rolling mass M + 2 I_w / r^2: Pinocchio's total mass and each wheel's inertia
    about its axle (the URDF's)."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    model = robot.model
    wheel = model.inertias[robot.legs["left"].wheel_joint_id]
    axis = np.abs(model.jointPlacements[robot.legs["left"].wheel_joint_id].rotation.T @ [0, 1, 0])
    inertia = float(axis @ wheel.inertia @ axis)
    radius = robot.parameters.wheel_radius
    expected = pin.computeTotalMass(model) + 2.0 * inertia / radius**2
    assert controller.resistance._rolling_mass == pytest.approx(expected, rel=1e-9)


def test_held_back_the_push_grows_at_its_rate_and_after_a_refusal_the_robot_stays_stopped(
    robot,
):
    """Against blocked wheels, commanded 0.3 m/s: held, the push grows by its rate times
    dt a period; at its limit for give_up_time it refuses (the output names why), and the
    speed the LQR follows stays at 0 from then on."""
    from wbr_dyn.control.curb_push import REFUSALS

    params = BalanceParameters.for_robot(robot)
    controller = BalanceController(robot, params)
    sensed = _standing_input(robot, speed_command=0.3)
    outputs = [controller.step(sensed, 1e-3) for _ in range(2700)]
    pushes = np.array([o.push_torque for o in outputs])
    start = next(k for k, o in enumerate(outputs) if o.push_torque > 0.0)
    np.testing.assert_allclose(np.diff(pushes[start : start + 300]), params.push.rate * 1e-3)
    refused = next(k for k, o in enumerate(outputs) if o.refusal)
    assert controller.push.refused
    assert outputs[refused].refusal == REFUSALS[controller.push.refused]
    assert all(o.speed_command == 0.0 for o in outputs[refused:])


def test_released_the_followed_speed_ramps_back_up_to_the_command(robot):
    """Held back 0.4 s, then the wheels roll on with the reference (the obstacle gone):
    the speed the LQR follows climbs back at stop_deceleration a period to the
    operator's 0.3 m/s, and stays there."""
    params = BalanceParameters.for_robot(robot)
    controller = BalanceController(robot, params)
    sensed = _standing_input(robot, speed_command=0.3)
    radius = robot.parameters.wheel_radius
    origin = controller.step(sensed, 1e-3).position
    for _ in range(400):
        held = controller.step(sensed, 1e-3)
    assert controller.push.holding
    stance = held.position - origin  # [m] where the still wheels put the axle
    followed = [held.speed_command]
    for _ in range(800):  # each period the wheels where the reference is, at its speed
        angle = (controller.position_reference - stance) / radius
        rolling = dataclasses.replace(
            sensed, wheel_angles=(angle, angle), wheel_velocities=(followed[-1] / radius,) * 2
        )
        followed.append(controller.step(rolling, 1e-3).speed_command)
        assert not controller.push.holding
    step = params.push.stop_deceleration * 1e-3
    expected = np.minimum(held.speed_command + step * np.arange(1, 801), 0.3)
    np.testing.assert_allclose(followed[1:], expected, atol=1e-12)


def test_hips_mounted_off_the_base_origin_place_the_pitch_mode_on_pinocchios_inertia(
    modified_urdf,
):
    """DIABLO with both hips 30 mm forward of and 10 mm above the base frame's origin:
    the body's pitch inertia is Pinocchio's about the hips' axis, not the origin's, and
    the odometry reads the IMU's lever from the hips."""
    path = modified_urdf(
        (
            '<origin xyz="0 0.18755 0" rpy="0 0 0"/>',
            '<origin xyz="0.03 0.18755 0.01" rpy="0 0 0"/>',
        ),
        (
            '<origin xyz="0 -0.18755 0" rpy="0 0 0"/>',
            '<origin xyz="0.03 -0.18755 0.01" rpy="0 0 0"/>',
        ),
    )
    robot = load_robot_model(path)
    assert robot.hips_in_body() == pytest.approx([0.03, 0.0, 0.01])
    params = BalanceParameters.for_robot(robot)
    controller = BalanceController(robot, params)
    body = robot.model.inertias[1]
    at_hips = pin.SE3(np.eye(3), robot.hips_in_body()).actInv(body)
    kp, _ = controller.pitch_gains
    omega = math.sqrt(2.0 * kp / at_hips.matrix()[4, 4])
    assert omega == pytest.approx(params.pitch_bandwidth, rel=1e-9)
    _check_odometry_at_the_imu(robot)


def test_a_grid_step_longer_than_the_leg_range_keeps_its_two_ends(robot):
    """schedule_step 1 m over DIABLO's few-centimetre range: two grid points, the
    shortest and the longest leg, and the gains between them interpolated linearly."""
    schedule = GainSchedule(robot, BalanceParameters(schedule_step=1.0))
    np.testing.assert_array_equal(schedule.lengths, robot.leg_length_range())
    middle = 0.5 * sum(robot.leg_length_range())
    np.testing.assert_allclose(schedule.at(middle)[0], schedule.gains.mean(axis=0), rtol=1e-12)


def test_the_ground_speed_estimator_runs_with_the_balances_parameters(upkie):
    """Upkie's scaled slip speed (not the default 0.5 m/s) and a time constant of 0.05 s
    given to the balance are those its ground-speed estimator runs with."""
    from wbr_dyn.estimation.ground_speed import GroundSpeedParameters

    params = BalanceParameters.for_robot(upkie)
    ground = dataclasses.replace(params.ground_speed, time_constant=0.05)
    assert ground != GroundSpeedParameters()
    controller = BalanceController(upkie, dataclasses.replace(params, ground_speed=ground))
    assert controller.ground_speed.parameters == ground


def test_the_resistance_torque_channel_is_the_ground_resistance_estimate(robot):
    """Commanded at 0.5 m/s with wheels that do not turn (held): the ground-resistance
    estimator finds the torque that moves nothing, and the output's resistance_torque
    channel is its estimate r D_hat at every period."""
    controller = BalanceController(robot, BalanceParameters.for_robot(robot))
    sensed = _standing_input(robot, speed_command=0.5)
    for _ in range(300):
        output = controller.step(sensed, 1e-3)
        assert output.resistance_torque == controller.resistance.torque
    assert abs(output.resistance_torque) > 0.1
