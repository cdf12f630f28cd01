"""The planar leg model against hand-derived cases and finite differences."""

import math

import numpy as np
import pytest

from wbr_dyn import ParameterError, PlanarLeg, SingularLegError

L = 0.14
LEG = PlanarLeg(L)
# Equal links (DIABLO's) and unequal ones (Upkie's thigh and shank): every
# geometric test runs on both.
LEGS = [PlanarLeg(L), PlanarLeg(0.168, 0.175), PlanarLeg(0.2, 0.12, knee_sign=-1)]
RNG_SEED = 12


def random_states(count: int, seed: int = RNG_SEED) -> np.ndarray:
    """Rows (q1, q2, dq1, dq2, ddq1, ddq2) with q2 away from 0 and pi."""
    rng = np.random.default_rng(seed)
    q1 = rng.uniform(-2.0, 2.0, count)
    q2 = rng.uniform(0.2, 2.9, count) * rng.choice([-1.0, 1.0], count)
    rates = rng.uniform(-15.0, 15.0, (count, 2))
    accelerations = rng.uniform(-200.0, 200.0, (count, 2))
    return np.column_stack([q1, q2, rates, accelerations])


def test_hand_derived_right_angle_knee():
    # q1 = 0, q2 = pi/2: first link straight down, second link forward.
    x, z = LEG.wheel_position(0.0, math.pi / 2)
    assert x == pytest.approx(L, abs=1e-15)
    assert z == pytest.approx(-L, abs=1e-15)
    np.testing.assert_allclose(
        LEG.jacobian_matrix(0.0, math.pi / 2), [[L, 0.0], [L, L]], atol=1e-15
    )
    assert LEG.leg_length(math.pi / 2) == pytest.approx(math.sqrt(2) * L, rel=1e-15)
    assert LEG.leg_angle(0.0, math.pi / 2) == pytest.approx(math.pi / 4)


def test_positive_angle_turns_from_minus_z_towards_plus_x():
    # The paper's convention: counter-clockwise with x right and z up.
    x, z = LEG.wheel_position(0.1, 0.0)
    assert x > 0.0 and z < 0.0


@pytest.mark.parametrize("state", random_states(50))
@pytest.mark.parametrize("leg", LEGS)
def test_jacobian_matches_finite_differences(state, leg):
    q1, q2 = state[:2]
    h = 1e-6
    columns = []
    for dq in ((h, 0.0), (0.0, h)):
        plus = leg.wheel_position(q1 + dq[0], q2 + dq[1])
        minus = leg.wheel_position(q1 - dq[0], q2 - dq[1])
        columns.append((np.array(plus) - np.array(minus)) / (2 * h))
    np.testing.assert_allclose(leg.jacobian_matrix(q1, q2), np.column_stack(columns), atol=1e-9)


@pytest.mark.parametrize("state", random_states(20))
@pytest.mark.parametrize("leg", LEGS)
def test_jacobian_first_column_is_the_wheel_position_turned(state, leg):
    q1, q2 = state[:2]
    x, z = leg.wheel_position(q1, q2)
    j11, _, j21, _ = leg.jacobian(q1, q2)
    assert (j11, j21) == pytest.approx((-z, x), abs=1e-15)


@pytest.mark.parametrize("state", random_states(50))
@pytest.mark.parametrize("leg", LEGS)
def test_jacobian_derivative_and_acceleration_match_finite_differences(state, leg):
    q1, q2, dq1, dq2, ddq1, ddq2 = state
    h = 1e-5

    def at(t):
        return (
            q1 + dq1 * t + 0.5 * ddq1 * t * t,
            q2 + dq2 * t + 0.5 * ddq2 * t * t,
        )

    # dJ/dt at t = 0 depends on qd alone: the ddq term of q(t) cancels.
    jdot_fd = (leg.jacobian_matrix(*at(h)) - leg.jacobian_matrix(*at(-h))) / (2 * h)
    np.testing.assert_allclose(
        np.reshape(leg.jacobian_derivative(q1, q2, dq1, dq2), (2, 2)), jdot_fd, atol=1e-6
    )
    p_plus, p_0, p_minus = (np.array(leg.wheel_position(*at(t))) for t in (h, 0.0, -h))
    np.testing.assert_allclose(
        leg.wheel_acceleration(q1, q2, dq1, dq2, ddq1, ddq2),
        (p_plus - 2 * p_0 + p_minus) / h**2,
        atol=1e-3,
    )
    np.testing.assert_allclose(
        leg.wheel_velocity(q1, q2, dq1, dq2), (p_plus - p_minus) / (2 * h), atol=1e-6
    )


@pytest.mark.parametrize("state", random_states(50))
@pytest.mark.parametrize("leg", LEGS)
def test_leg_length_and_angle_from_position(state, leg):
    q1, q2, dq1, dq2 = state[:4]
    x, z = leg.wheel_position(q1, q2)
    assert leg.leg_length(q2) == pytest.approx(math.hypot(x, z), abs=1e-14)
    angle = math.atan2(x, -z)
    assert math.remainder(leg.leg_angle(q1, q2) - angle, 2 * math.pi) == pytest.approx(0, abs=1e-12)
    h = 1e-6
    length_fd = (leg.leg_length(q2 + h * dq2) - leg.leg_length(q2 - h * dq2)) / (2 * h)
    assert leg.leg_length_rate(q2, dq2) == pytest.approx(length_fd, abs=1e-7)
    angle_fd = (
        leg.leg_angle(q1 + h * dq1, q2 + h * dq2) - leg.leg_angle(q1 - h * dq1, q2 - h * dq2)
    ) / (2 * h)
    assert leg.leg_angle_rate(q2, dq1, dq2) == pytest.approx(angle_fd, abs=1e-7)


@pytest.mark.parametrize("knee_sign", [1, -1])
@pytest.mark.parametrize("leg", LEGS)
def test_inverse_kinematics_round_trip_on_both_branches(knee_sign, leg):
    rng = np.random.default_rng(3)
    for _ in range(200):
        q1 = rng.uniform(-2.0, 2.0)
        q2 = knee_sign * rng.uniform(0.05, 3.1)
        length, angle = leg.leg_length(q2), leg.leg_angle(q1, q2)
        q1_ik, q2_ik = leg.inverse_kinematics(length, angle, knee_sign)
        assert q1_ik == pytest.approx(q1, abs=1e-9)
        assert q2_ik == pytest.approx(q2, abs=1e-9)
        # And the IK pose really puts the wheel where asked.
        x, z = leg.wheel_position(q1_ik, q2_ik)
        assert x == pytest.approx(length * math.sin(angle), abs=1e-12)
        assert z == pytest.approx(-length * math.cos(angle), abs=1e-12)


def test_unequal_links_by_hand():
    """L1 = 0.2, L2 = 0.1: straight down the leg is 0.3 m long; at a right-angle knee
    the wheel is at (0.1, -0.2), 0.2236 m from the hip."""
    leg = PlanarLeg(0.2, 0.1)
    assert leg.wheel_position(0.0, 0.0) == pytest.approx((0.0, -0.3), abs=1e-15)
    assert leg.wheel_position(0.0, math.pi / 2) == pytest.approx((0.1, -0.2), abs=1e-15)
    assert leg.leg_length(math.pi / 2) == pytest.approx(math.hypot(0.1, 0.2), rel=1e-15)
    assert leg.leg_angle(0.0, math.pi / 2) == pytest.approx(math.atan2(0.1, 0.2), rel=1e-15)
    np.testing.assert_allclose(
        leg.jacobian_matrix(0.0, math.pi / 2), [[0.2, 0.0], [0.1, 0.1]], atol=1e-15
    )
    with pytest.raises(ParameterError, match=r"allowed \(0.1, 0.3\] m"):
        leg.inverse_kinematics(0.05, 0.0)


@pytest.mark.parametrize("length", [0.0, -0.1, 2 * L + 1e-9, math.nan, math.inf])
def test_inverse_kinematics_rejects_unreachable_lengths(length):
    with pytest.raises(ParameterError, match="leg_length"):
        LEG.inverse_kinematics(length, 0.0)


def test_inverse_kinematics_rejects_bad_branch():
    with pytest.raises(ParameterError, match="knee_sign"):
        LEG.inverse_kinematics(0.2, 0.0, knee_sign=0)


@pytest.mark.parametrize("state", random_states(30))
@pytest.mark.parametrize("leg", LEGS)
def test_singularity_measure_is_normalised_determinant(state, leg):
    q1, q2 = state[:2]
    assert leg.singularity_measure(q2) == pytest.approx(
        abs(np.linalg.det(leg.jacobian_matrix(q1, q2))) / (leg.thigh_length * leg.shank_length),
        abs=1e-12,
    )


@pytest.mark.parametrize("q2", [0.0, math.pi, -math.pi, 1e-4, math.pi - 1e-4])
def test_singularity_measure_vanishes_at_straight_and_folded_leg(q2):
    assert LEG.singularity_measure(q2) < 1e-3
    with pytest.raises(SingularLegError, match="near singular"):
        LEG.solve_jacobian_transpose(0.3, q2, 1.0, 1.0)


def test_solve_refuses_nan_angle():
    with pytest.raises(SingularLegError, match="near singular at q2 = nan rad"):
        LEG.solve_jacobian_transpose(0.0, math.nan, 1.0, 1.0)


@pytest.mark.parametrize("state", random_states(50))
@pytest.mark.parametrize("leg", LEGS)
def test_jacobian_transpose_solve_recovers_force(state, leg):
    q1, q2 = state[:2]
    force = np.random.default_rng(int(abs(q1) * 1e6)).uniform(-300.0, 300.0, 2)
    tau = leg.jacobian_matrix(q1, q2).T @ force
    np.testing.assert_allclose(leg.solve_jacobian_transpose(q1, q2, *tau), force, atol=1e-9)


@pytest.mark.parametrize("length", [0.0, -0.14, math.nan, math.inf])
def test_bad_thigh_length_is_rejected(length):
    with pytest.raises(ParameterError, match="thigh_length"):
        PlanarLeg(length)


def test_a_shank_of_zero_length_means_equal_links_and_any_other_is_kept():
    assert PlanarLeg(0.2).shank_length == 0.2
    assert PlanarLeg(0.2, 1.0).shank_length == 1.0
    assert PlanarLeg(0.2, 0.3).shank_length == 0.3


@pytest.mark.parametrize(
    ("name", "arguments"), [("leg_length", (math.nan, 0.1)), ("leg_angle", (0.2, math.inf))]
)
def test_a_non_finite_leg_length_or_angle_is_refused_by_its_name(name, arguments):
    with pytest.raises(ParameterError, match=rf"^{name} must be a finite number, got (nan|inf)$"):
        LEG.inverse_kinematics(*arguments)


def test_the_straight_leg_at_exactly_its_reach_is_found_where_rounding_passes_one():
    """Unequal links (0.14, 0.16) m at |OC| = L1 + L2: straight, q2 = 0 and q1 the leg's
    angle, though the law of cosines rounds cos q2 to 1 + 2e-16 there."""
    leg = PlanarLeg(0.14, 0.16)
    cosine = (leg.reach**2 - 0.14**2 - 0.16**2) / (2.0 * 0.14 * 0.16)
    assert cosine > 1.0  # the rounding the clip answers
    assert leg.inverse_kinematics(leg.reach, 0.1) == (pytest.approx(0.1, abs=1e-12), 0.0)


def test_just_past_the_fold_the_knee_is_folded_where_rounding_passes_minus_one():
    """Links (0.2, 0.3) m one float past the shortest |OC| = |L1 - L2|: the knee folded,
    q2 = pi (the shank back along the thigh), though cos q2 rounds to -1 - 2e-16."""
    leg = PlanarLeg(0.2, 0.3)
    length = math.nextafter(abs(0.2 - 0.3), 1.0)
    cosine = (length**2 - 0.2**2 - 0.3**2) / (2.0 * 0.2 * 0.3)
    assert cosine < -1.0  # the rounding the clip answers
    assert leg.inverse_kinematics(length, 0.1)[1] == math.pi


def test_the_folded_leg_of_equal_links_has_no_length_and_no_rate():
    """q2 = pi with equal links: the wheel on the hip, |OC| = 0, and the rate 0 whatever
    the knee's speed (the rate's formula divides by |OC|)."""
    assert LEG.leg_length_and_rate(math.pi, 2.0) == (0.0, 0.0)
