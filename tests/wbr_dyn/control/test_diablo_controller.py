"""DIABLO's whole controller: its defaults, and its joint torques in the model's joint
order and signs at the balanced stance, against Pinocchio's statics."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn import ParameterError, default_urdf_path, load_robot_model
from wbr_dyn.control.airborne import AirborneParameters
from wbr_dyn.control.balance_controller import BalanceController, BalanceInput, BalanceParameters
from wbr_dyn.control.controller import Observation
from wbr_dyn.control.design_rules import brake_damping
from wbr_dyn.control.diablo_controller import (
    HEIGHT_CHANNELS,
    LOG_CHANNELS,
    DiabloController,
    DiabloControllerParameters,
)
from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from wbr_dyn.control.height_controller import HeightController
from wbr_dyn.control.lqr_suspension import LqrSuspensionParameters
from wbr_dyn.control.skyhook import SkyhookParameters
from wbr_dyn.control.suspension import SuspensionSettings
from wbr_dyn.control.target_stabilizer import TargetParameters
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.model.actuators import ActuatorParameters, actuator_model
from wbr_dyn.model.leg_weight import LegWeight
from wbr_dyn.model.static_stance import balanced_stance


def test_the_defaults_are_the_baseline_with_each_part_read_off_the_robot(any_robot):
    """DIABLO's baseline (the paper's height channel, admittance off), each part's
    parameters the robot's own (each part's ``for_robot``), the brake the design rule's;
    the paper's method turns the admittance on and nothing else."""
    robot = any_robot
    params = DiabloControllerParameters.for_robot(robot)
    assert params.height_channel == "paper"
    assert params.stabilizer == HeadStabilizerParameters.for_robot(robot, admittance_enabled=False)
    assert params.balance == BalanceParameters.for_robot(robot)
    assert params.skyhook == SkyhookParameters(settings=SuspensionSettings.for_robot(robot))
    assert params.lqr_suspension == LqrSuspensionParameters.for_robot(robot)
    assert params.airborne == AirborneParameters(wheel_damping=brake_damping(robot))
    assert params.target == TargetParameters.for_robot(robot)
    paper = DiabloControllerParameters.for_robot(robot, admittance_enabled=True)
    assert paper.stabilizer.admittance_enabled
    assert paper == dataclasses.replace(
        params, stabilizer=dataclasses.replace(params.stabilizer, admittance_enabled=True)
    )
    skyhook = DiabloControllerParameters.for_robot(robot, height_channel="skyhook")
    assert skyhook == dataclasses.replace(params, height_channel="skyhook")


def test_an_unknown_height_channel_is_refused_with_the_allowed_ones(robot):
    with pytest.raises(ParameterError, match=r"paper, skyhook, lqr-suspension, target.*'pid'"):
        DiabloControllerParameters.for_robot(robot, height_channel="pid")
    with pytest.raises(ParameterError, match="'paper' height channel has no suspension law"):
        DiabloControllerParameters.for_robot(robot).suspension_law(robot)


def _standing(robot):
    """The balanced stance at the nominal leg length, at rest: the observation in the
    model's joint order and signs (Pinocchio's configuration), and the stance."""
    length = robot.nominal_leg_length()
    stance = balanced_stance(robot, length)
    positions = [0.0] * (robot.model.nv - 6)
    for leg in robot.legs.values():
        positions[leg.hip_v_index - 6] = stance.q[leg.hip_q_index]
        positions[leg.knee_v_index - 6] = stance.q[leg.knee_q_index]
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    zeros = (0.0,) * len(positions)
    observation = Observation(
        tuple(positions),
        zeros,
        zeros,
        tuple(stance.q[3:7]),
        (0.0, 0.0, 0.0),
        tuple(rotation.T @ [0.0, 0.0, robot.parameters.gravity]),
        leg_length_command=length,
    )
    return observation, stance


@pytest.mark.parametrize("channel", HEIGHT_CHANNELS)
def test_at_the_balanced_stance_the_hips_give_pinocchios_static_torques(any_robot, channel):
    """At rest at the balanced stance (Pinocchio's statics), every height channel's
    first command puts each hip's static torque on its joint through the leg's sign,
    and each knee the height controller's torque at the sensed angles holding the
    nominal length (eqs. 16-17, its gravity term along the leg); a log value per
    channel."""
    robot = any_robot
    observation, stance = _standing(robot)
    params = DiabloControllerParameters.for_robot(robot, height_channel=channel)
    command = DiabloController(robot, params).step(observation, 1e-3)
    height = HeightController(robot.planar_leg, params.stabilizer.height)
    for side, leg in robot.legs.items():
        q1, q2 = robot.leg_configuration(stance.q, side)
        _, knee = height.step(q1, q2, 0.0, 0.0, robot.nominal_leg_length())
        hip_torque = command.joint_torques[leg.hip_v_index - 6]
        knee_torque = command.joint_torques[leg.knee_v_index - 6]
        static = leg.hip_sign * stance.joint_torques[side][0]
        assert hip_torque == pytest.approx(static, rel=1e-4)  # Upkie's legs differ by grams
        assert knee_torque == pytest.approx(leg.knee_sign * knee, rel=1e-9)
    assert len(command.log) == sum(LOG_CHANNELS.values())


def _asymmetric(robot, rng):
    """An observation with each leg at its own angles, rates and torques, the body rolled
    and pitched, turning and accelerating, driving at 0.05 m/s and turning at 0.1 rad/s
    (below the wheels' torque limits)."""
    stance = balanced_stance(robot, robot.nominal_leg_length())
    q = stance.q.copy()
    size = robot.model.nv - 6
    rates, torques = rng.uniform(-0.1, 0.1, size), rng.uniform(-1.0, 1.0, size)
    for side in robot.legs:
        angles = np.add(robot.leg_configuration(stance.q, side), rng.uniform(-0.03, 0.03, 2))
        robot.set_leg_configuration(q, side, *angles)
    positions = np.zeros(size)
    for leg in robot.legs.values():
        positions[leg.hip_v_index - 6] = q[leg.hip_q_index]
        positions[leg.knee_v_index - 6] = q[leg.knee_q_index]
        positions[leg.wheel_v_index - 6] = rng.uniform(-3.0, 3.0)
    rotation = pin.rpy.rpyToMatrix(0.04, 0.02, 0.3) @ pin.Quaternion(stance.q[3:7]).matrix()
    acceleration = rotation.T @ [0.4, -0.2, robot.parameters.gravity + 0.8]
    return Observation(
        tuple(positions),
        tuple(rates),
        tuple(torques),
        tuple(pin.Quaternion(rotation).coeffs()),
        (0.05, -0.1, 0.2),
        tuple(acceleration),
        speed_command=0.05,
        yaw_rate_command=0.1,
        leg_length_command=robot.nominal_leg_length(),
    ), rotation


@pytest.fixture(params=["diablo", "upkie", "offset_joints"])
def wired_robot(request, modified_urdf):
    """The two robots, and DIABLO with its hips and knees mounted at 0.1 and 0.2 rad
    (nonzero offsets between the URDF's angles and the paper's)."""
    if request.param != "offset_joints":
        return request.getfixturevalue("robot" if request.param == "diablo" else "upkie")
    mounted = []
    for side in ("left", "right"):
        mounted.append(
            (
                f'<child link="{side}_shank"/>\n    <origin xyz="0 0 -0.14" rpy="0 0 0"/>',
                f'<child link="{side}_shank"/>\n    <origin xyz="0 0 -0.14" rpy="0 0.2 0"/>',
            )
        )
        mounted.append(
            (
                f'<child link="{side}_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0 0"/>',
                f'<child link="{side}_thigh"/>\n    <origin xyz="0 0 0" rpy="0 0.1 0"/>',
            )
        )
    return load_robot_model(modified_urdf(*mounted))


@pytest.mark.parametrize("leg_weight", [False, True])
@pytest.mark.parametrize("steps", [1, 3])
def test_the_command_is_its_balance_and_height_channel_on_the_same_sensors(
    wired_robot, steps, leg_weight
):
    """With each leg on its own: the joint torques are the balance's and the paper's
    height channel's, run by hand on the sensors in the paper's convention (each joint's
    sign and offset; the IMU's world-vertical specific force (R a)_z by numpy), put back
    through each joint's sign and clipped by the motors; the log their values in order."""
    robot = wired_robot
    rng = np.random.default_rng(4)
    observation, rotation = _asymmetric(robot, rng)
    params = DiabloControllerParameters.for_robot(robot)
    estimator = dataclasses.replace(params.stabilizer.estimator, leg_weight=leg_weight)
    stabilizer = dataclasses.replace(params.stabilizer, estimator=estimator)
    params = dataclasses.replace(params, stabilizer=stabilizer)
    controller = DiabloController(robot, params)
    assert controller.parameters is params
    balance = BalanceController(robot, params.balance)
    carried = balance.carried_com
    weights = (LegWeight(robot, "left", carried), LegWeight(robot, "right", carried))
    height = HeadStabilizer(robot.planar_leg, params.stabilizer, weights)
    p, v, t = (
        np.array(x)
        for x in (
            observation.joint_positions,
            observation.joint_velocities,
            observation.joint_torques,
        )
    )
    legs = {}
    for side, leg in robot.legs.items():
        hip, knee, wheel = leg.hip_v_index - 6, leg.knee_v_index - 6, leg.wheel_v_index - 6
        legs[side] = LegSensors(
            leg.hip_sign * p[hip] + leg.hip_offset,
            leg.knee_sign * p[knee] + leg.knee_offset,
            leg.hip_sign * v[hip],
            leg.knee_sign * v[knee],
            leg.hip_sign * t[hip],
            leg.knee_sign * t[knee],
            leg.wheel_sign * t[wheel],
        )
    wheels = [robot.legs[side] for side in ("left", "right")]
    sensed = BalanceInput(
        hip_angles=(legs["left"].hip_angle, legs["right"].hip_angle),
        knee_angles=(legs["left"].knee_angle, legs["right"].knee_angle),
        hip_velocities=(legs["left"].hip_velocity, legs["right"].hip_velocity),
        knee_velocities=(legs["left"].knee_velocity, legs["right"].knee_velocity),
        wheel_angles=tuple(w.wheel_sign * p[w.wheel_v_index - 6] for w in wheels),
        wheel_velocities=tuple(w.wheel_sign * v[w.wheel_v_index - 6] for w in wheels),
        rotation=tuple(rotation.reshape(-1)),
        angular_velocity=observation.angular_velocity,
        linear_acceleration=observation.linear_acceleration,
        speed_command=0.05,
        yaw_rate_command=0.1,
    )
    vertical = float((rotation @ observation.linear_acceleration)[2])
    imu = ImuReading(vertical, rotation[2, 0], rotation[2, 2])
    for _ in range(steps):
        command = controller.step(observation, 1e-3)
        upper = balance.step(sensed, 1e-3)
        lower = height.step(
            HeadStabilizerObservation(
                (legs["left"], legs["right"]),
                imu,
                observation.leg_length_command,
                leg_length_offset=upper.leg_length_offset,
            ),
            1e-3,
        )
    expected = np.zeros(len(p))
    for k, leg in enumerate(robot.legs[side] for side in ("left", "right")):
        expected[leg.hip_v_index - 6] = leg.hip_sign * (lower.hip_torque[k] + upper.hip_torque[k])
        expected[leg.knee_v_index - 6] = leg.knee_sign * lower.knee_torque[k]
        expected[leg.wheel_v_index - 6] = leg.wheel_sign * upper.wheel_torque[k]
    motors = actuator_model(robot, ActuatorParameters.of(robot))
    clipped = motors.clip(tuple(expected), tuple(v))
    np.testing.assert_allclose(command.joint_torques, clipped, rtol=1e-12, atol=1e-12)
    nominal, offsets = observation.leg_length_command, upper.leg_length_offset
    log = [upper.lean, upper.speed, nominal + offsets[0], nominal + offsets[1]]
    log += [*lower.leg_length_reference, *lower.contact_force_z, *lower.support_force_z]
    log += [float(on) for on in lower.on_ground] + list(lower.normal_force_z)
    log += [0.0, lower.stiff_blend, upper.push_torque, upper.refusal, upper.resistance_torque]
    np.testing.assert_allclose(command.log, log, rtol=1e-12, atol=1e-12)
    assert offsets[0] != offsets[1] and lower.knee_torque[0] != lower.knee_torque[1]


def test_a_joint_that_is_no_legs_gets_no_torque(head_pan_urdf):
    """DIABLO with a head that pans on the body (its roles named in a description file):
    the controller commands nothing on the head's joint."""
    path = head_pan_urdf
    path.with_suffix(".toml").write_text(default_urdf_path().with_suffix(".toml").read_text())
    robot = load_robot_model(path)
    observation, _ = _asymmetric(robot, np.random.default_rng(1))
    command = DiabloController(robot, DiabloControllerParameters.for_robot(robot)).step(
        observation, 1e-3
    )
    assert command.joint_torques[robot.joint_names().index("head_pan")] == 0.0
    assert sum(t != 0.0 for t in command.joint_torques) == 6  # the legs' six joints
