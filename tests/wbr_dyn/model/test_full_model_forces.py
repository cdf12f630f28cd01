"""Full-model contact forces against Pinocchio's own dynamics, and the k fit."""

import numpy as np
import pinocchio as pin
import pytest

from analysis.model_checks.full_model_comparison import ForceSignals, compare, estimate_terms
from analysis.model_checks.k_tuning import fit_k, write_gains
from wbr_dyn.estimation.contact_force_estimator import ForceEstimatorParameters, LegForceEstimator
from wbr_dyn.model.full_model_forces import ContactForceSolver
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.overrides import apply_overrides, load_config
from wbr_dyn.run_log import RunLog


def _contact_points(robot, q):
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, q)
    points = np.array(
        [data.oMf[leg.wheel_center_frame_id].translation for leg in robot.legs.values()]
    )
    points[:, 2] -= robot.parameters.wheel_radius
    return points


@pytest.mark.parametrize("share", [0.1, 0.5, 0.9])
def test_static_stance_forces_are_recovered(any_robot, share):
    """The solver's forces from the stance's torques, at lengths through the range."""
    robot = any_robot
    shortest, longest = robot.leg_length_range()
    stance = balanced_stance(robot, shortest + share * (longest - shortest))
    torques = np.zeros(robot.model.nv - 6)
    for side, leg in robot.legs.items():
        hip, knee, wheel = stance.joint_torques[side]
        torques[leg.hip_v_index - 6] = leg.hip_sign * hip
        torques[leg.knee_v_index - 6] = leg.knee_sign * knee
        torques[leg.wheel_v_index - 6] = leg.wheel_sign * wheel
    solution = ContactForceSolver(robot).solve(
        stance.q,
        np.zeros(robot.model.nv),
        np.zeros(robot.model.nv),
        torques,
        _contact_points(robot, stance.q),
    )
    np.testing.assert_allclose(
        solution.forces, np.array(list(stance.contact_forces.values())), atol=1e-8
    )
    assert solution.residual < 1e-8


@pytest.mark.parametrize("on_the_rim", [False, True])
def test_forces_behind_a_forward_dynamics_step_are_recovered(any_robot, on_the_rim):
    """Apply known contact forces through Pinocchio's ABA; the solver gets them back,
    under the axle or (a curb's corner) on the rim 0.6 rad ahead and 10 mm to the side,
    where the lever to the contact has all three components."""
    robot = any_robot
    model, data = robot.model, robot.model.createData()
    rng = np.random.default_rng(0)
    stance = balanced_stance(robot, robot.nominal_leg_length())
    q = stance.q
    v = rng.normal(0.0, 0.5, model.nv)
    tau = np.concatenate([np.zeros(6), rng.normal(0.0, 5.0, model.nv - 6)])
    points = _contact_points(robot, q)
    if on_the_rim:
        radius = robot.parameters.wheel_radius
        points += [radius * np.sin(0.6), 0.01, radius * (1.0 - np.cos(0.6))]
    forces = np.array([[12.0, 3.0, 110.0], [-8.0, 3.0, 95.0]])  # no squeeze across y
    pin.framesForwardKinematics(model, data, q)
    external = pin.StdVec_Force()
    for _ in range(model.njoints):
        external.append(pin.Force.Zero())
    for side, point, force in zip(("left", "right"), points, forces, strict=True):
        joint = robot.legs[side].wheel_joint_id
        placement = data.oMi[joint]
        local_point = placement.actInv(point)
        local_force = placement.rotation.T @ force
        external[joint] = pin.Force(local_force, np.cross(local_point, local_force))
    a = pin.aba(model, data, q, v, tau, external)
    solution = ContactForceSolver(robot).solve(q, v, a, tau[6:], points)
    np.testing.assert_allclose(solution.forces, forces, atol=1e-6)


@pytest.mark.parametrize("count", [1, 3])
def test_a_contact_point_per_wheel_is_required(robot, count):
    """Two wheels, two contact points: one or three is an error, not a truncation."""
    stance = balanced_stance(robot, robot.nominal_leg_length())
    zeros = np.zeros(robot.model.nv)
    points = np.resize(_contact_points(robot, stance.q), (count, 3))
    with pytest.raises(ValueError):
        ContactForceSolver(robot).solve(stance.q, zeros, zeros, zeros[6:], points)


def test_estimate_terms_match_the_estimator(any_robot):
    """The vectorised estimate of the analysis against the 1 kHz estimator itself, in
    the paper's angles (the model's signs and offsets applied to the URDF's)."""
    robot = any_robot
    rng = np.random.default_rng(2)
    count = 50
    positions = np.zeros((count, 6))
    torques = rng.normal(0.0, 8.0, (count, 6))
    low, high = robot.knee_range()
    paper = {}
    for side, leg in robot.legs.items():
        hip, knee, _ = robot.columns(side)
        q1, q2 = rng.uniform(-1.0, 1.0, count), rng.uniform(low, high, count)
        positions[:, hip] = leg.hip_sign * (q1 - leg.hip_offset)
        positions[:, knee] = leg.knee_sign * (q2 - leg.knee_offset)
        paper[side] = (q1, q2)
    pitch = rng.uniform(-0.3, 0.3, count)
    orientation = np.column_stack(
        [np.zeros(count), np.sin(pitch / 2), np.zeros(count), np.cos(pitch / 2)]
    )
    log = RunLog(
        {
            "time": np.arange(count) * 1e-3,
            "joint_positions": positions,
            "joint_torques": torques,
            "head_orientation": orientation,
        }
    )
    terms = estimate_terms(log, robot)
    k1, k2 = 0.7, 1.3
    estimator = LegForceEstimator(
        robot.planar_leg, ForceEstimatorParameters(mass=10.0, k1=k1, k2=k2)
    )
    leg = robot.legs["left"]
    hip, knee, wheel = robot.columns("left")
    q1, q2 = paper["left"]
    for n in range(count):
        estimator.step(
            q1[n],
            q2[n],
            leg.hip_sign * torques[n, hip],
            leg.knee_sign * torques[n, knee],
            leg.wheel_sign * torques[n, wheel],
            -np.sin(pitch[n]),
            np.cos(pitch[n]),
            9.81,
        )
        expected = terms[n, 0, 0] + k1 * terms[n, 0, 1] + k2 * terms[n, 0, 2]
        assert expected == pytest.approx(estimator.support_force_z, abs=1e-9)


def _synthetic(k1, k2, seed, noise=0.0):
    rng = np.random.default_rng(seed)
    count = 2000
    terms = rng.normal(0.0, 10.0, (count, 2, 3))
    truth = (
        terms[:, :, 0]
        + k1 * terms[:, :, 1]
        + k2 * terms[:, :, 2]
        + noise * rng.normal(size=(count, 2))
    )
    zeros = np.zeros((count, 2))
    return ForceSignals(
        np.linspace(1.0, 3.0, count),
        truth,
        truth,
        zeros,
        zeros,
        truth,
        terms,
        np.zeros(count),
        28.9,
    )


def test_fit_recovers_known_gains():
    runs = {f"run{i}": _synthetic(0.8, 1.2, i) for i in range(3)}
    fit = fit_k(runs, "pinocchio")
    assert fit.k == pytest.approx((0.8, 1.2), abs=1e-9)
    for k1, k2, held_out in fit.cross_validated.values():
        assert (k1, k2) == pytest.approx((0.8, 1.2), abs=1e-9) and held_out < 1e-9


def test_fit_uncertainty_and_ridge():
    runs = {f"run{i}": _synthetic(0.8, 1.2, i, noise=5.0) for i in range(4)}
    fit = fit_k(runs, "pinocchio")
    assert abs(fit.k[0] - 0.8) < 5 * fit.jackknife_error[0] + 0.05
    strong = fit_k(runs, "pinocchio", ridge=1e12)
    assert strong.k == pytest.approx((1.0, 1.0), abs=1e-3)  # pulled onto the analytic prior


def test_gains_file_is_a_config_the_runner_accepts(tmp_path, robot):
    from sim.scenario import RunParameters

    fit = fit_k({"a": _synthetic(0.9, 1.1, 0), "b": _synthetic(0.9, 1.1, 1)}, "pinocchio")
    path = write_gains(fit, tmp_path / "k.toml")
    params = apply_overrides(RunParameters.defaults(robot, "admittance"), load_config(path))
    assert params.controller.stabilizer.estimator.k1 == pytest.approx(0.9)
    assert params.controller.stabilizer.estimator.k2 == pytest.approx(1.1)


def test_compare_finds_a_known_lag():
    time = np.arange(0, 2.0, 0.001)
    base = np.sin(2 * np.pi * 3 * time)
    delayed = np.sin(2 * np.pi * 3 * (time - 0.01))
    stats = compare(np.column_stack([delayed, delayed]), np.column_stack([base, base]), time)
    assert stats.lag == pytest.approx(0.01, abs=1e-3)
    assert stats.bias == pytest.approx(0.0, abs=1e-3)
