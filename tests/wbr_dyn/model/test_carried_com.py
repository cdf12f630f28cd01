"""The carried CoM's closed form against Pinocchio's CoM and finite differences."""

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn.model.carried_com import CarriedCom


def _pinocchio_carried_com(robot, q):
    """(x, z) in {O}: Pinocchio's whole-robot CoM with the wheels' subtrees taken out."""
    model, data = robot.model, robot.model.createData()
    com = pin.centerOfMass(model, data, q)  # also places every joint
    total = pin.computeTotalMass(model)
    moment = total * com
    mass = total
    for leg in robot.legs.values():
        inertia = model.inertias[leg.wheel_joint_id]
        moment -= inertia.mass * data.oMi[leg.wheel_joint_id].act(inertia.lever)
        mass -= inertia.mass
    pin.updateFramePlacements(model, data)
    body = data.oMf[robot.body_frame_id]
    hips = np.mean(
        [body.actInv(data.oMf[leg.hip_frame_id].translation) for leg in robot.legs.values()],
        axis=0,
    )
    local = body.actInv(moment / mass) - hips
    return local[[0, 2]]


def _random_configuration(robot, rng):
    q = pin.neutral(robot.model)
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    quaternion = rng.normal(size=4)
    q[3:7] = quaternion / np.linalg.norm(quaternion)
    low, high = robot.knee_range()
    angles = []
    for side in ("left", "right"):
        q1, q2 = rng.uniform(-1.2, 1.2), rng.uniform(low, high)
        robot.set_leg_configuration(q, side, q1, q2)
        angles += [q1, q2]
    return q, tuple(angles)


def test_carried_com_matches_pinocchio_at_fresh_configurations(robot_layout):
    """Configurations the fit never saw, the body anywhere and turned any way, within
    1e-12 m; the fit's own residual on the configurations it sampled is as small (a
    planar chain's CoM is exactly linear in the Jacobians' entries)."""
    carried = CarriedCom(robot_layout)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, angles = _random_configuration(robot_layout, rng)
        x, z, _, _ = carried.at(*angles, *(0.0,) * 4)
        np.testing.assert_allclose((x, z), _pinocchio_carried_com(robot_layout, q), atol=1e-12)
    assert 0.0 <= carried.residual < 1e-12


def test_carried_com_rate_matches_finite_differences(robot_layout):
    carried = CarriedCom(robot_layout)
    rng = np.random.default_rng(3)
    _, angles = _random_configuration(robot_layout, rng)
    rates = tuple(rng.uniform(-2.0, 2.0, 4))
    step = 1e-6
    ahead = carried.at(*(a + step * r for a, r in zip(angles, rates, strict=True)), *rates)
    behind = carried.at(*(a - step * r for a, r in zip(angles, rates, strict=True)), *rates)
    _, _, rate_x, rate_z = carried.at(*angles, *rates)
    assert rate_x == pytest.approx((ahead[0] - behind[0]) / (2 * step), abs=1e-8)
    assert rate_z == pytest.approx((ahead[1] - behind[1]) / (2 * step), abs=1e-8)


def test_upkie_carried_com_is_the_pendulum_height_from_the_axle(upkie):
    """Upkie's body frame is 16 cm above its hips, the planar leg's origin: measured
    from {O} at the hips, the balanced stance's carried CoM is the pendulum's height
    (Pinocchio, world frame) from the planar model's axle."""
    from wbr_dyn.model.static_stance import balanced_stance
    from wbr_dyn.model.wheeled_inverted_pendulum import pendulum_parameters

    length = upkie.nominal_leg_length()
    stance = balanced_stance(upkie, length)
    angles = (
        *upkie.leg_configuration(stance.q, "left"),
        *upkie.leg_configuration(stance.q, "right"),
    )
    x, z, _, _ = CarriedCom(upkie).at(*angles, *(0.0,) * 4)
    a11, _, a21, _ = upkie.planar_leg.jacobian(angles[0], angles[1])
    axle = np.array([a21, -a11])
    assert np.hypot(x - axle[0], z - axle[1]) == pytest.approx(
        pendulum_parameters(upkie, length).com_height, abs=1e-9
    )


def test_the_unrolled_form_from_the_jacobians_matches_pinocchio_and_finite_differences(
    robot_layout,
):
    """from_jacobians (the balance's per-step form) at fresh configurations, each leg
    apart: the CoM against Pinocchio's, its rate against central differences of it."""
    carried = CarriedCom(robot_layout)
    leg = robot_layout.planar_leg
    rng = np.random.default_rng(11)
    step = 1e-6
    for _ in range(10):
        q, (q1l, q2l, q1r, q2r) = _random_configuration(robot_layout, rng)
        rates = rng.uniform(-2.0, 2.0, 4)
        x, z, rate_x, rate_z = carried.from_jacobians(
            leg.jacobian(q1l, q2l), leg.jacobian(q1r, q2r), *rates
        )
        np.testing.assert_allclose((x, z), _pinocchio_carried_com(robot_layout, q), atol=1e-12)
        moved = []
        for sign in (1.0, -1.0):
            ahead = q.copy()
            for side, (q1, q2), (d1, d2) in (
                ("left", (q1l, q2l), rates[:2]),
                ("right", (q1r, q2r), rates[2:]),
            ):
                robot_layout.set_leg_configuration(
                    ahead, side, q1 + sign * step * d1, q2 + sign * step * d2
                )
            moved.append(_pinocchio_carried_com(robot_layout, ahead))
        expected = (moved[0] - moved[1]) / (2 * step)
        np.testing.assert_allclose((rate_x, rate_z), expected, atol=1e-7)
