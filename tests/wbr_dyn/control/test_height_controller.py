"""Eqs. (16)-(17): the force along the leg, mapped through J^T."""

import math

import numpy as np
import pytest

from wbr_dyn import ParameterError, PlanarLeg
from wbr_dyn.control.height_controller import HeightController, HeightControllerParameters

LEG = PlanarLeg(0.14)
G = 9.81


def controller(**kwargs):
    defaults = {"feedforward_mass": 7.0, "gravity_compensation_mass": 7.5}
    return HeightController(LEG, HeightControllerParameters(**{**defaults, **kwargs}))


@pytest.mark.parametrize("seed", range(20))
def test_force_along_the_leg_loads_the_knee_alone(seed):
    rng = np.random.default_rng(seed)
    q1, q2 = rng.uniform(-1.5, 1.5), rng.uniform(0.3, 2.7)
    dq1, dq2 = rng.uniform(-3, 3, 2)
    target = rng.uniform(0.08, 0.27)
    ctrl = controller(knee_effort_limit=1e6)
    tau_hip, tau_knee = ctrl.step(q1, q2, dq1, dq2, target, 0.1, -0.5)
    assert tau_hip == pytest.approx(0.0, abs=1e-12)
    # Hand-derived: the knee torque of a force F along OC is F d|OC|/dq2 = -F L sin(q2/2).
    assert tau_knee == pytest.approx(
        -ctrl.leg_force * LEG.thigh_length * math.sin(q2 / 2), rel=1e-12
    )


def test_pd_and_feedforward_terms_of_eq_16():
    ctrl = controller(stiffness=2000.0, damping=100.0)
    q1, q2 = LEG.inverse_kinematics(0.2, 0.0)
    dq2 = 0.3
    rate = LEG.leg_length_rate(q2, dq2)
    ctrl.step(q1, q2, -dq2 / 2, dq2, 0.21, 0.05, 2.0)
    expected = 7.0 * 2.0 + 2000.0 * (0.21 - 0.2) + 100.0 * (0.05 - rate) + 7.5 * G
    assert ctrl.leg_force == pytest.approx(expected, rel=1e-12)


def test_torque_pushes_the_wheel_away_from_the_hip():
    """A positive leg force makes J^T f with f along OC: the leg extends under it."""
    q1, q2 = LEG.inverse_kinematics(0.2, 0.0)
    ctrl = controller()
    tau = ctrl.step(q1, q2, 0.0, 0.0, 0.2)
    # Virtual work: a small extension of the leg does positive work against f.
    q1e, q2e = LEG.inverse_kinematics(0.2 + 1e-6, 0.0)
    work = tau[0] * (q1e - q1) + tau[1] * (q2e - q2)
    assert work == pytest.approx(ctrl.leg_force * 1e-6, rel=1e-4)
    assert ctrl.leg_force == pytest.approx(7.5 * G)


def test_torques_are_saturated():
    ctrl = controller(knee_effort_limit=20.0)
    q1, q2 = LEG.inverse_kinematics(0.2, 0.0)
    assert ctrl.step(q1, q2, 0.0, 0.0, 0.27)[1] in (-20.0, 20.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_input_holds_the_last_torques(bad):
    ctrl = controller()
    q1, q2 = LEG.inverse_kinematics(0.2, 0.0)
    good = ctrl.step(q1, q2, 0.0, 0.0, 0.2)
    assert ctrl.step(q1, bad, 0.0, 0.0, 0.2) == good
    assert ctrl.step(bad, q2, 0.0, 0.0, 0.2) == good
    assert ctrl.step(q1, q2, 0.0, bad, 0.2) == good


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"stiffness": 0.0}, "stiffness kp must be > 0, got 0.0"),
        ({"damping": -1.0}, "damping kd must be >= 0, got -1.0"),
        ({"gravity_compensation_mass": math.nan}, "gravity_compensation_mass must be a finite"),
    ],
)
def test_bad_parameters_are_rejected(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        controller(**kwargs)


def test_a_first_non_finite_input_gives_no_torque_and_no_force():
    ctrl = controller()
    assert ctrl.step(math.nan, 1.0, 0.0, 0.0, 0.2) == (0.0, 0.0)
    assert ctrl.leg_force == 0.0


@pytest.mark.parametrize("q1", [-0.9, -0.3, 0.4])
def test_the_damping_reads_the_legs_length_rate_whatever_its_angle(q1):
    """Damping alone (kp tiny, no feedforward, no weight): the force along the leg is
    -kd times d|OC|/dt, the planar leg's length rate at the knee's rate, however the
    leg leans (the hip's rate turns it without changing its length)."""
    params = HeightControllerParameters(
        feedforward_mass=0.0, gravity_compensation_mass=0.0, stiffness=1e-9, damping=50.0
    )
    ctrl = HeightController(LEG, params)
    q2, dq1, dq2 = 1.4, 0.7, -0.9
    length = LEG.leg_length(q2)
    ctrl.step(q1, q2, dq1, dq2, length)
    assert ctrl.leg_force == pytest.approx(-50.0 * LEG.leg_length_rate(q2, dq2), rel=1e-9)


@pytest.mark.parametrize("q2", [math.pi, math.pi - 1e-9])
def test_a_folded_leg_of_equal_links_pushes_nothing_and_reads_no_rate(q2):
    """Folded (q2 = pi, equal links) the wheel sits on the hip: |OC| = 0 (to rounding, whose
    noise would otherwise give the push a direction and saturate the knee), no direction
    to push along, so no torque; the force is the PD on L = 0 at rest plus the weight, by
    hand kp L_d + kd Ld_d + m_g g, whatever the knee's rate."""
    ctrl = controller()
    params = ctrl.parameters
    torques = ctrl.step(0.3, q2, 0.2, 1.5, 0.2, 0.1)
    assert LEG.leg_length(q2) < 1e-9
    assert torques == pytest.approx((0.0, 0.0), abs=1e-12)
    expected = params.stiffness * 0.2 + params.damping * 0.1 + 7.5 * G
    assert ctrl.leg_force == pytest.approx(expected, rel=1e-9)
