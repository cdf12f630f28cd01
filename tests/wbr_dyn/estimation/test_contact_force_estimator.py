"""Eqs. (5)-(9): recovery of known forces, k1/k2, signs, singular and bad input."""

import math

import numpy as np
import pytest

from wbr_dyn import ParameterError, PlanarLeg, load_robot_model
from wbr_dyn.estimation.contact_force_estimator import (
    ForceEstimatorParameters,
    LegForceEstimator,
    analytic_wheel_coupling,
)
from wbr_dyn.model.static_stance import balanced_stance, compare_static_estimates

LEG = PlanarLeg(0.14)
G = 9.81


def estimator(mass=10.0, k1=0.0, k2=0.0, **kwargs):
    return LegForceEstimator(LEG, ForceEstimatorParameters(mass=mass, k1=k1, k2=k2, **kwargs))


def random_cases(count, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q1 = rng.uniform(-2.0, 2.0)
        q2 = rng.uniform(0.3, 2.7)
        force = rng.uniform(-300.0, 300.0, 2)
        yield q1, q2, force


@pytest.mark.parametrize(("q1", "q2", "force"), list(random_cases(100)))
def test_known_force_is_recovered(q1, q2, force):
    """tau = J^T F for a force F the leg exerts: the estimator returns F to 1e-9."""
    tau = LEG.jacobian_matrix(q1, q2).T @ force
    est = estimator()
    f_z = est.step(q1, q2, tau[0], tau[1], 0.0, 0.0, 1.0, 0.0)
    assert est.valid
    assert (est.axle_force_x, est.axle_force_z) == pytest.approx(tuple(force), abs=1e-9)
    assert f_z == pytest.approx(force[1], abs=1e-9)
    assert est.support_force_z == pytest.approx(-force[1], abs=1e-9)


@pytest.mark.parametrize(("q1", "q2", "force"), list(random_cases(20, seed=1)))
def test_k1_k2_enter_as_eq_6(q1, q2, force):
    tau_hip, tau_knee, tau_wheel, k1, k2 = *force, 7.0, 0.37, -1.9
    with_wheel = estimator(k1=k1, k2=k2)
    folded_in = estimator()
    a = with_wheel.step(q1, q2, tau_hip, tau_knee, tau_wheel, 0.0, 1.0, G)
    b = folded_in.step(
        q1, q2, tau_hip + k1 * tau_wheel, tau_knee + k2 * tau_wheel, 0.0, 0.0, 1.0, G
    )
    assert a == b
    assert with_wheel.axle_force_x == folded_in.axle_force_x


def test_vertical_is_taken_through_the_body_orientation():
    pitch = 0.3  # the body x axis points down by 0.3 rad: R_zx = -sin, R_zz = cos
    q1, q2 = -0.7, 1.4
    force = np.array([12.0, -80.0])
    tau = LEG.jacobian_matrix(q1, q2).T @ force
    est = estimator()
    est.step(q1, q2, *tau, 0.0, -math.sin(pitch), math.cos(pitch), 0.0)
    vertical = -math.sin(pitch) * force[0] + math.cos(pitch) * force[1]
    assert est.support_force_z == pytest.approx(-vertical, abs=1e-9)


def test_static_load_cancels_when_m_is_the_carried_mass():
    """Newton for the head: a leg holding m/2 at rest gives F_z = 0."""
    mass = 15.0
    q1, q2 = LEG.inverse_kinematics(0.2, 0.05)
    # The leg pushes the axle straight down with the weight it carries.
    tau = LEG.jacobian_matrix(q1, q2).T @ np.array([0.0, -0.5 * mass * G])
    est = estimator(mass=mass)
    assert est.step(q1, q2, *tau, 0.0, 0.0, 1.0, G) == pytest.approx(0.0, abs=1e-9)
    lighter = estimator(mass=0.77 * mass)
    assert lighter.step(q1, q2, *tau, 0.0, 0.0, 1.0, G) == pytest.approx(-0.23 * 0.5 * mass * G)


@pytest.mark.parametrize("q2", [0.0, 0.01, math.pi, -math.pi + 0.01])
def test_singular_leg_holds_the_last_valid_estimate(q2):
    est = estimator()
    first = est.step(-0.5, 1.2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
    assert est.valid
    assert est.step(0.0, q2, 3.0, -10.0, 0.0, 0.0, 1.0, G) == first
    assert not est.valid


@pytest.mark.parametrize("position", range(8))
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_holds_the_last_valid_estimate(position, bad):
    inputs = [-0.5, 1.2, 3.0, -10.0, 1.0, 0.0, 1.0, G]
    est = estimator(k1=1.0, k2=1.0)
    first = est.step(*inputs)
    inputs[position] = bad
    held = est.step(*inputs)
    assert held == first and math.isfinite(held)
    assert not est.valid


def test_first_sample_invalid_returns_zero():
    est = estimator()
    assert est.step(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, G) == 0.0
    assert not est.valid


def test_output_is_clipped_on_both_sides():
    """A knee torque of +-50 N m on a nearly straight leg asks for forces far past
    max_force, one each way: both the support force and F_z end at +-max_force."""
    est = estimator(max_force=100.0)
    q1, q2 = -0.3, 0.06  # nearly straight: large force from modest torques
    supports, contacts = [], []
    for knee in (50.0, -50.0):
        contacts.append(est.step(q1, q2, 0.0, knee, 0.0, 0.0, 1.0, 0.0))
        supports.append(est.support_force_z)
    assert sorted(supports) == [-100.0, 100.0]
    assert sorted(contacts) == [-100.0, 100.0]
    assert supports == [-c for c in contacts]  # no acceleration: F_z = -support


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mass": -1.0}, "mass must be > 0, got -1.0"),
        ({"mass": 0.0}, "mass must be > 0, got 0.0"),
        ({"mass": math.nan}, "mass must be a finite number, got nan"),
        ({"k1": math.nan}, "k1 must be a finite number, got nan"),
        ({"min_singularity_measure": 0.0}, "min_singularity_measure must be > 0, got 0.0"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        ForceEstimatorParameters(**{"mass": 10.0, **kwargs})


def test_a_wheel_axis_flipped_in_the_urdf_keeps_the_estimate_exact(robot, modified_urdf):
    """Both wheel axes along -y: the wheels' URDF signs flip, the torques measured
    positive forward do not, so k1 = k2 = 1 still projects the reaction exactly:
    the estimate against the full model under a push is as good as before."""
    flipped = load_robot_model(modified_urdf(('<axis xyz="0 1 0"/>', '<axis xyz="0 -1 0"/>')))
    assert [leg.wheel_sign for leg in flipped.legs.values()] == [-1.0, -1.0]
    assert analytic_wheel_coupling(flipped) == (1.0, 1.0)
    for model in (robot, flipped):
        stances = compare_static_estimates(model, leg_lengths=(0.18,), pushes=(30.0,))
        assert abs(stances[0].wheel_torque) > 1.0 and stances[0].passed
        assert abs(stances[0].error) < abs(stances[0].uncoupled_error)


# Full rigid-body model: the robot balanced on flat ground, solved with Pinocchio.
LEG_LENGTHS = [0.10, 0.14, 0.18, 0.22, 0.26]
PUSHES = [0.0, 30.0, -30.0]


@pytest.mark.parametrize("leg_length", LEG_LENGTHS)
@pytest.mark.parametrize("push", PUSHES)
def test_estimate_against_full_model_static_stance(robot, leg_length, push):
    """The planar estimate sees the contact force minus the wheel's weight.

    Tolerance: the weight of the leg links (thigh and shank), the most a
    massless-leg model can miss of a static load. The wheel coupling k1 = k2 = 1
    must beat k1 = k2 = 0 whenever the wheel carries torque.
    """
    params = robot.parameters
    stance = balanced_stance(robot, leg_length, horizontal_push=push)
    assert stance.residual < 1e-9
    total_normal = sum(force[2] for force in stance.contact_forces.values())
    assert total_normal == pytest.approx(params.total_mass * params.gravity, rel=1e-9)
    tolerance = params.leg_mass * params.gravity
    for side, (tau_hip, tau_knee, tau_wheel) in stance.joint_torques.items():
        q1, q2 = robot.leg_configuration(stance.q, side)
        truth = stance.contact_forces[side]
        through_leg = truth[2] - params.wheel_mass * params.gravity
        errors = {}
        for k in (0.0, 1.0):
            est = LegForceEstimator(
                robot.planar_leg, ForceEstimatorParameters(mass=params.head_mass, k1=k, k2=k)
            )
            est.step(q1, q2, tau_hip, tau_knee, tau_wheel, 0.0, 1.0, params.gravity)
            errors[k] = (est.support_force_z - through_leg, est.axle_force_x + truth[0])
        assert abs(errors[1.0][0]) < tolerance
        assert abs(errors[1.0][1]) < tolerance
        if push:
            assert abs(tau_wheel) > 0.5
            assert np.hypot(*errors[1.0]) < np.hypot(*errors[0.0])


def test_reset_forgets_every_force_and_holds_zero_until_the_next_valid_sample():
    est = estimator()
    est.step(-0.5, 1.2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
    assert est.valid and est.axle_force_x != 0.0 and est.support_force_z != 0.0
    est.reset()
    assert (est.axle_force_x, est.axle_force_z, est.support_force_z) == (0.0, 0.0, 0.0)
    assert est.contact_force_z == 0.0 and est.valid is False
    assert est.step(-0.5, 0.0, 3.0, -10.0, 0.0, 0.0, 1.0, G) == 0.0  # straight: singular
    assert est.valid is False and est.support_force_z == 0.0


def test_the_singularity_threshold_is_the_parameters():
    """|sin q2| = 0.3 passes the default 0.05 and is refused at 0.5."""
    q2 = math.asin(0.3)
    assert estimator().step(-0.5, q2, 3.0, -10.0, 0.0, 0.0, 1.0, G) != 0.0
    strict = estimator(min_singularity_measure=0.5)
    assert strict.step(-0.5, q2, 3.0, -10.0, 0.0, 0.0, 1.0, G) == 0.0
    assert strict.valid is False


def test_a_leg_weight_given_to_an_estimator_that_does_not_ask_for_it_is_ignored(robot):
    """The paper's massless legs (leg_weight off): the estimate is the same with or
    without the leg's links given."""
    from wbr_dyn.model.leg_weight import LegWeight

    parameters = ForceEstimatorParameters(mass=10.0)
    bare = LegForceEstimator(robot.planar_leg, parameters)
    given = LegForceEstimator(robot.planar_leg, parameters, LegWeight(robot, "left"))
    inputs = (-0.5, 1.2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
    assert given.step(*inputs) == bare.step(*inputs)
    assert given.support_force_z == bare.support_force_z


def test_a_non_finite_sample_says_the_estimate_is_not_valid():
    est = estimator()
    est.step(-0.5, 1.2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
    est.step(-0.5, 1.2, math.nan, -10.0, 0.0, 0.0, 1.0, G)
    assert est.valid is False


@pytest.mark.parametrize("pitch", [0.2, -0.15])
@pytest.mark.parametrize("push", [0.0, 5.0])
def test_the_links_weight_off_recovers_pinocchios_forces_on_a_pitched_body(any_robot, pitch, push):
    """Pinocchio's static stance with the body pitched: the estimator that subtracts the
    leg's links (leg_weight) recovers the wheel's support (its contact force less the
    wheel's weight) and the world-horizontal force to rounding, through the body's tilted
    axes; the paper's massless one misses the links' weight, which its
    links_support_force_z takes off."""
    import pinocchio as pin

    from wbr_dyn.model.leg_weight import LegWeight

    params = any_robot.parameters
    stance = balanced_stance(
        any_robot, any_robot.nominal_leg_length(), horizontal_push=push, pitch=pitch
    )
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    body = (rotation[2, 0], rotation[2, 2])  # the body's x and z axes' world z
    for side, (tau_hip, tau_knee, tau_wheel) in stance.joint_torques.items():
        q1, q2 = any_robot.leg_configuration(stance.q, side)
        truth = stance.contact_forces[side]
        through_leg = truth[2] - params.wheel_mass * params.gravity
        weight = LegWeight(any_robot, side)
        subtracting = LegForceEstimator(
            any_robot.planar_leg, ForceEstimatorParameters(mass=1.0, leg_weight=True), weight
        )
        paper = LegForceEstimator(any_robot.planar_leg, ForceEstimatorParameters(mass=1.0), weight)
        for est in (subtracting, paper):
            est.step(q1, q2, tau_hip, tau_knee, tau_wheel, *body, params.gravity)
        assert subtracting.support_force_z == pytest.approx(through_leg, abs=1e-8)
        assert subtracting.links_support_force_z == pytest.approx(through_leg, abs=1e-8)
        horizontal = (
            rotation[0, 0] * subtracting.axle_force_x + rotation[0, 2] * subtracting.axle_force_z
        )
        assert horizontal == pytest.approx(-truth[0], abs=1e-8)
        assert paper.links_support_force_z == pytest.approx(through_leg, abs=1e-8)
        assert abs(paper.support_force_z - through_leg) > 1.0  # [N] the links' weight missed


def test_reset_zeroes_the_support_with_the_links_weight_off_too(robot):
    from wbr_dyn.model.leg_weight import LegWeight

    est = LegForceEstimator(
        robot.planar_leg,
        ForceEstimatorParameters(mass=1.0, leg_weight=True),
        LegWeight(robot, "left"),
    )
    est.step(-0.5, 1.2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
    assert est.links_support_force_z != 0.0
    est.reset()
    assert est.links_support_force_z == 0.0


def test_the_links_solve_keeps_the_estimators_own_singularity_threshold(robot):
    """|sin q2| = 0.03: refused by the default 0.05, valid at a threshold of 0.01 for
    the force and for the links' weight alike."""
    from wbr_dyn.model.leg_weight import LegWeight

    q2 = math.asin(0.03)
    for threshold, valid in ((0.01, True), (0.05, False)):
        est = LegForceEstimator(
            robot.planar_leg,
            ForceEstimatorParameters(mass=1.0, leg_weight=True, min_singularity_measure=threshold),
            LegWeight(robot, "left"),
        )
        est.step(-0.5, q2, 3.0, -10.0, 0.0, 0.0, 1.0, G)
        assert est.valid is valid
