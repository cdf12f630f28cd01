"""The whole height channel: baseline, admittance, off-ground, bad input."""

import dataclasses
import math

import pytest

from wbr_dyn import ParameterError
from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
    ImuReading,
    LegSensors,
)
from wbr_dyn.control.height_controller import HeightController

DT = 0.001
NOMINAL = 0.2


def observation(robot, specific_force=9.81, knee_torque=-8.0, hip_angle_offset=0.0):
    q1, q2 = robot.planar_leg.inverse_kinematics(0.195, 0.02)
    sensors = LegSensors(q1 + hip_angle_offset, q2, 0.0, 0.0, -1.2, knee_torque, 0.3)
    return HeadStabilizerObservation(
        (sensors, dataclasses.replace(sensors)), ImuReading(specific_force), NOMINAL
    )


def make(robot, **overrides):
    return HeadStabilizer(robot.planar_leg, HeadStabilizerParameters.for_robot(robot, **overrides))


def test_defaults_read_off_the_robot(robot):
    params = HeadStabilizerParameters.for_robot(robot)
    assert params.estimator.mass == robot.parameters.head_mass
    assert (params.estimator.k1, params.estimator.k2) == (1.0, 1.0)
    assert params.height.gravity_compensation_mass == pytest.approx(
        robot.parameters.supported_mass / 2
    )
    leg = robot.planar_leg
    assert params.admittance.max_leg_length == pytest.approx(
        leg.leg_length(robot.parameters.knee_lower)
    )


def test_baseline_holds_the_nominal_reference_and_equals_the_height_controller(robot):
    baseline = make(robot, admittance_enabled=False)
    reference = HeightController(robot.planar_leg, HeadStabilizerParameters.for_robot(robot).height)
    obs = observation(robot)
    for _ in range(50):
        command = baseline.step(obs, DT)
    sensors = obs.legs[0]
    expected = reference.step(sensors.hip_angle, sensors.knee_angle, 0.0, 0.0, NOMINAL)
    assert command.leg_length_reference == (NOMINAL, NOMINAL)
    assert (command.hip_torque[0], command.knee_torque[0]) == expected
    # The estimator runs for the baseline too, so both log the same signals.
    assert all(command.estimate_valid) and command.contact_force_z[0] != 0.0


def test_admittance_moves_the_reference_by_the_estimated_force(robot):
    stabilizer = make(robot)
    for _ in range(3000):
        command = stabilizer.step(observation(robot), DT)
    params = stabilizer.parameters.admittance
    total = sum(command.contact_force_z)  # one admittance on the pair's F_z
    expected = NOMINAL + params.gain * total / params.stiffness
    assert command.leg_length_reference == pytest.approx((expected, expected), rel=1e-6)
    assert command.length_adjustment == pytest.approx(expected - NOMINAL, rel=1e-6)


def test_admittance_waits_for_its_delay(robot):
    stabilizer = make(robot, start_delay=0.1)
    references = [
        stabilizer.step(observation(robot), DT).leg_length_reference[0] for _ in range(200)
    ]
    assert references[:99] == [NOMINAL] * 99
    assert references[-1] != NOMINAL


def test_off_ground_hands_the_nominal_reference_and_resets_the_admittance(robot):
    stabilizer = make(robot)
    for _ in range(500):
        stabilizer.step(observation(robot), DT)
    assert stabilizer.step(observation(robot), DT).leg_length_reference[0] != NOMINAL
    falling = observation(robot, specific_force=0.5)  # free fall: zdd < g, a_z = 0
    commands = [stabilizer.step(falling, DT) for _ in range(100)]
    assert not any(commands[-1].on_ground)
    assert commands[-1].leg_length_reference == (NOMINAL, NOMINAL)
    assert not any(commands[-1].estimate_valid)
    # Back on the ground the admittance starts again from Delta L = 0: no jump.
    back = [stabilizer.step(observation(robot), DT) for _ in range(200)]
    first_on = next(c for c in back if all(c.on_ground))
    assert abs(first_on.leg_length_reference[0] - NOMINAL) < 1e-5


@pytest.mark.parametrize(
    "field", ["hip_angle", "knee_angle", "knee_velocity", "knee_torque", "wheel_torque"]
)
@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_sensors_never_reach_the_output(robot, field, bad):
    stabilizer = make(robot)
    good = [stabilizer.step(observation(robot), DT) for _ in range(20)][-1]
    obs = observation(robot)
    setattr(obs.legs[0], field, bad)
    for _ in range(5):
        command = stabilizer.step(obs, DT)
        values = [
            *command.hip_torque,
            *command.knee_torque,
            *command.leg_length_reference,
            *command.contact_force_z,
        ]
        assert all(math.isfinite(v) for v in values)
    assert abs(command.knee_torque[0] - good.knee_torque[0]) < 5.0


def test_non_finite_imu_never_reaches_the_output(robot):
    stabilizer = make(robot)
    for _ in range(20):
        stabilizer.step(observation(robot), DT)
    command = stabilizer.step(observation(robot, specific_force=math.nan), DT)
    assert all(math.isfinite(v) for v in (*command.knee_torque, *command.contact_force_z))


def test_wrong_dt_is_refused(robot):
    with pytest.raises(ParameterError, match="sampling time"):
        make(robot).step(observation(robot), 0.002)


def test_non_finite_command_is_refused(robot):
    obs = observation(robot)
    obs.leg_length_command = math.nan
    with pytest.raises(ParameterError, match="leg length command"):
        make(robot).step(obs, DT)


def test_reset_restores_the_initial_behaviour(robot):
    stabilizer = make(robot)
    first = [stabilizer.step(observation(robot), DT) for _ in range(30)]
    stabilizer.reset()
    again = [stabilizer.step(observation(robot), DT) for _ in range(30)]
    assert again == first


@pytest.mark.parametrize("specific_force", [9.81, 10.81])
def test_ground_force_source_adds_the_wheels_inertia_to_eq_9(robot, specific_force):
    """Hand-derived, legs still: N = P + m_w s_z per wheel, so the ground source's
    F = sum(m_w g - N + m s_z / 2) exceeds eq. (9)'s sum(-P + m s_z / 2) by
    2 m_w (g - s_z), and the steady leg reference by k_ad 2 m_w (g - s_z) / K."""
    obs = observation(robot, specific_force=specific_force)
    references = {}
    for source in ("estimate", "ground"):
        stabilizer = make(robot, force_source=source)
        for _ in range(4000):
            command = stabilizer.step(obs, DT)
        assert all(command.on_ground)
        references[source] = command.leg_length_reference[0]
    params = robot.parameters
    admittance = HeadStabilizerParameters.for_robot(robot).admittance
    extra = 2.0 * params.wheel_mass * (params.gravity - specific_force)
    assert references["ground"] - references["estimate"] == pytest.approx(
        admittance.gain * extra / admittance.stiffness, abs=1e-9
    )


def test_unknown_force_sources_are_refused(robot):
    with pytest.raises(ParameterError, match="force_source must be one of estimate, ground"):
        make(robot, force_source="oracle")


def test_after_an_airborne_spell_the_admittance_waits_the_touchdown_hold(robot):
    stabilizer = make(robot, touchdown_hold=0.3)
    obs = observation(robot)
    obs.airborne = True
    for _ in range(100):
        assert stabilizer.step(obs, DT).leg_length_reference[0] == NOMINAL
    obs.airborne = False
    references = [stabilizer.step(obs, DT).leg_length_reference[0] for _ in range(400)]
    assert references[:299] == [NOMINAL] * 299  # held nominal for 0.3 s on the ground
    assert references[-1] != NOMINAL


def test_the_defaults_for_a_robot_are_the_design_rules_on_its_figures(any_robot):
    """Each field the rules set: the height PD and the admittance from the design rules,
    the admittance's leg range the standing range, the force detector's thresholds and
    the wheel's mass, the knee's continuous torque, the robot's gravity (both robots)."""
    from wbr_dyn.control import design_rules
    from wbr_dyn.model.standing_range import standing_leg_range

    robot = any_robot
    params = HeadStabilizerParameters.for_robot(robot)
    kp, kd = design_rules.height_gains(robot)
    height = params.height
    assert (height.stiffness, height.damping, height.gravity) == (kp, kd, robot.parameters.gravity)
    assert height.feedforward_mass == height.gravity_compensation_mass
    k, b, m = design_rules.admittance_gains(robot)
    admittance = params.admittance
    assert (admittance.stiffness, admittance.damping, admittance.inertia) == (k, b, m)
    shortest, longest = standing_leg_range(robot)
    assert (admittance.min_leg_length, admittance.max_leg_length) == (shortest, longest)
    off, on = design_rules.contact_thresholds(robot)
    force = params.force_contact
    assert (force.off_force, force.on_force) == (off, on)
    assert force.wheel_mass == robot.parameters.wheel_mass
    assert params.contact.gravity == robot.parameters.gravity


def test_each_leg_tracks_the_command_plus_its_own_offset(robot):
    """Baseline (admittance off): each leg's reference is L_d plus its offset."""
    baseline = make(robot, admittance_enabled=False)
    obs = dataclasses.replace(observation(robot), leg_length_offset=(0.01, -0.02))
    command = baseline.step(obs, DT)
    assert command.leg_length_reference == pytest.approx((NOMINAL + 0.01, NOMINAL - 0.02))


@pytest.mark.parametrize("airborne", [False, True])
def test_each_leg_pushes_its_height_controllers_force_with_the_commands_rate(robot, airborne):
    """Baseline (admittance off), the command moving at 0.1 m/s and 0.5 m/s^2, the legs
    apart: each knee's torque is a height controller's at that leg's sensors, its
    reference the command plus its offset, the command's rate and acceleration, and in the
    air the hanging force -(m_g + m_w) g along the leg, with neither wheel on the ground."""
    params = HeadStabilizerParameters.for_robot(robot, admittance_enabled=False)
    stabilizer = HeadStabilizer(robot.planar_leg, params)
    base = observation(robot)
    q1, q2 = robot.planar_leg.inverse_kinematics(0.21, -0.03)
    right = LegSensors(q1, q2, 0.2, -0.4, 0.0, -6.0, 0.1)
    obs = dataclasses.replace(
        base,
        legs=(base.legs[0], right),
        leg_length_command_rate=0.1,
        leg_length_command_acceleration=0.5,
        leg_length_offset=(0.01, -0.02),
        airborne=airborne,
    )
    command = stabilizer.step(obs, DT)
    hanging = -(params.height.gravity_compensation_mass + params.force_contact.wheel_mass) * 9.81
    for i, (sensors, offset) in enumerate(zip(obs.legs, obs.leg_length_offset, strict=True)):
        height = HeightController(robot.planar_leg, params.height)
        expected = height.step(
            sensors.hip_angle,
            sensors.knee_angle,
            sensors.hip_velocity,
            sensors.knee_velocity,
            NOMINAL + offset,
            0.1,
            0.5,
            hanging if airborne else 0.0,
        )
        assert command.knee_torque[i] == pytest.approx(expected[1], rel=1e-12)
        assert command.leg_length_reference[i] == pytest.approx(NOMINAL + offset, abs=1e-15)
    if airborne:
        assert command.on_ground == command.estimate_valid == (False, False)


def _one_leg_lifting(robot, step):
    """Readings of a standing robot whose right wheel unloads for steps 100 to 199 (its
    knee pushing it up), the legs' joints moving apart so that each leg's channels differ."""
    base = observation(robot)
    left, right = base.legs
    phase = 0.02 * step
    moved_left = dataclasses.replace(left, knee_velocity=0.3 * math.sin(phase))
    moved_right = dataclasses.replace(
        right,
        hip_velocity=-0.2 * math.cos(phase),
        knee_torque=4.0 if 100 <= step < 200 else -9.0,
        wheel_torque=-0.4,
    )
    return dataclasses.replace(base, legs=(moved_left, moved_right))


def test_each_leg_senses_its_own_readings_with_its_own_links_and_the_force_detector(robot):
    """With the force detector chosen and the estimator subtracting the links, each leg's
    channels are those of a LegSensing of its own (that leg's LegWeight, the force
    detector's verdict) fed that leg's readings alone; the right wheel lifts for 0.1 s,
    and while it is off the ground the admittance holds Delta L = 0, moving again once both
    wheels are down."""
    from wbr_dyn.estimation.leg_sensing import LegSensing
    from wbr_dyn.model.leg_weight import LegWeight

    params = HeadStabilizerParameters.for_robot(robot, start_delay=0.0, contact_method="force")
    params = dataclasses.replace(
        params, estimator=dataclasses.replace(params.estimator, leg_weight=True)
    )
    weights = (LegWeight(robot, "left"), LegWeight(robot, "right"))
    stabilizer = HeadStabilizer(robot.planar_leg, params, leg_weights=weights)
    references = [
        LegSensing(
            robot.planar_leg,
            params.estimator,
            params.contact,
            params.force_contact,
            use_force_detector=True,
            leg_weight=weight,
        )
        for weight in weights
    ]
    seen = {"one leg off": 0, "both on, moving": 0}
    for step in range(300):
        obs = _one_leg_lifting(robot, step)
        command = stabilizer.step(obs, DT)
        for i, (reference, sensors) in enumerate(zip(references, obs.legs, strict=True)):
            on_ground, a_z = reference.sense(sensors, obs.imu, DT)
            assert command.on_ground[i] is on_ground, (step, i)
            assert command.wheel_acceleration_z[i] == a_z, (step, i)
            assert command.contact_force_z[i] == reference.estimator.contact_force_z
            assert command.support_force_z[i] == reference.estimator.support_force_z
            assert command.normal_force_z[i] == reference.normal_force_z
            assert command.force_on_ground[i] is reference.force_on_ground
        if command.on_ground == (True, False):
            seen["one leg off"] += 1
            assert command.length_adjustment == 0.0
            assert command.leg_length_reference == (NOMINAL, NOMINAL)
        elif all(command.on_ground) and command.length_adjustment != 0.0:
            seen["both on, moving"] += 1
    assert min(seen.values()) > 50, seen


def test_the_admittance_starts_strictly_after_its_delay_and_its_touchdown_hold(robot):
    """At t = start_delay exactly (two 1 ms steps, exact in binary) the admittance still
    waits, and it moves at the third step; the same for the touchdown hold after an
    airborne step."""
    two_steps = DT + DT
    stabilizer = make(robot, start_delay=two_steps, touchdown_hold=two_steps)
    obs = observation(robot)
    references = [stabilizer.step(obs, DT).leg_length_reference[0] for _ in range(3)]
    assert references[:2] == [NOMINAL, NOMINAL]
    assert references[2] != NOMINAL
    stabilizer.step(dataclasses.replace(obs, airborne=True), DT)
    landed = [stabilizer.step(obs, DT).leg_length_reference[0] for _ in range(3)]
    assert landed[:2] == [NOMINAL, NOMINAL]
    assert landed[2] != NOMINAL


def test_a_period_exactly_one_percent_off_is_allowed_and_one_ulp_more_is_refused(robot):
    """The tolerance |dt - T| <= 1% T is inclusive: at T = 25 / 2^16 s, dt = 1.01 T has
    |dt - T| = 0.01 T exactly in floating point."""
    period = 25 * 2.0**-16  # [s]
    admittance = dataclasses.replace(
        HeadStabilizerParameters.for_robot(robot).admittance, sampling_time=period
    )
    stabilizer = make(robot, admittance=admittance)
    edge = period + 0.01 * period
    assert abs(edge - period) == 0.01 * period  # the edge itself, exactly
    stabilizer.step(observation(robot), edge)
    with pytest.raises(ParameterError, match="sampling time"):
        stabilizer.step(observation(robot), math.nextafter(edge, 1.0))


def test_on_mars_every_gravity_the_channel_uses_is_the_robots(robot):
    """The robot's own g (Mars, 3.71 m/s^2, not the defaults' 9.81) reaches the height
    controller's weight compensation, the contact rules and the hanging force
    -(m_g + m_w) g."""
    mars = dataclasses.replace(
        robot, parameters=dataclasses.replace(robot.parameters, gravity=3.71)
    )
    params = HeadStabilizerParameters.for_robot(mars)
    assert params.height.gravity == params.contact.gravity == 3.71
    per_leg = params.height.gravity_compensation_mass
    assert params.hanging_force == pytest.approx(-(per_leg + robot.parameters.wheel_mass) * 3.71)
