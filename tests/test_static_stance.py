"""The full-model static stance against hand-derived statics."""

import math

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn.model.static_stance import balanced_stance


@pytest.mark.parametrize("leg_length", [0.12, 0.2, 0.25])
@pytest.mark.parametrize("push", [0.0, 25.0, -40.0])
def test_contact_forces_balance_weight_and_push(robot, leg_length, push):
    params = robot.parameters
    stance = balanced_stance(robot, leg_length, horizontal_push=push)
    forces = np.array(list(stance.contact_forces.values()))
    assert forces[:, 2].sum() == pytest.approx(params.total_mass * params.gravity, rel=1e-10)
    assert forces[:, 0].sum() == pytest.approx(-push, abs=1e-9)
    assert forces[:, 1] == pytest.approx([0.0, 0.0], abs=1e-9)
    for side, (_, _, tau_wheel) in stance.joint_torques.items():
        # Wheel about its axle: motor torque + moment of the contact force = 0.
        assert tau_wheel == pytest.approx(
            params.wheel_radius * stance.contact_forces[side][0], abs=1e-9
        )
    assert robot.leg_configuration(stance.q, "left") == pytest.approx(
        robot.planar_leg.inverse_kinematics(leg_length, stance.leg_angle)
    )


def test_wheels_touch_the_ground_under_a_balanced_com(robot):
    stance = balanced_stance(robot, 0.2)
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    com = pin.centerOfMass(model, data, stance.q)
    for side in ("left", "right"):
        centre = data.oMf[robot.legs[side].wheel_center_frame_id].translation
        assert centre[2] == pytest.approx(robot.parameters.wheel_radius, abs=1e-12)
        assert com[0] == pytest.approx(centre[0], abs=1e-9)


def test_level_body_needs_the_hip_torque_of_its_com_offset(robot):
    """At zero push the hips hold the body level against its CoM's lever."""
    stance = balanced_stance(robot, 0.2)
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    body = model.inertias[1]
    hip_x = data.oMf[robot.legs["left"].hip_frame_id].translation[0]
    body_com_x = data.oMf[model.getFrameId("body")].act(body.lever)[0]
    # Paper sign: positive about -y. The body's weight pulls its front down.
    expected = -0.5 * body.mass * robot.parameters.gravity * (body_com_x - hip_x)
    hip_torques = [torques[0] for torques in stance.joint_torques.values()]
    assert hip_torques == pytest.approx([expected, expected], rel=1e-9)


def test_pitched_body_still_balances(robot):
    stance = balanced_stance(robot, 0.2, pitch=0.1)
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    assert math.atan2(-rotation[2, 0], rotation[2, 2]) == pytest.approx(0.1)
    assert stance.residual < 1e-9
