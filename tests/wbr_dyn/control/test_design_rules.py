"""The design rules against the gains DIABLO ran with before they were rules.

Those gains were chosen by hand on DIABLO (and every result before the rules
came from them); the rules' constants were set so that DIABLO keeps them, and
the module doc quotes them. On another robot the rules scale the same
character: checked by hand on Upkie's masses.
"""

import math

import pytest

from wbr_dyn import default_urdf_path, load_robot_model
from wbr_dyn.control import design_rules

# DIABLO's hand-chosen values, with the rule that now gives each.
HAND_CHOSEN = {
    "height kp [N/m]": (3000.0, lambda r: design_rules.height_gains(r)[0]),
    "height kd [N s/m]": (200.0, lambda r: design_rules.height_gains(r)[1]),
    "admittance K [N/m]": (2000.0, lambda r: design_rules.admittance_gains(r)[0]),
    "admittance B [N s/m]": (180.0, lambda r: design_rules.admittance_gains(r)[1]),
    "admittance M [kg]": (8.0, lambda r: design_rules.admittance_gains(r)[2]),
    "contact off [N]": (25.0, lambda r: design_rules.contact_thresholds(r)[0]),
    "contact on [N]": (50.0, lambda r: design_rules.contact_thresholds(r)[1]),
    "integral clamp [N]": (
        121.0,
        lambda r: design_rules.INTEGRAL_FORCE_SHARE * design_rules.carried_weight(r),
    ),
    "LQR force [N]": (
        100.0,
        lambda r: design_rules.LQR_FORCE_SHARE * design_rules.carried_weight(r),
    ),
    "LQR tyre [N/m]": (60000.0, design_rules.tyre_stiffness),
    "brake [N m s/rad]": (0.3, design_rules.brake_damping),
}


@pytest.mark.parametrize("name", HAND_CHOSEN)
def test_the_rules_give_diablo_its_hand_chosen_gains_within_1_5_percent(robot, name):
    value, rule = HAND_CHOSEN[name]
    assert rule(robot) == pytest.approx(value, rel=0.015)


def test_upkie_height_gains_by_hand(upkie):
    """kp = m (2 pi f)^2, kd = 2 zeta m 2 pi f, m half of what is not wheels (validate's
    masses: total minus two wheels)."""
    params = upkie.parameters
    mass = 0.5 * (params.total_mass - 2.0 * params.wheel_mass)
    omega = 2.0 * math.pi * design_rules.VERTICAL_FREQUENCY
    kp, kd = design_rules.height_gains(upkie)
    assert kp == pytest.approx(mass * omega**2, rel=1e-12)
    assert kd == pytest.approx(2.0 * design_rules.VERTICAL_DAMPING_RATIO * mass * omega, rel=1e-12)


def test_the_wheels_torque_is_both_motors_continuous_else_their_effort(robot, upkie, tmp_path):
    """DIABLO: 2 x 10 N m (its description's continuous torque, below the 20 N m effort);
    Upkie, no description: 2 x its URDF effort; a description with none gives DIABLO
    2 x 20 N m."""
    from wbr_dyn.control.design_rules import wheel_torque

    assert wheel_torque(robot) == 20.0
    assert wheel_torque(upkie) == 2.0 * upkie.parameters.wheel_effort_limit
    text = default_urdf_path().with_suffix(".toml").read_text()
    bare = tmp_path / "bare.toml"
    bare.write_text(text.replace("wheel_continuous_torque = 10.0 #", "#"))
    assert wheel_torque(load_robot_model(default_urdf_path(), bare)) == 40.0


def test_the_push_grows_at_half_the_weight_times_the_wheel_radius_a_second(robot):
    """W r / 2 a second: 208.8 N x 0.0935 m / 2 = 9.76 N m/s for DIABLO, by hand."""
    from wbr_dyn.control.design_rules import push_rate

    weight = robot.parameters.weight
    assert push_rate(robot) == pytest.approx(0.5 * weight * 0.0935, rel=1e-9)
    assert push_rate(robot) == pytest.approx(9.76, abs=0.01)


def test_a_wheel_motors_continuous_torque_under_1_n_m_is_kept(robot):
    """A description's 0.6 N m continuous wheel torque gives 2 x 0.6 N m: only 0 means none."""
    import dataclasses

    from wbr_dyn.control.design_rules import wheel_torque

    small = dataclasses.replace(
        robot, description=dataclasses.replace(robot.description, wheel_continuous_torque=0.6)
    )
    assert wheel_torque(small) == pytest.approx(1.2)
