"""The motors: DIABLO's limits by hand, the parallelogram's map against a closed-chain
Pinocchio model, and their effect on runs and on the torque-saturation fault."""

import math
import re

import numpy as np
import pinocchio as pin
import pytest

from sim.fault_scenarios import scenario
from sim.runner import run
from wbr_dyn.exceptions import ParameterError, UrdfError
from wbr_dyn.model.actuators import (
    ActuatorParameters,
    MotorLimits,
    actuator_model,
    motor_limits,
    motor_torques,
    serial_torques,
    wheel_couplings,
)
from wbr_dyn.model.robot_model import load_robot_model

LEG = MotorLimits(90.0, 53.0, 180 * 2 * math.pi / 60)  # DIABLO's hip and knee motors


@pytest.mark.parametrize(
    ("fraction", "expected"),
    [
        (0.0, (-53.0, 53.0)),  # standstill: the continuous cap on both sides
        (0.5, (-53.0, 45.0)),  # turning forward at half speed: 90 (1 - 0.5), braking 53
        (-0.5, (-45.0, 53.0)),
        (1.0, (-53.0, 0.0)),  # at the no-load speed it cannot drive on
        (1.5, (-53.0, 0.0)),
        (0.3, (-53.0, 53.0)),  # 90 (1 - 0.3) = 63 > 53: still the cap
    ],
)
def test_diablos_leg_motor_bounds_by_hand(fraction, expected):
    """The torque-speed line of diablo-sim-env's setMotorTorqueConstraint, then the cap."""
    low, high = LEG.bounds(fraction * LEG.no_load_speed)
    assert (low, high) == pytest.approx(expected)


def test_diablos_knee_shares_its_limit_with_the_wheel_by_hand(robot):
    """At rest, c = -1 (tau_knee = tau_1 - tau_3): a knee asked for 60 N m with the wheel
    at 10 N m needs its motor at 70 N m, which gives 53, so the knee gets 53 - 10 = 43 N m;
    with the wheel at -10 N m the motor needs 50 N m and the knee gets all 60."""
    motors = actuator_model(robot, ActuatorParameters.of(robot))
    names = robot.joint_names()
    knee, wheel = names.index("left_knee_joint"), names.index("left_wheel_joint")
    rest = (0.0,) * len(names)
    for wheel_torque, expected in ((10.0, 43.0), (-10.0, 60.0)):
        asked = [0.0] * len(names)
        asked[knee], asked[wheel] = 60.0, wheel_torque
        clipped = motors.clip(tuple(asked), rest)
        assert clipped[wheel] == pytest.approx(wheel_torque)
        assert clipped[knee] == pytest.approx(expected)


def test_a_serial_leg_has_a_box_of_limits(upkie):
    """Upkie's wheel motors turn with its shanks: no coupling, each joint its own."""
    params = ActuatorParameters.of(upkie)
    assert set(wheel_couplings(upkie, params).values()) == {0.0}
    motors = actuator_model(upkie, params)
    asked = tuple(1000.0 for _ in upkie.joint_names())
    rest = tuple(0.0 for _ in asked)
    assert motors.clip(asked, rest) == tuple(m.continuous_torque for m in motors.motors)


def test_diablo_ships_its_motors_and_other_robots_get_their_urdf_effort(robot, upkie):
    diablo = ActuatorParameters.of(robot)
    assert diablo == ActuatorParameters(True, 53.0, 10.0, "thigh")
    limits = motor_limits(robot, diablo)
    assert {(m.peak_torque, m.continuous_torque) for m in limits} == {(90.0, 53.0), (20.0, 10.0)}
    assert {round(m.no_load_speed * 60 / (2 * math.pi)) for m in limits} == {180, 1000}
    model = upkie.model
    for name, motor in zip(
        upkie.joint_names(), motor_limits(upkie, ActuatorParameters.of(upkie)), strict=True
    ):
        effort = model.effortLimit[model.joints[model.getJointId(name)].idx_v]
        assert motor.peak_torque == motor.continuous_torque == effort
        assert motor.no_load_speed == math.inf


def _revolute(model, parent, axis, placement, name):
    joint = model.addJoint(parent, pin.JointModelRevoluteUnaligned(np.array(axis)), placement, name)
    model.appendBodyToJoint(joint, pin.Inertia.FromSphere(0.1, 0.01), pin.SE3.Identity())
    return joint


def _down(distance: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([0.0, 0.0, -distance]))


def _serial_leg(length: float, knee_axis, wheel_axis) -> tuple[pin.Model, int]:
    """The URDF's planar leg: hip -> thigh -> knee -> shank -> wheel on the shank's end."""
    model = pin.Model()
    hip = _revolute(model, 0, knee_axis, pin.SE3.Identity(), "hip")
    knee = _revolute(model, hip, knee_axis, _down(length), "knee")
    wheel = _revolute(model, knee, wheel_axis, _down(length), "wheel")
    return model, wheel


def _parallelogram(length: float, crank: float, knee_axis, wheel_axis):
    """DIABLO's leg as a tree cut open at E: the housing (j4, its crank OD of length
    ``crank``), link 1 OB (j1 on the housing), link 2 BC (j2 at B), the wheel on link 2
    (j3 at C), link 3 DE (j5 at D); (model, wheel joint, the two frames at E)."""
    model = pin.Model()
    housing = _revolute(model, 0, knee_axis, pin.SE3.Identity(), "j4")
    link1 = _revolute(model, housing, knee_axis, pin.SE3.Identity(), "j1")
    link2 = _revolute(model, link1, knee_axis, _down(length), "j2")
    wheel = _revolute(model, link2, wheel_axis, _down(length), "j3")
    link3 = _revolute(model, housing, knee_axis, _down(crank), "j5")
    ends = [
        model.addFrame(pin.Frame(name, joint, 0, _down(distance), pin.FrameType.OP_FRAME))
        for name, joint, distance in (("E2", link2, crank), ("E3", link3, length))
    ]
    return model, wheel, ends


def test_the_parallelogram_drives_the_serial_joints_as_the_actuator_model_says(robot):
    """On closed-chain Pinocchio models of DIABLO's leg, its axes those of the URDF's knee
    and wheel: with the motors at (theta_4, theta_1, theta_3) = (q1, q2, qw + c q2) and the
    passive joints closing the loop (link 2 parallel to the housing, link 3 to link 1), the
    loop closes and the wheel moves as the serial leg's at (q1, q2, qw), pose and twist;
    so by virtual work the serial torques are G^T of the motors', serial_torques."""
    model_urdf = robot.model
    data_urdf = model_urdf.createData()
    pin.forwardKinematics(model_urdf, data_urdf, pin.neutral(model_urdf))
    from wbr_dyn.model.robot_description import joint_axis

    roles = robot.description.legs["left"]
    knee_axis = joint_axis(model_urdf, data_urdf, model_urdf.getJointId(roles.knee))
    wheel_axis = joint_axis(model_urdf, data_urdf, model_urdf.getJointId(roles.wheel))
    coupling = wheel_couplings(robot, ActuatorParameters.of(robot))["left"]
    assert coupling == pytest.approx(float(knee_axis @ wheel_axis)) == pytest.approx(-1.0)
    length = robot.planar_leg.thigh_length
    serial, serial_wheel = _serial_leg(length, knee_axis, wheel_axis)
    closed, closed_wheel, ends = _parallelogram(length, 0.09, knee_axis, wheel_axis)
    serial_data, closed_data = serial.createData(), closed.createData()
    # d(tree q) / d(q1, q2, qw): j4, j1, j2, j3, j5
    g = np.array([[1, 0, 0], [0, 1, 0], [0, -1, 0], [0, coupling, 1], [0, 1, 0]], float)
    rng = np.random.default_rng(4)
    for _ in range(50):
        q = np.array([rng.uniform(-1.0, 1.0), rng.uniform(0.4, 2.6), rng.uniform(-3.0, 3.0)])
        v = rng.normal(0.0, 2.0, 3)
        pin.forwardKinematics(serial, serial_data, q, v)
        pin.forwardKinematics(closed, closed_data, g @ q, g @ v)
        pin.updateFramePlacements(closed, closed_data)
        e2, e3 = (closed_data.oMf[frame].translation for frame in ends)
        np.testing.assert_allclose(e2, e3, atol=1e-12)  # the loop is closed
        a, b = serial_data.oMi[serial_wheel], closed_data.oMi[closed_wheel]
        np.testing.assert_allclose(a.translation, b.translation, atol=1e-12)
        np.testing.assert_allclose(a.rotation, b.rotation, atol=1e-12)
        twist_a = serial_data.oMi[serial_wheel].act(serial_data.v[serial_wheel]).vector
        twist_b = closed_data.oMi[closed_wheel].act(closed_data.v[closed_wheel]).vector
        np.testing.assert_allclose(twist_a, twist_b, atol=1e-12)
        motors = rng.normal(0.0, 20.0, 3)  # tau_4, tau_1, tau_3 at j4, j1, j3
        tree = np.array([motors[0], motors[1], 0.0, motors[2], 0.0])
        np.testing.assert_allclose(serial_torques(tuple(motors), coupling), g.T @ tree)
        np.testing.assert_allclose(
            motor_torques(serial_torques(tuple(motors), coupling), coupling), motors
        )


@pytest.mark.simulation
def test_a_run_applies_the_motors_bounds_at_the_joints_true_speeds():
    """Every applied torque is one the motors can give at that state: clipping it again
    changes nothing, and each motor's own torque (tau_1 = tau_knee - c tau_wheel) is
    within its bounds at its own speed (the wheel motor's qw' + c q2')."""
    log = run("rugged", "baseline", {"scenario.duration": 4.0})
    robot = load_robot_model()
    params = ActuatorParameters.of(robot)
    model = actuator_model(robot, params)
    limits = motor_limits(robot, params)
    names = robot.joint_names()
    coupling = wheel_couplings(robot, params)["left"]
    knee, wheel = names.index("left_knee_joint"), names.index("left_wheel_joint")
    for torques, speeds in zip(log["joint_torques"], log["joint_velocities"], strict=True):
        assert model.clip(tuple(torques), tuple(speeds)) == pytest.approx(tuple(torques))
        tau_1 = torques[knee] - coupling * torques[wheel]
        low, high = limits[knee].bounds(speeds[knee])
        assert low - 1e-9 <= tau_1 <= high + 1e-9
        low, high = limits[wheel].bounds(speeds[wheel] + coupling * speeds[knee])
        assert low - 1e-9 <= torques[wheel] <= high + 1e-9


@pytest.mark.simulation
def test_the_torque_saturation_fault_changes_the_run():
    """Derated leg motors, the controller unaware: the knee motors saturate at the derated
    torque on the rugged ground's bumps, where the healthy motors give more, and the head
    moves otherwise than in the healthy run."""
    fault = scenario("torque-saturation")
    derated = fault.overrides["actuators.leg_continuous_torque"]
    faulty = run(fault.terrain, "baseline", fault.overrides)
    healthy = run(fault.terrain, "baseline")
    robot = load_robot_model()
    coupling = wheel_couplings(robot, ActuatorParameters.of(robot))["left"]
    names = robot.joint_names()
    knee, wheel = names.index("left_knee_joint"), names.index("left_wheel_joint")

    def knee_motor(log):
        torques = log["joint_torques"]
        return np.abs(torques[:, knee] - coupling * torques[:, wheel]).max()

    assert knee_motor(faulty) == pytest.approx(derated)
    assert knee_motor(healthy) > derated + 0.5
    n = min(len(faulty), len(healthy))
    torques = np.abs(faulty["joint_torques"][:n] - healthy["joint_torques"][:n]).max()
    heads = np.abs(faulty["head_position"][:n, 2] - healthy["head_position"][:n, 2]).max()
    assert torques > 1.0
    assert heads > 1e-4  # a thousand times the runs' rounding (3e-8 m)


def test_actuator_parameters_are_checked():
    with pytest.raises(ParameterError, match="leg_continuous_torque must be >= 0"):
        ActuatorParameters(leg_continuous_torque=-1.0)
    with pytest.raises(ParameterError, match="continuous_torque must be > 0"):
        MotorLimits(90.0, 0.0)
    with pytest.raises(ParameterError, match=r"at most the peak torque, 20\.0 N m, got 25\.0 N m"):
        MotorLimits(20.0, 25.0)
    assert MotorLimits(20.0, 20.0).bounds(0.0) == (-20.0, 20.0)  # a cap at the peak is one


@pytest.mark.parametrize(
    ("table", "message"),
    [
        ("[actuators]\nleg_continuous_torque = -3.0\n", "leg_continuous_torque must be > 0 N m"),
        ("[actuators]\ntorque_speed = 1\n", "torque_speed must be true or false"),
        ("[actuators]\nstall_torque = 3.0\n", "unknown keys ['stall_torque']"),
        ("actuators = 3\n", "[actuators] must be a table"),
    ],
)
def test_a_bad_actuators_table_is_refused(modified_urdf, tmp_path, table, message):
    urdf = modified_urdf()
    shipped = load_robot_model().description
    roles = "".join(
        f"[{side}]\nhip = '{leg.hip}'\nknee = '{leg.knee}'\nwheel = '{leg.wheel}'\n"
        for side, leg in shipped.legs.items()
    )
    urdf.with_suffix(".toml").write_text(f"imu = 'imu'\n{table}{roles}")
    where = f"robot description {urdf.with_suffix('.toml')}: "
    with pytest.raises(UrdfError, match="^" + re.escape(where) + ".*" + re.escape(message)):
        load_robot_model(urdf)


@pytest.mark.parametrize("controller", ["admittance", "hybrid-suspension"])
def test_the_height_loop_is_told_the_motors_limits(robot, upkie, controller):
    """The height controller saturates at the knee motor's continuous torque: DIABLO's
    53 N m (its description), Upkie's URDF effort (none given)."""
    from wbr_dyn.control.registry import default_parameters

    height = default_parameters(controller, robot).stabilizer.height
    assert height.knee_effort_limit == 53.0
    effort = upkie.parameters.knee_effort_limit
    assert default_parameters(controller, upkie).stabilizer.height.knee_effort_limit == effort


def _by_hand(motor: MotorLimits, torque: float, omega: float) -> float:
    """``torque`` clipped to the module doc's torque-speed line and cap at ``omega``."""
    ratio = omega / motor.no_load_speed
    high = min(max(motor.peak_torque * (1.0 - ratio), 0.0), motor.peak_torque)
    low = max(min(-motor.peak_torque * (1.0 + ratio), 0.0), -motor.peak_torque)
    high, low = min(high, motor.continuous_torque), max(low, -motor.continuous_torque)
    return min(max(torque, low), high)


def test_clip_is_each_motor_on_its_own_line_over_random_requests(robot):
    """4000 random torque requests at random speeds, many within the fast path's box:
    clip() gives what each motor gives by hand (module doc): the wheel's motor at the
    wheel's speed plus c times the knee's, then the knee's motor asked for
    tau_knee - c tau_wheel; the hip's on its own."""
    params = ActuatorParameters.of(robot)
    model = actuator_model(robot, params)
    motors = motor_limits(robot, params)
    couplings = wheel_couplings(robot, params)
    names = robot.joint_names()
    legs = [
        (
            names.index(robot.description.legs[side].hip),
            names.index(robot.description.legs[side].knee),
            names.index(robot.description.legs[side].wheel),
            couplings[side],
        )
        for side in robot.legs
    ]
    rng = np.random.default_rng(0)
    peaks = np.array([m.peak_torque for m in motors])
    no_load = np.array([m.no_load_speed for m in motors])
    mismatched = 0
    for k in range(4000):
        scale = 0.6 if k % 2 else 1.2  # half of them near the fast path's box
        torques = tuple(rng.uniform(-scale, scale, len(motors)) * peaks)
        speeds = tuple(rng.uniform(-scale, scale, len(motors)) * no_load)
        expected = list(torques)
        for hip, knee, wheel, c in legs:
            expected[hip] = _by_hand(motors[hip], torques[hip], speeds[hip])
            wheel_torque = _by_hand(motors[wheel], torques[wheel], speeds[wheel] + c * speeds[knee])
            motor = _by_hand(motors[knee], torques[knee] - c * wheel_torque, speeds[knee])
            expected[wheel], expected[knee] = wheel_torque, motor + c * wheel_torque
        mismatched += not np.allclose(model.clip(torques, speeds), expected, rtol=0, atol=1e-9)
    assert mismatched == 0


def test_a_small_robots_continuous_torques_under_1_n_m_are_kept(robot):
    """Continuous torques of 0.5 N m (legs) and 0.8 N m (wheels), a small robot's, are
    each motor's continuous torque; only 0 means 'the URDF's effort'."""
    import dataclasses

    small = dataclasses.replace(
        ActuatorParameters.of(robot), leg_continuous_torque=0.5, wheel_continuous_torque=0.8
    )
    wheels = {"left_wheel_joint", "right_wheel_joint"}
    for name, motor in zip(robot.joint_names(), motor_limits(robot, small), strict=True):
        assert motor.continuous_torque == (0.8 if name in wheels else 0.5)
