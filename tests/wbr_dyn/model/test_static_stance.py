"""The full-model static stance against hand-derived statics, on both robots."""

import math

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn import ParameterError
from wbr_dyn.model.static_stance import balanced_stance


def length_at(robot, share: float) -> float:
    """[m] the leg length ``share`` of the way through the robot's working range."""
    shortest, longest = robot.leg_length_range()
    return shortest + share * (longest - shortest)


@pytest.mark.parametrize("share", [0.1, 0.5, 0.9])
@pytest.mark.parametrize("push_share", [0.0, 0.12, -0.19])
def test_contact_forces_balance_weight_and_push(any_robot, share, push_share):
    """Pushes of a share of the weight (25 and -40 N on DIABLO). The wheel's moments
    about its axle, positive about +y (rolling forward): motor torque, the contact
    force's -r F_x and the wheel's own weight's m g dx (Upkie's wheel carries a 1 g
    virtual link on its rim, 4.7 cm off the axle) sum to zero."""
    robot = any_robot
    params = robot.parameters
    leg_length = length_at(robot, share)
    push = push_share * params.weight
    stance = balanced_stance(robot, leg_length, horizontal_push=push)
    forces = np.array(list(stance.contact_forces.values()))
    assert forces[:, 2].sum() == pytest.approx(params.total_mass * params.gravity, rel=1e-10)
    assert forces[:, 0].sum() == pytest.approx(-push, abs=1e-9)
    assert forces[:, 1] == pytest.approx([0.0, 0.0], abs=1e-9)
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, stance.q)
    for side, (_, _, tau_wheel) in stance.joint_torques.items():
        joint = robot.legs[side].wheel_joint_id
        wheel = model.inertias[joint]
        offset = data.oMi[joint].act(wheel.lever)[0] - data.oMi[joint].translation[0]
        weight_moment = wheel.mass * params.gravity * offset
        assert tau_wheel == pytest.approx(
            params.wheel_radius * stance.contact_forces[side][0] - weight_moment, abs=1e-9
        )
    assert robot.leg_configuration(stance.q, "left") == pytest.approx(
        robot.planar_leg.inverse_kinematics(leg_length, stance.leg_angle)
    )


def test_wheels_touch_the_ground_under_a_balanced_com(any_robot):
    robot = any_robot
    stance = balanced_stance(robot, robot.nominal_leg_length())
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    com = pin.centerOfMass(model, data, stance.q)
    for side in ("left", "right"):
        centre = data.oMf[robot.legs[side].wheel_center_frame_id].translation
        assert centre[2] == pytest.approx(robot.parameters.wheel_radius, abs=1e-12)
        assert com[0] == pytest.approx(centre[0], abs=1e-9)


def test_level_body_needs_the_hip_torque_of_its_com_offset(any_robot):
    """At zero push the hips hold the body level against its CoM's lever: their sum
    exactly (both hip axes on one line), each its half to 1e-4 (the statics leave the
    split free; Upkie's legs differ by a few grams)."""
    robot = any_robot
    stance = balanced_stance(robot, robot.nominal_leg_length())
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    body = model.inertias[1]
    hip_x = data.oMf[robot.legs["left"].hip_frame_id].translation[0]
    body_com_x = data.oMf[robot.body_frame_id].act(body.lever)[0]
    # Paper sign: positive about -y. The body's weight pulls its front down.
    expected = -0.5 * body.mass * robot.parameters.gravity * (body_com_x - hip_x)
    hip_torques = [torques[0] for torques in stance.joint_torques.values()]
    assert sum(hip_torques) == pytest.approx(2.0 * expected, rel=1e-9)
    assert hip_torques == pytest.approx([expected, expected], rel=1e-4)


def test_pitched_body_still_balances(any_robot):
    stance = balanced_stance(any_robot, any_robot.nominal_leg_length(), pitch=0.1)
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    assert math.atan2(-rotation[2, 0], rotation[2, 2]) == pytest.approx(0.1)
    assert stance.residual < 1e-9


def test_the_static_comparison_reports_each_stance_as_the_estimator_reads_it(robot):
    """Each row of compare_static_estimates against Pinocchio's stance solved afresh and
    the estimator run on it by hand: the paper's massless legs with k analytic and with
    k = 0, and the legs' weight subtracted, which is the statics exactly; by default
    STANCE_COUNT leg lengths strictly inside the knees' range, with no push and
    PUSH_SHARE of the weight."""
    from wbr_dyn.estimation.contact_force_estimator import (
        ForceEstimatorParameters,
        LegForceEstimator,
        analytic_wheel_coupling,
    )
    from wbr_dyn.model.leg_weight import LegWeight
    from wbr_dyn.model.static_stance import PUSH_SHARE, STANCE_COUNT, compare_static_estimates

    params = robot.parameters
    rows = compare_static_estimates(robot)
    shortest, longest = robot.leg_length_range()
    assert len(rows) == 2 * STANCE_COUNT
    assert all(shortest < row.leg_length < longest for row in rows)
    inside = np.linspace(shortest, longest, STANCE_COUNT + 2)[1:-1]
    assert sorted({row.leg_length for row in rows}) == pytest.approx(np.round(inside, 3), abs=0)
    assert {row.horizontal_push for row in rows} == {0.0, round(PUSH_SHARE * params.weight, 1)}
    k1, k2 = analytic_wheel_coupling(robot)
    for row in rows[:4]:
        stance = balanced_stance(robot, row.leg_length, horizontal_push=row.horizontal_push)
        rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
        inputs = (
            *robot.leg_configuration(stance.q, "left"),
            *stance.joint_torques["left"],
            rotation[2, 0],
            rotation[2, 2],
            params.gravity,
        )
        contact = stance.contact_forces["left"][2]
        assert row.contact_force_z == pytest.approx(contact, rel=1e-12)
        assert row.wheel_torque == pytest.approx(stance.joint_torques["left"][2], rel=1e-12)
        estimates = {}
        for name, coupling, subtract in (
            ("analytic", (k1, k2), False),
            ("uncoupled", (0.0, 0.0), False),
            ("weight", (k1, k2), True),
        ):
            estimator = LegForceEstimator(
                robot.planar_leg,
                ForceEstimatorParameters(
                    mass=params.head_mass, k1=coupling[0], k2=coupling[1], leg_weight=subtract
                ),
                LegWeight(robot, "left"),
            )
            estimator.step(*inputs)
            estimates[name] = estimator.support_force_z
        assert row.estimate_z == pytest.approx(estimates["analytic"], rel=1e-12)
        assert row.estimate_uncoupled_z == pytest.approx(estimates["uncoupled"], rel=1e-12)
        assert row.estimate_leg_weight_z == pytest.approx(row.through_leg_force_z, abs=1e-8)
        assert row.passed


def test_a_stance_records_its_leg_length_and_refuses_a_bad_input_by_name(robot):
    stance = balanced_stance(robot, 0.21, horizontal_push=3.0)
    assert stance.leg_length == 0.21
    for name, fields in (
        ("leg_length", {"leg_length": math.nan}),
        ("horizontal_push", {"leg_length": 0.2, "horizontal_push": math.inf}),
        ("pitch", {"leg_length": 0.2, "pitch": math.nan}),
    ):
        with pytest.raises(ParameterError, match=f"^{name} must be a finite number"):
            balanced_stance(robot, **fields)


def test_the_skew_matrix_is_the_cross_product():
    """[v]x w = v x w (numpy's cross) for random vectors: the lever's moment of a force."""
    from wbr_dyn.model.static_stance import _skew

    rng = np.random.default_rng(3)
    for v, w in rng.normal(size=(10, 2, 3)):
        np.testing.assert_allclose(_skew(v) @ w, np.cross(v, w), atol=1e-15)


@pytest.mark.parametrize(("pitch", "push"), [(0.0, 200.0), (0.3, 100.0), (0.3, 200.0)])
def test_a_pushed_stance_balances_the_pitch_moment_with_the_legs_below_the_hips(robot, pitch, push):
    """About the wheels' contact line, gravity at Pinocchio's CoM and the push at the body
    frame's origin cancel, M g (x_com - x_c) + F z_body = 0, with the legs below the hips
    (|leg angle - pitch| < pi / 2), on a level and a pitched body (where the secant alone
    wanders off)."""
    stance = balanced_stance(robot, robot.nominal_leg_length(), horizontal_push=push, pitch=pitch)
    assert abs(stance.leg_angle - pitch) < 0.5 * math.pi
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    com = pin.centerOfMass(model, data, stance.q)
    contact_x = data.oMf[robot.legs["left"].wheel_center_frame_id].translation[0]
    body_z = data.oMf[robot.body_frame_id].translation[2]
    weight = robot.parameters.total_mass * robot.parameters.gravity
    assert weight * (com[0] - contact_x) + push * body_z == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("push", [300.0, 1e9, -1e9])
def test_a_push_the_legs_cannot_lean_into_is_refused(robot, push):
    """Past about 285 N on DIABLO no leg angle with the legs below the hips balances the
    push (its lever shrinks as the legs lean): refused, not balanced with the legs up."""
    with pytest.raises(ParameterError, match="no balanced stance with the legs below the hips"):
        balanced_stance(robot, robot.nominal_leg_length(), horizontal_push=push)
