"""DIABLO's whole controller: its defaults, its joint torques in the model's joint
order and signs at the balanced stance against Pinocchio's statics, and every step of
its channels (an airborne spell, standing then driving) against its parts put together
by hand."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn import ParameterError, default_urdf_path, load_robot_model
from wbr_dyn.control.airborne import AirborneMonitor, AirborneParameters, hanging_torques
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
from wbr_dyn.control.suspension import SuspensionSettings, SuspensionStabilizer
from wbr_dyn.control.target_stabilizer import TargetParameters, TargetStabilizer
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.model.actuators import ActuatorParameters, actuator_model
from wbr_dyn.model.leg_weight import LegWeight
from wbr_dyn.model.standing_range import standing_leg_range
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


def _standing(robot, length=None):
    """The balanced stance at the nominal leg length (or ``length`` [m]), at rest: the
    observation in the model's joint order and signs (Pinocchio's configuration), and the
    stance."""
    length = robot.nominal_leg_length() if length is None else length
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


class _ByHand:
    """DIABLO's controller put together from its parts as its module doc says: each
    leg's sensors in the paper's convention (each joint's sign and offset), the IMU's
    world-vertical specific force (R a)_z by numpy, the balance, the airborne monitor
    (hanging_torques in flight, the balance reset keeping its speed at the touchdown)
    and the height channel (its legs' links, the knees' standing range of leg lengths,
    a wheel's static load half the weight; standing until the operator commands a
    motion), the torques put back through each joint's sign and
    clipped by the motors; the log their values in order."""

    def __init__(self, robot, params):
        self.robot, self.params = robot, params
        self.balance = BalanceController(robot, params.balance)
        carried = self.balance.carried_com
        weights = (LegWeight(robot, "left", carried), LegWeight(robot, "right", carried))
        travel, load = standing_leg_range(robot), 0.5 * robot.parameters.weight
        channel = params.height_channel
        if channel == "paper":
            self.height = HeadStabilizer(robot.planar_leg, params.stabilizer, weights)
        elif channel == "target":
            self.height = TargetStabilizer(
                robot.planar_leg, params.target, params.stabilizer, travel, load, weights
            )
        else:
            self.height = SuspensionStabilizer(
                robot.planar_leg, params.suspension_law(robot), params.stabilizer, weights, travel
            )
        self.standing = True  # until the operator commands a motion
        self.monitor = AirborneMonitor(params.airborne)
        self.motors = actuator_model(robot, ActuatorParameters.of(robot))

    def step(self, observation, dt):
        """(joint torques, log) of one step."""
        robot = self.robot
        p, v, t = (
            np.array(x)
            for x in (
                observation.joint_positions,
                observation.joint_velocities,
                observation.joint_torques,
            )
        )
        rotation = pin.Quaternion(np.array(observation.orientation)).toRotationMatrix()
        wheels = [robot.legs[side] for side in ("left", "right")]
        legs = [
            LegSensors(
                leg.hip_sign * p[leg.hip_v_index - 6] + leg.hip_offset,
                leg.knee_sign * p[leg.knee_v_index - 6] + leg.knee_offset,
                leg.hip_sign * v[leg.hip_v_index - 6],
                leg.knee_sign * v[leg.knee_v_index - 6],
                leg.hip_sign * t[leg.hip_v_index - 6],
                leg.knee_sign * t[leg.knee_v_index - 6],
                leg.wheel_sign * t[leg.wheel_v_index - 6],
            )
            for leg in wheels
        ]
        wheel_velocities = tuple(w.wheel_sign * v[w.wheel_v_index - 6] for w in wheels)
        upper = self.balance.step(
            BalanceInput(
                hip_angles=(legs[0].hip_angle, legs[1].hip_angle),
                knee_angles=(legs[0].knee_angle, legs[1].knee_angle),
                hip_velocities=(legs[0].hip_velocity, legs[1].hip_velocity),
                knee_velocities=(legs[0].knee_velocity, legs[1].knee_velocity),
                wheel_angles=tuple(w.wheel_sign * p[w.wheel_v_index - 6] for w in wheels),
                wheel_velocities=wheel_velocities,
                rotation=tuple(rotation.reshape(-1)),
                angular_velocity=observation.angular_velocity,
                linear_acceleration=observation.linear_acceleration,
                speed_command=observation.speed_command,
                yaw_rate_command=observation.yaw_rate_command,
            ),
            dt,
        )
        airborne = self.monitor.airborne
        if airborne:
            upper = hanging_torques(
                self.params.airborne,
                robot.planar_leg,
                (legs[0], legs[1]),
                wheel_velocities,
                self.balance.split_gains,
                upper,
            )
        if observation.speed_command or observation.yaw_rate_command:
            self.standing = False
        vertical = float((rotation @ observation.linear_acceleration)[2])
        imu = ImuReading(vertical, rotation[2, 0], rotation[2, 2])
        lower = self.height.step(
            HeadStabilizerObservation(
                (legs[0], legs[1]),
                imu,
                observation.leg_length_command,
                leg_length_offset=upper.leg_length_offset,
                airborne=airborne,
                standing=self.standing,
            ),
            dt,
        )
        if self.monitor.update(lower.force_on_ground, dt) == "touchdown":
            self.balance.reset(keep_speed=True)
        expected = np.zeros(len(p))
        for k, leg in enumerate(wheels):
            hip = lower.hip_torque[k] + upper.hip_torque[k]
            expected[leg.hip_v_index - 6] = leg.hip_sign * hip
            expected[leg.knee_v_index - 6] = leg.knee_sign * lower.knee_torque[k]
            expected[leg.wheel_v_index - 6] = leg.wheel_sign * upper.wheel_torque[k]
        nominal, offsets = observation.leg_length_command, upper.leg_length_offset
        log = [upper.lean, upper.speed, nominal + offsets[0], nominal + offsets[1]]
        log += [*lower.leg_length_reference, *lower.contact_force_z, *lower.support_force_z]
        log += [float(on) for on in lower.on_ground] + list(lower.normal_force_z)
        log += [float(airborne), lower.stiff_blend, upper.push_torque, upper.refusal]
        log += [upper.resistance_torque]
        return self.motors.clip(tuple(expected), tuple(v)), log, (upper, lower)


@pytest.mark.parametrize("leg_weight", [False, True])
@pytest.mark.parametrize("steps", [1, 3])
def test_the_command_is_its_balance_and_height_channel_on_the_same_sensors(
    wired_robot, steps, leg_weight
):
    """With each leg on its own: the joint torques and the log are those of the parts
    put together by hand (``_ByHand``)."""
    robot = wired_robot
    rng = np.random.default_rng(4)
    observation, _ = _asymmetric(robot, rng)
    params = DiabloControllerParameters.for_robot(robot)
    estimator = dataclasses.replace(params.stabilizer.estimator, leg_weight=leg_weight)
    stabilizer = dataclasses.replace(params.stabilizer, estimator=estimator)
    params = dataclasses.replace(params, stabilizer=stabilizer)
    controller = DiabloController(robot, params)
    assert controller.parameters is params
    by_hand = _ByHand(robot, params)
    for _ in range(steps):
        command = controller.step(observation, 1e-3)
        torques, log, (upper, lower) = by_hand.step(observation, 1e-3)
    np.testing.assert_allclose(command.joint_torques, torques, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(command.log, log, rtol=1e-12, atol=1e-12)
    offsets = upper.leg_length_offset
    assert offsets[0] != offsets[1] and lower.knee_torque[0] != lower.knee_torque[1]


def _carrying(robot, observation, stance, knee_torque=None):
    """``observation`` with each leg's sensed torques those of the balanced ``stance``
    (the legs carry the body), or with each knee sensing ``knee_torque`` [N m] in the
    paper's convention and the hips none (the legs hold the wheels up)."""
    torques = list(observation.joint_torques)
    for side, leg in robot.legs.items():
        hip, knee = stance.joint_torques[side][:2]
        if knee_torque is not None:
            hip, knee = 0.0, knee_torque
        torques[leg.hip_v_index - 6] = leg.hip_sign * hip
        torques[leg.knee_v_index - 6] = leg.knee_sign * knee
    return dataclasses.replace(observation, joint_torques=tuple(torques))


def test_an_airborne_spell_hangs_the_legs_brakes_the_wheels_and_lands(robot):
    """Driving at 0.05 m/s, the legs' sensed torques carry the body for 20 ms, hold the
    wheels up for 100 ms (the force detector's normal forces below its off threshold),
    then carry the body again. After the 30 ms lift-off time the controller is airborne
    (its log says so, both wheels off): the hips and wheels take ``hanging_torques`` (the
    wheels braked), the legs the hanging force; at the touchdown the balance is reset,
    keeping its speed. Each step is the parts put together by hand (``_ByHand``)."""
    observation, stance = _standing(robot)
    size = len(observation.joint_velocities)
    rates = tuple(np.random.default_rng(2).uniform(-2.0, 2.0, size))
    observation = dataclasses.replace(observation, joint_velocities=rates, speed_command=0.05)
    params = DiabloControllerParameters.for_robot(robot)
    controller, by_hand = DiabloController(robot, params), _ByHand(robot, params)
    names = [
        name if width == 1 else f"{name}[{i}]"
        for name, width in LOG_CHANNELS.items()
        for i in range(width)
    ]
    flags = []
    for step in range(200):
        hanging = 20 <= step < 120
        sensed = _carrying(robot, observation, stance, knee_torque=4.0 if hanging else None)
        command = controller.step(sensed, 1e-3)
        torques, log, _ = by_hand.step(sensed, 1e-3)
        np.testing.assert_allclose(command.joint_torques, torques, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(command.log, log, rtol=1e-12, atol=1e-12)
        flags.append(dict(zip(names, command.log, strict=True)))
    airborne = [f["airborne"] for f in flags]
    assert airborne.index(1.0) - 20 == pytest.approx(30, abs=6)  # debounced, then lift-off
    assert sum(airborne[120:]) < 10 and airborne[-1] == 0.0  # landed
    assert sum(airborne) > 60
    for f in flags[60:120]:
        assert f["contact_estimated[0]"] == f["contact_estimated[1]"] == 0.0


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


@pytest.mark.parametrize("channel", ["skyhook", "lqr-suspension", "target"])
def test_each_soft_channel_is_its_parts_standing_then_driving_near_an_end_stop(robot, channel):
    """Legs 25 mm from their longest (inside the travel guard's margins), the estimator
    subtracting the legs' links, a 0.1 s start delay: standing for 0.3 s with no command
    (a target channel calibrates while it stands, from 0.2 s), then driving at 0.05 m/s;
    each step is the parts put together by hand (``_ByHand``), the accelerometer reading
    a 2 Hz heave of 0.5 m/s^2 throughout; a suspension's travel guard acts, a target's
    adjustment moves."""
    longest = standing_leg_range(robot)[1]
    observation, stance = _standing(robot, longest - 0.025)
    observation = _carrying(robot, observation, stance)
    params = DiabloControllerParameters.for_robot(robot, height_channel=channel)
    estimator = dataclasses.replace(params.stabilizer.estimator, leg_weight=True)
    stabilizer = dataclasses.replace(params.stabilizer, estimator=estimator, start_delay=0.1)
    params = dataclasses.replace(params, stabilizer=stabilizer)
    controller, by_hand = DiabloController(robot, params), _ByHand(robot, params)
    blends = []  # the guard's blend, or the target's adjustment [m]
    for step in range(400):
        heave = 0.5 * math.sin(2 * math.pi * 2.0 * step * 1e-3)  # [m/s^2]
        accelerometer = np.array(observation.linear_acceleration) * (1 + heave / 9.81)
        driving = dataclasses.replace(
            observation,
            linear_acceleration=tuple(accelerometer),
            speed_command=0.05 * (step >= 300),
        )
        command = controller.step(driving, 1e-3)
        torques, log, (_, lower) = by_hand.step(driving, 1e-3)
        np.testing.assert_allclose(command.joint_torques, torques, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(command.log, log, rtol=1e-12, atol=1e-12)
        blends.append(lower.stiff_blend if channel != "target" else lower.length_adjustment)
    assert max(np.abs(blends)) > (0.1 if channel != "target" else 1e-4)
