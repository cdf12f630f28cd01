"""DIABLO's whole controller: its defaults, and its joint torques in the model's joint
order and signs at the balanced stance, against Pinocchio's statics."""

import dataclasses

import pinocchio as pin
import pytest

from wbr_dyn import ParameterError
from wbr_dyn.control.airborne import AirborneParameters
from wbr_dyn.control.balance_controller import BalanceParameters
from wbr_dyn.control.controller import Observation
from wbr_dyn.control.design_rules import brake_damping
from wbr_dyn.control.diablo_controller import (
    HEIGHT_CHANNELS,
    LOG_CHANNELS,
    DiabloController,
    DiabloControllerParameters,
)
from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.control.height_controller import HeightController
from wbr_dyn.control.lqr_suspension import LqrSuspensionParameters
from wbr_dyn.control.skyhook import SkyhookParameters
from wbr_dyn.control.suspension import SuspensionSettings
from wbr_dyn.control.target_stabilizer import TargetParameters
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
