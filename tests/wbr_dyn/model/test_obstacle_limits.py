"""The obstacle limits' formulas against hand-derived cases, and a robot's figures."""

import math

import pytest
from scipy.integrate import solve_ivp

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.actuators import ActuatorParameters
from wbr_dyn.model.obstacle_limits import (
    ObstacleLimits,
    climb_torque,
    contact_angle,
    friction_angle,
    impact_stop_speed,
    lean_for_torque,
    momentum_rise,
    obstacle_limits,
    pothole_edge_height,
    pothole_reaches_bottom,
    torque_angle,
)


def _limits(**fields):
    """A 100 N robot on 0.1 m wheels, M g l = 20 N m (M = 10 kg at l = 0.2 m, a point
    mass: I_a = M l^2 = 0.4 kg m^2): the hand cases' numbers."""
    values = {
        "wheel_radius": 0.1,
        "weight": 100.0,
        "mass": 10.0,
        "wheel_inertia": 0.0,
        "gravity": 10.0,
        "friction": 0.75,
        "wheel_torque": 100.0,
        "gravity_torque": 20.0,
        "max_lean": 1.5,
        "com_height": 0.2,
        "axle_inertia": 0.4,
    }
    values.update(fields)
    return ObstacleLimits(**values)


def test_friction_limit_is_where_the_weight_leaves_the_cone():
    # mu = 0.75: cos(atan 0.75) = 0.8, so h = r (1 - 0.8) = 0.02 m
    limits = _limits()
    assert limits.curbs()["friction"] == pytest.approx(0.02)
    assert limits.binding() == "friction"
    assert limits.curb() == pytest.approx(0.02)
    # mu = 1: h = r (1 - 1 / sqrt 2)
    assert _limits(friction=1.0).curb() == pytest.approx(0.1 * (1.0 - 2.0**-0.5))


def test_torque_on_a_curb_is_the_weights_moment_about_the_axle():
    # h = 0.02 m on r = 0.1 m: sqrt(2 r h - h^2) = 0.06 m, 100 N x 0.06 m = 6 N m
    assert _limits().curb_torque(0.02) == pytest.approx(6.0)
    assert climb_torque(100.0, 0.1, contact_angle(0.02, 0.1)) == pytest.approx(6.0)
    limits = _limits(friction=10.0, wheel_torque=6.0)
    assert limits.binding() == "torque"
    assert limits.curb() == pytest.approx(0.02)  # sin phi = 0.6, cos phi = 0.8


def test_lean_limit_is_the_torque_the_carried_mass_holds():
    # M g l sin(theta) = 20 x 0.3 = 6 N m: the 2 cm curb of the torque case
    limits = _limits(friction=10.0, max_lean=math.asin(0.3))
    assert limits.binding() == "lean"
    assert limits.curb() == pytest.approx(0.02)
    assert limits.curb_lean(0.02) == pytest.approx(math.asin(0.3))


def test_no_curb_at_or_above_the_axle():
    # friction 100 and motors that hold W r: the limit closes on the axle, never reaches it
    limits = _limits(friction=100.0, wheel_torque=10.0)
    assert limits.curbs()["torque"] == pytest.approx(0.1)
    assert limits.curb() == pytest.approx(0.1 * (1.0 - 1.0 / math.sqrt(1.0 + 100.0**2)))
    assert limits.curb() < 0.1
    with pytest.raises(ParameterError, match="above the axle"):
        contact_angle(0.11, 0.1)


def test_ramp_limits():
    assert math.degrees(_limits().ramp()) == pytest.approx(math.degrees(math.atan(0.75)))
    # 100 N x 0.1 m x sin(alpha) <= 5 N m: 30 deg
    assert math.degrees(_limits(friction=10.0, wheel_torque=5.0).ramp()) == pytest.approx(30.0)


def test_momentum_adds_the_kinetic_energy_over_the_weight():
    # 10 kg at 1 m/s, g = 10: 5 J / 100 N = 5 cm; spinning wheels of 0.01 kg m^2 on
    # 0.1 m at 10 rad/s add 0.5 J
    assert momentum_rise(10.0, 0.0, 0.1, 1.0, 10.0) == pytest.approx(0.05)
    assert momentum_rise(10.0, 0.01, 0.1, 1.0, 10.0) == pytest.approx(0.055)
    limits = _limits(wheel_inertia=0.01)
    assert limits.momentum_curb(1.0) == pytest.approx(0.02 + 0.055)
    assert limits.momentum_curb(10.0) == pytest.approx(0.1)  # at most the wheel's radius


def test_impact_stop_speed_by_hand():
    # tau = 10 N m of M g l = 20: theta_m = pi / 6, E_m = 10 pi / 6 - 20 (1 - sqrt(3) / 2);
    # v_stop = sqrt(2 x 0.4 x E_m) / (M l = 2 kg m)
    work = 10.0 * math.pi / 6.0 - 20.0 * (1.0 - math.sqrt(3.0) / 2.0)
    assert impact_stop_speed(20.0, 10.0, 0.2, 0.4, 10.0) == pytest.approx(
        math.sqrt(0.8 * work) / 2.0, rel=1e-12
    )
    assert _limits(wheel_torque=10.0).impact_stop_speed() == pytest.approx(
        math.sqrt(0.8 * work) / 2.0, rel=1e-12
    )
    # motors that outgrow gravity hold it to horizontal: E_m = 30 pi / 2 - 20
    assert impact_stop_speed(20.0, 10.0, 0.2, 0.4, 30.0) == pytest.approx(
        math.sqrt(0.8 * (15.0 * math.pi - 20.0)) / 2.0, rel=1e-12
    )
    assert impact_stop_speed(20.0, 10.0, 0.2, 0.4, 0.0) == 0.0  # no motors: any impact throws it


@pytest.mark.parametrize(("share", "stops"), [(0.98, True), (1.02, False)])
def test_impact_stop_speed_against_the_pendulums_motion_by_scipy(share, stops):
    """I_a theta'' = M g l sin(theta) - tau from theta = 0 at omega_0 = M v l / I_a
    (I_p = 0.1 kg m^2 about the CoM): just under v_stop the pitch turns back before
    theta_m, just over it passes theta_m and falls past the horizontal."""
    mgl, g, arm, torque = 20.0, 10.0, 0.2, 10.0
    inertia = 0.1 + (mgl / (g * arm)) * arm**2  # I_p + M arm^2
    speed = share * impact_stop_speed(mgl, g, arm, inertia, torque)
    held = math.asin(torque / mgl)

    def turned_back(_t, y):
        return y[1]

    turned_back.terminal = True
    solution = solve_ivp(
        lambda _t, y: [y[1], (mgl * math.sin(y[0]) - torque) / inertia],
        (0.0, 5.0),
        [0.0, (mgl / g) * speed / inertia],
        events=turned_back,
        rtol=1e-10,
        atol=1e-12,
    )
    peak = solution.y[0].max()
    if stops:  # the pitch rate reached zero short of theta_m
        assert solution.status == 1 and peak < held
    else:  # past theta_m gravity wins: over the horizontal
        assert peak > 0.5 * math.pi


def test_pothole_far_edge():
    # w = 0.12 m spans a 5 cm hole on r = 0.1 m: sunk 0.1 - sqrt(0.01 - 0.0036) = 0.02 m
    assert pothole_edge_height(0.05, 0.12, 0.1) == pytest.approx(0.02)
    assert not pothole_reaches_bottom(0.05, 0.12, 0.1)  # chord 2 sqrt(0.0075) = 0.173 m
    # a 1 cm hole: the chord is 2 sqrt(0.0019) = 0.087 m, the wheel reaches its bottom
    assert pothole_reaches_bottom(0.01, 0.12, 0.1)
    assert pothole_edge_height(0.01, 0.12, 0.1) == pytest.approx(0.01)
    assert pothole_edge_height(0.05, 0.3, 0.1) == pytest.approx(0.05)  # wider than the wheel
    assert _limits().pothole_climbable(0.05, 0.12)  # 2 cm, at the friction limit
    assert not _limits().pothole_climbable(0.05, 0.14)


def test_diablo_friction_limit_is_2_74_cm(robot):
    limits = obstacle_limits(robot, ActuatorParameters.of(robot), friction=1.0, max_lean=0.5)
    assert limits.curb() == pytest.approx(0.0935 * (1.0 - 2.0**-0.5))
    assert 100.0 * limits.curb() == pytest.approx(2.74, abs=0.005)
    assert limits.binding() == "friction"
    assert limits.wheel_torque == pytest.approx(20.0)  # two 10 N m continuous motors
    assert limits.weight == pytest.approx(robot.parameters.total_mass * 9.81)
    # the torque at the limit: W sqrt(2 r h - h^2), within the motors' 20 N m
    height = limits.curb()
    torque = limits.weight * math.sqrt(2.0 * 0.0935 * height - height**2)
    assert limits.curb_torque(height) == pytest.approx(torque)
    assert 13.0 < torque < 20.0


def test_upkie_friction_limit(upkie):
    limits = obstacle_limits(upkie, ActuatorParameters.of(upkie), friction=1.0, max_lean=0.5)
    radius = upkie.parameters.wheel_radius
    assert limits.curb() == pytest.approx(radius * (1.0 - 2.0**-0.5))
    assert limits.binding() == "friction"


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: contact_angle(0.01, 0.0), "wheel_radius"),
        (lambda: contact_angle(-0.01, 0.1), "curb_height"),
        (lambda: friction_angle(0.0), "friction"),
        (lambda: torque_angle(0.0, 0.1, 1.0), "weight"),
        (lambda: torque_angle(100.0, 0.1, -1.0), "torque"),
        (lambda: impact_stop_speed(0.0, 10.0, 0.2, 0.4, 10.0), "gravity_torque"),
        (lambda: impact_stop_speed(20.0, 10.0, 0.0, 0.4, 10.0), "com_height"),
        (lambda: impact_stop_speed(20.0, 10.0, 0.2, 0.0, 10.0), "axle_inertia"),
        (lambda: impact_stop_speed(20.0, 10.0, 0.2, 0.4, -1.0), "torque"),
        (lambda: pothole_edge_height(0.0, 0.1, 0.1), "depth"),
        (lambda: pothole_edge_height(0.01, 0.0, 0.1), "width"),
        (lambda: pothole_edge_height(0.01, 0.1, 0.0), "wheel_radius"),
        (lambda: _limits(wheel_radius=0.0), "wheel_radius"),
        (lambda: _limits(wheel_inertia=-1.0), "wheel_inertia"),
        (lambda: _limits(wheel_torque=-1.0), "wheel_torque"),
    ],
)
def test_a_bad_input_is_refused_by_its_name(call, name):
    with pytest.raises(ParameterError, match=rf"^{name} must be"):
        call()


@pytest.mark.parametrize("lean", [0.0, 0.5 * math.pi, 2.0])
def test_the_allowed_lean_is_strictly_between_0_and_a_right_angle(lean):
    with pytest.raises(ParameterError, match="max_lean must be in"):
        _limits(max_lean=lean)


def test_edges_of_the_formulas_by_hand():
    assert contact_angle(0.1, 0.1) == pytest.approx(0.5 * math.pi)  # a curb at the axle
    # the lean holding M g l itself is a right angle; past it, none (NaN)
    assert lean_for_torque(20.0, 20.0) == pytest.approx(0.5 * math.pi)
    assert math.isnan(lean_for_torque(20.0, 30.0))
    # 10 kg at 2 m/s, g = 10: 20 J / 100 N = 0.2 m
    assert momentum_rise(10.0, 0.0, 0.1, 2.0, 10.0) == pytest.approx(0.2)
    # a hole as wide as the wheel and deeper than its radius: the wheel drops to its bottom
    assert pothole_edge_height(0.15, 0.2, 0.1) == pytest.approx(0.15)
    # r = 5/8, d = 1/4: 2 r d - d^2 = 1/4, the chord exactly 1 m; and 1 cm on 0.1 m: 0.0872 m
    assert pothole_reaches_bottom(0.25, 1.0, 0.625)
    assert pothole_reaches_bottom(0.01, 0.088, 0.1) and not pothole_reaches_bottom(0.01, 0.087, 0.1)
    # a far edge exactly at the curb limit is climbable
    limits = _limits()
    assert limits.pothole_climbable(limits.curb(), 0.3)


def test_the_robots_figures_against_pinocchio_at_its_balanced_stance(any_robot):
    """Summed body by body from Pinocchio's inertias: the carried mass (all but the
    wheels), its CoM above the axle, its pitch inertia about the axle without the body's
    own rotation (the hip loop holds the body level, as in the balance's pendulum), and
    both wheels' inertia about their axes."""
    import numpy as np
    import pinocchio as pin

    from wbr_dyn.model.robot_description import joint_axis
    from wbr_dyn.model.static_stance import balanced_stance

    robot = any_robot
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, balanced_stance(robot, robot.nominal_leg_length()).q)
    wheels = {leg.wheel_joint_id for leg in robot.legs.values()}
    axle = np.mean([data.oMi[j].translation for j in wheels], axis=0)
    mass, moment, pitch, wheel_inertia = 0.0, np.zeros(3), 0.0, 0.0
    for joint in range(1, model.njoints):
        inertia, placement = model.inertias[joint], data.oMi[joint]
        rotational = placement.rotation @ inertia.inertia @ placement.rotation.T
        if joint in wheels:
            axis = joint_axis(model, data, joint)
            wheel_inertia += axis @ rotational @ axis
            continue
        offset = placement.act(inertia.lever) - axle
        mass += inertia.mass
        moment += inertia.mass * offset
        pitch += inertia.mass * (offset[0] ** 2 + offset[2] ** 2)
        if joint != 1:  # the body translates with the pendulum, its rotation held
            pitch += rotational[1, 1]
    height = float(np.hypot(*(moment / mass)[[0, 2]]))
    gravity = robot.parameters.gravity
    shorter = obstacle_limits(
        robot, ActuatorParameters.of(robot), 1.0, 0.5, leg_length=0.9 * robot.nominal_leg_length()
    )
    limits = obstacle_limits(robot, ActuatorParameters.of(robot), friction=1.0, max_lean=0.5)
    assert limits.com_height == pytest.approx(height, rel=1e-9)
    assert limits.gravity_torque == pytest.approx(mass * gravity * height, rel=1e-9)
    assert limits.axle_inertia == pytest.approx(pitch, rel=1e-9)
    assert limits.wheel_inertia == pytest.approx(wheel_inertia, rel=1e-9)
    assert shorter.com_height < limits.com_height  # the leg length given is the one used
