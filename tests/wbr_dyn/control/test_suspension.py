"""The suspension laws (skyhook, LQR) against their transfer functions.

Their PyBullet runs are in ``test_closed_loop``.
"""

import dataclasses
import math
import re

import numpy as np
import pytest
from point_mass import head_gain
from scipy import linalg, signal

from wbr_dyn import ParameterError
from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from wbr_dyn.control.lqr_suspension import LqrSuspensionParameters
from wbr_dyn.control.quarter_car import (
    QuarterCarModel,
    SuspensionWeights,
    closed_loop,
    head_response,
    suspension_gain,
)
from wbr_dyn.control.skyhook import SkyhookParameters
from wbr_dyn.control.suspension import (
    SuspensionLaw,
    SuspensionSettings,
    SuspensionStabilizer,
    suspension_response,
    suspension_transfer_function,
)
from wbr_dyn.estimation.contact_detection import ContactDetectionParameters
from wbr_dyn.estimation.contact_force_estimator import wheel_reaction_along_leg
from wbr_dyn.estimation.readings import ImuReading, LegSensors


def _simulated(robot, law, frequency):
    """The real SuspensionStabilizer on the point-mass bench: head gain over the whole
    periods that cover at least 2 s, after 4 s in which the start's transient decays.

    The bench's one-step lags at 1 kHz and what is left of the transient keep it within
    2% of the continuous response.
    """
    wide = ContactDetectionParameters(head_acceleration_band=1e3, wheel_acceleration_band=1e3)
    stabilizer = SuspensionStabilizer(
        robot.planar_leg,
        law,
        HeadStabilizerParameters.for_robot(robot, contact=wide, start_delay=0.0),
    )
    settle = max(1, round(2.0 * frequency)) / frequency  # [s]
    return head_gain(stabilizer, robot, frequency, seconds=settle + 4.0, settle=settle)


def _hand_skyhook(params, mass, frequency):
    """Z_h / Z_g of the skyhook's gains, derived by hand for rigid tyres.

    F = k (z_g - z) + k_i (z_g - z) / s + c_p s (z_g - z) - c_sky (s z - s LP z_g).
    """
    s = 2j * math.pi * frequency
    omega = 2 * math.pi * params.spring_frequency
    k, c_sky = mass * omega**2, 2 * params.sky_damping_ratio * mass * omega
    k_i, c_p = k / params.integral_time, params.passive_damping
    low = 1.0 / (params.settings.velocity_time_constant * s + 1.0)
    numerator = k + k_i / s + c_p * s + c_sky * s * low
    denominator = mass * s * s + (c_p + c_sky) * s + k + k_i / s
    return abs(numerator / denominator)


@pytest.mark.parametrize("params", [SkyhookParameters(), SkyhookParameters.hybrid()])
@pytest.mark.parametrize("frequency", [0.5, 1.5, 4.0])
def test_skyhook_on_the_point_mass_follows_the_hand_derived_response(robot, frequency, params):
    mass = robot.parameters.supported_mass
    simulated = _simulated(robot, params.law(mass), frequency)
    assert simulated == pytest.approx(_hand_skyhook(params, mass, frequency), rel=0.02)
    model = abs(suspension_response(params.law(mass), mass, [frequency])[0])
    assert model == pytest.approx(_hand_skyhook(params, mass, frequency), rel=1e-12)


@pytest.mark.parametrize("frequency", [0.3, 1.0, 3.0])
def test_lqr_law_on_the_point_mass_follows_its_response(robot, frequency):
    law = LqrSuspensionParameters().law(robot.parameters)
    mass = robot.parameters.supported_mass
    simulated = _simulated(robot, law, frequency)
    assert simulated == pytest.approx(abs(suspension_response(law, mass, [frequency])[0]), rel=0.02)


def test_hybrid_gains_follow_most_of_the_terrain_with_little_lag(robot):
    """The figures of ``skyhook``'s doc, from the hand-derived response."""
    params, mass = SkyhookParameters.hybrid(), robot.parameters.supported_mass
    law = params.law(mass)
    assert law.passive_damping == 650.0  # [N s/m]
    assert law.sky_damping == pytest.approx(406.0, abs=0.5)  # zeta_sky 1.5 of 15.4 kg
    assert law.spring == pytest.approx(mass * (2 * math.pi * 1.4) ** 2, rel=1e-12)
    assert law.spring / law.integral == pytest.approx(12.0, rel=1e-12)  # [s]
    assert params.settings == SuspensionSettings()
    settings = SuspensionSettings.for_robot(robot)
    assert SkyhookParameters.hybrid(settings).settings is settings
    assert law.passive_damping / (law.passive_damping + law.sky_damping) == pytest.approx(
        0.62, abs=0.01
    )
    for frequency, gain in ((0.5, 0.72), (1.0, 0.65), (2.0, 0.62), (5.0, 0.57)):
        assert _hand_skyhook(params, mass, frequency) == pytest.approx(gain, abs=0.006)
    lag = -np.degrees(np.angle(suspension_response(law, mass, [0.5, 1.0, 5.0])))
    assert 16.0 < lag[0] < 17.5 and 13.0 < lag[1] < 14.5 and 26.0 < lag[2] < 27.5


def test_wheel_reaction_along_the_leg_by_hand(robot):
    """q1 = 0, q2 = pi/2: J^T f = (k tau, k tau) gives f = (0, k tau / L), and along
    u = (1, -1) / sqrt(2) that is -k tau / (sqrt(2) L)."""
    leg = robot.planar_leg
    length = leg.thigh_length
    along = wheel_reaction_along_leg(leg, 0.0, math.pi / 2, 2.0, 1.5, 1.5)
    assert along == pytest.approx(-1.5 * 2.0 / (math.sqrt(2.0) * length), rel=1e-12)
    assert wheel_reaction_along_leg(leg, 0.0, 0.0, 2.0, 1.0, 1.0) == 0.0  # straight leg
    assert wheel_reaction_along_leg(leg, 0.0, 1.0, math.nan, 1.0, 1.0) == 0.0


def test_skyhook_attenuates_fast_terrain_more_than_the_spring_alone(robot):
    mass = robot.parameters.supported_mass
    passive = _simulated(robot, SkyhookParameters(sky_damping_ratio=0.0).law(mass), 4.0)
    sky = _simulated(robot, SkyhookParameters().law(mass), 4.0)
    assert sky < 0.7 * passive


def test_lqr_gain_solves_scipys_riccati_equation():
    model = QuarterCarModel(15.0, 6.0, 6.0e4)
    weights = SuspensionWeights(head_acceleration=2.0)  # not 1: a product and a ratio differ
    a, b, _ = model.state_space()
    q = np.diag([weights.travel_integral**-2, weights.travel**-2, weights.head_velocity**-2])
    q = linalg.block_diag(q, np.diag([weights.tyre_deflection**-2, 0.0]))
    r = np.array([[weights.force**-2 + (15.0 * 2.0) ** -2]])
    expected = np.linalg.solve(r, b.T @ linalg.solve_continuous_are(a, b, q, r))
    np.testing.assert_allclose(suspension_gain(model, weights), expected, rtol=1e-8)


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_quarter_car_response_matches_scipys_and_the_suspension_law():
    model = QuarterCarModel(15.0, 6.0, 6.0e4)
    gain = suspension_gain(model, SuspensionWeights())
    gain[0, 3] = 0.0  # no tyre term, as implemented
    a_cl, e = closed_loop(model, gain)
    c = np.array([[0.0, 1.0, 0.0, 1.0, 0.0]])  # z_s - z_g = d + e
    frequencies = np.array([0.1, 0.5, 2.0, 8.0, 30.0, 100.0])
    # Terrain height in: w = s z_g, so z_s / z_g = 1 + s c (sI - A)^-1 E, by scipy.
    omega = 2 * np.pi * frequencies
    _, g = signal.freqresp(signal.StateSpace(a_cl, e, c, np.zeros((1, 1))), omega)
    expected = 1.0 + 1j * omega * g
    np.testing.assert_allclose(head_response(model, gain, frequencies), expected, rtol=1e-9)
    frequencies, expected = frequencies[:4], expected[:4]
    k_i, k_d, k_vs, _, k_vu = gain[0]
    # A perfect velocity estimate: the complementary filter's tau far beyond 1 / f.
    law = SuspensionLaw(
        k_d, k_i, -k_vu, k_vs + k_vu, SuspensionSettings(velocity_time_constant=1e12)
    )
    two_mass = suspension_response(law, 15.0, frequencies, 6.0, 6.0e4)
    np.testing.assert_allclose(two_mass, expected, rtol=1e-6)


def test_stiff_tyres_tend_to_the_rigid_response():
    law = SkyhookParameters().law(15.0)
    rigid = suspension_response(law, 15.0, [0.5, 2.0])
    stiff = suspension_response(law, 15.0, [0.5, 2.0], 6.0, 1e9)
    np.testing.assert_allclose(stiff, rigid, rtol=1e-5)


def test_lqr_attenuates_fast_terrain_and_follows_slow(robot):
    params = LqrSuspensionParameters()
    model = params.model(robot.parameters)
    gains = np.abs(head_response(model, params.gain(robot.parameters), [0.02, 3.0]))
    assert gains[0] == pytest.approx(1.0, abs=0.02)
    assert gains[1] < 0.5


def test_bad_parameters(robot):
    with pytest.raises(ParameterError, match=re.escape("spring_frequency must be > 0, got 0.0")):
        SkyhookParameters(spring_frequency=0.0)
    with pytest.raises(
        ParameterError, match=re.escape("velocity_time_constant must be > 0, got -1.0")
    ):
        SuspensionSettings(velocity_time_constant=-1.0)
    with pytest.raises(ParameterError, match=re.escape("travel must be > 0, got -0.01")):
        SuspensionWeights(travel=-0.01)
    with pytest.raises(ParameterError, match=re.escape("tyre_stiffness must be > 0, got 0.0")):
        LqrSuspensionParameters(tyre_stiffness=0.0)
    with pytest.raises(ParameterError, match="unsprung_mass must be a finite number, got nan"):
        QuarterCarModel(15.0, float("nan"), 6e4)
    with pytest.raises(ParameterError, match=re.escape("sprung_mass must be > 0, got 0.0")):
        QuarterCarModel(0.0, 6.0, 6e4)
    with pytest.raises(ParameterError, match=re.escape("tyre_stiffness must be > 0, got -1.0")):
        QuarterCarModel(15.0, 6.0, -1.0)


def test_lqr_refuses_weights_that_do_not_make_a_suspension(robot):
    # Tyre deflection weighed far above the head's velocity: the LQR's wheel damping
    # exceeds its head damping, so c_sky = K_vs + K_vu < 0; the law says so.
    weights = SuspensionWeights(head_velocity=1e3, tyre_deflection=1e-4)
    params = dataclasses.replace(LqrSuspensionParameters(), weights=weights)
    gain = np.round(params.gain(robot.parameters)[0][[0, 1, 2, 4]], 1)
    with pytest.raises(ParameterError, match=re.escape(f"LQR gain K = {gain} that is not")):
        params.law(robot.parameters)


def test_the_lqr_law_is_its_gain_without_the_tyre_term_on_the_robots_quarter_car(robot):
    """The quarter car carries the legs' supported mass on both wheels (2 m_w) on the
    written tyres; the law's spring, integral and dampings are K's own terms, by hand,
    with the parameters' settings."""
    params = LqrSuspensionParameters.for_robot(robot)
    masses = robot.parameters
    assert params.model(masses) == QuarterCarModel(
        masses.supported_mass, 2.0 * masses.wheel_mass, params.tyre_stiffness
    )
    k_i, k_d, k_vs, _, k_vu = params.gain(masses)[0]
    law = params.law(masses)
    assert (law.spring, law.integral) == (k_d, k_i)
    assert (law.passive_damping, law.sky_damping) == (-k_vu, k_vs + k_vu)
    assert law.settings is params.settings


def test_the_lqr_weights_scale_with_the_robot_as_the_design_rules_say(robot, upkie):
    """DIABLO (s = 1) keeps the weights as written; Upkie (r = 0.05 of 0.0935 m) gets its
    travel and tyre deflection scaled by s, the head velocity by sqrt(s), the travel's
    integral by s^1.5 (a length over a time), the leg force LQR_FORCE_SHARE of its own
    carried weight, by hand."""
    from wbr_dyn.control import design_rules

    diablo = LqrSuspensionParameters.for_robot(robot).weights
    small = LqrSuspensionParameters.for_robot(upkie)
    s = 0.05 / 0.0935
    ratios = {
        "travel": s,
        "tyre_deflection": s,
        "head_velocity": s**0.5,
        "travel_integral": s**1.5,
    }
    written = SuspensionWeights()
    for name, ratio in ratios.items():
        assert getattr(diablo, name) == getattr(written, name)
        assert getattr(small.weights, name) == pytest.approx(
            getattr(written, name) * ratio, rel=1e-9
        )
    assert small.weights.head_acceleration == diablo.head_acceleration == 1.0
    carried = design_rules.carried_weight(upkie)
    assert small.weights.force == pytest.approx(design_rules.LQR_FORCE_SHARE * carried, rel=1e-12)
    assert small.tyre_stiffness == design_rules.tyre_stiffness(upkie)
    assert small.settings == SuspensionSettings.for_robot(upkie)


def test_the_settings_for_a_robot_clamp_the_integral_at_its_carried_weights_share(any_robot):
    """0.8 of the weight the legs carry (m_supported g, by hand) and the travel guard
    scaled to the robot; the other settings as written."""
    from wbr_dyn.control.travel_guard import TravelGuardParameters

    robot = any_robot
    settings = SuspensionSettings.for_robot(robot)
    weight = robot.parameters.supported_mass * robot.parameters.gravity
    assert settings.integral_force_limit == pytest.approx(0.8 * weight, rel=1e-12)
    assert settings.guard == TravelGuardParameters.for_robot(robot)
    written = SuspensionSettings()
    assert (
        dataclasses.replace(
            settings, integral_force_limit=written.integral_force_limit, guard=written.guard
        )
        == written
    )


def _varied(robot, k: int, airborne: bool = False):
    """Period k of legs each moving on its own, the IMU's specific force varying, a roll
    offset between the legs."""
    legs = []
    for i in range(2):
        q1, q2 = robot.planar_leg.inverse_kinematics(0.2 + 0.01 * math.sin(0.02 * k + i), 0.05 * i)
        legs.append(LegSensors(q1, q2, 0.1 * i, 0.3 * math.cos(0.03 * k + i), 0.0, 0.0, 0.0))
    imu = ImuReading(robot.parameters.gravity + 0.1 * math.sin(0.05 * k))
    return HeadStabilizerObservation(
        (legs[0], legs[1]), imu, 0.2, leg_length_offset=(0.004, -0.004), airborne=airborne
    )


@pytest.mark.parametrize("params", [SkyhookParameters(), SkyhookParameters.hybrid()])
def test_settling_and_in_the_air_the_legs_are_the_baselines_and_their_own_after(robot, params):
    """For its 0.5 s start delay, and in the air after it, the suspension's legs give the
    baseline's torques (the stiff height controller, admittance off) to rounding, each
    leg on its own; on the ground after the delay the soft law's differ."""
    paper = HeadStabilizerParameters.for_robot(robot, admittance_enabled=False, start_delay=0.5)
    suspension = SuspensionStabilizer(
        robot.planar_leg, params.law(robot.parameters.supported_mass), paper
    )
    baseline = HeadStabilizer(robot.planar_leg, paper)

    def torques(command):
        return np.array([*command.hip_torque, *command.knee_torque])

    for k in range(700):
        observation = _varied(robot, k, airborne=k >= 600)
        soft, stiff = suspension.step(observation, 1e-3), baseline.step(observation, 1e-3)
        if k < 499 or k >= 600:
            np.testing.assert_allclose(torques(soft), torques(stiff), atol=1e-9)
        elif k > 520:
            assert np.abs(torques(soft) - torques(stiff)).max() > 1e-3


@pytest.mark.parametrize(
    ("name", "bad"),
    [("spring", 0.0), ("integral", -1.0), ("passive_damping", -1.0), ("sky_damping", -1.0)],
)
def test_a_law_refuses_a_bad_gain_by_its_name(name, bad):
    gains = {"spring": 100.0, "integral": 1.0, "passive_damping": 10.0, "sky_damping": 10.0}
    with pytest.raises(ParameterError, match=f"^{name} must be"):
        SuspensionLaw(**{**gains, name: bad})
    with pytest.raises(ParameterError, match=r"^carried_mass must be > 0"):
        SkyhookParameters().law(0.0)
    settings = SuspensionSettings(integral_force_limit=50.0)
    assert SkyhookParameters(settings=settings).law(15.0).settings is settings


def _asymmetric(robot, k: int, margins: tuple[float, float] = (0.03, 0.06)):
    """Period k of legs apart: the left 30 mm from its longest (inside the travel guard's
    margins), the right 60 mm (or the given ``margins``), each moving on its own; wheel
    torques and sensed knee
    torques of their own (the sensed torques ramp, so that the wheels' estimated normal
    forces sweep through an impact threshold at their own times)."""
    longest = robot.leg_length_range()[1]
    legs = []
    for i, margin in enumerate(margins):
        length = longest - margin + 0.004 * math.sin(0.03 * k + i)
        q1, q2 = robot.planar_leg.inverse_kinematics(length, 0.02 * i)
        knee_torque = -(30.0 * k / 400.0 - 3.0 + 1.5 * i) * (1.0 - 0.5 * i)
        legs.append(
            LegSensors(
                q1, q2, 0.05 * i, 0.4 * math.cos(0.05 * k + 2 * i), 0.0, knee_torque, 1.0 - 1.4 * i
            )
        )
    imu = ImuReading(robot.parameters.gravity + 0.3 * math.sin(0.04 * k))
    return HeadStabilizerObservation(
        (legs[0], legs[1]), imu, longest - 0.05, leg_length_offset=(0.004, -0.004)
    )


@pytest.mark.parametrize(
    ("compensation", "margins"), [(True, (0.03, 0.06)), (False, (0.03, 0.06)), (True, (0.06, 0.03))]
)
def test_on_the_ground_each_knee_pushes_the_module_docs_law_in_modal_form(
    robot, compensation, margins
):
    """After the start delay, each knee's torque is F_i dL/dq2 (virtual work; dL/dq2 by
    central differences), F_i the module doc's law written by hand in modes:

        F_i = m_g g + (1 - b_s)(k/2 e_c + I) + b_s kp e_c
              + (1 - b_d)(-c_p/2 r_c - c_sky/2 v) - b_d kd r_c
              + kp (e_i - e_c) - kd (r_i - r_c) - R,

    e_i = L_d + offset_i - L_i, r_i = dL_i/dt, (e_c, r_c) their means,
    I = clip(sum of k_i/2 e_c dt, +/- limit/2) (the run reaches the clip), R the mean of
    the wheels' reactions along the legs (0 with the compensation off), v the head velocity
    filter's estimate, (b_s, b_d) a travel guard fed the legs in order, with the impact
    damper on at a wheel's static load (m_g + m_w) g, which the wheels' estimated normal
    forces cross. For 5 ms the left knee's encoder gives NaN: that leg holds its torque
    and counts at its reference, at rest. Either leg the nearer to its end stop (the
    guard reads that leg's length and rate)."""
    from wbr_dyn.control.travel_guard import TravelGuard, TravelGuardParameters

    guard = TravelGuardParameters(impact_damping=True, impact_share=1.0, hold_time=0.05)
    settings = SuspensionSettings(
        integral_force_limit=6.0, guard=guard, wheel_reaction_compensation=compensation
    )
    law = SuspensionLaw(
        spring=900.0, integral=4000.0, passive_damping=120.0, sky_damping=300.0, settings=settings
    )
    paper = HeadStabilizerParameters.for_robot(robot, start_delay=0.0)
    height, leg = paper.height, robot.planar_leg
    suspension = SuspensionStabilizer(leg, law, paper, leg_length_range=robot.leg_length_range())
    static_load = (height.gravity_compensation_mass + paper.force_contact.wheel_mass) * 9.81
    reference_guard = TravelGuard(guard, robot.leg_length_range(), static_load)
    kp, kd, k, c_p = height.stiffness, height.damping, law.spring, law.passive_damping
    integral, limit, dt = 0.0, 0.5 * settings.integral_force_limit, 1e-3
    seen = {"clipped": 0, "impact": 0, "quiet": 0, "blend": 0}
    previous = (0.0, 0.0)
    for step in range(400):
        observation = _asymmetric(robot, step, margins)
        broken = 200 <= step < 205  # the left knee's encoder gives NaN
        if broken:
            observation.legs[0].knee_angle = math.nan
        command = suspension.step(observation, dt)
        legs = observation.legs
        references = [observation.leg_length_command + o for o in observation.leg_length_offset]
        # a non-finite leg counts at its reference, at rest
        lengths = [references[0] if broken else leg.leg_length(legs[0].knee_angle)]
        lengths.append(leg.leg_length(legs[1].knee_angle))
        rates = [0.0 if broken else leg.leg_length_rate(legs[0].knee_angle, legs[0].knee_velocity)]
        rates.append(leg.leg_length_rate(legs[1].knee_angle, legs[1].knee_velocity))
        errors = [reference - length for reference, length in zip(references, lengths, strict=True)]
        e_c, r_c = np.mean(errors), np.mean(rates)
        integral = min(max(integral + 0.5 * law.integral * e_c * dt, -limit), limit)
        b_s, b_d = reference_guard.update(lengths, rates, command.normal_force_z, dt)
        reaction = compensation * np.mean(
            [
                wheel_reaction_along_leg(leg, s.hip_angle, s.knee_angle, s.wheel_torque, 1.0, 1.0)
                for s in legs
            ]
        )
        v = suspension.head_velocity
        for i, s in enumerate(legs):
            if broken and i == 0:
                assert command.knee_torque[0] == previous[0]  # held
                continue
            force = (
                height.gravity_compensation_mass * 9.81
                + (1 - b_s) * (0.5 * k * e_c + integral)
                + b_s * kp * e_c
                + (1 - b_d) * (-0.5 * c_p * r_c - 0.5 * law.sky_damping * v)
                - b_d * kd * r_c
                + kp * (errors[i] - e_c)
                - kd * (rates[i] - r_c)
                - reaction
            )
            h = 1e-6
            lever = (leg.leg_length(s.knee_angle + h) - leg.leg_length(s.knee_angle - h)) / (2 * h)
            assert abs(force * lever) < height.knee_effort_limit  # no saturation to hide it
            assert command.knee_torque[i] == pytest.approx(force * lever, rel=1e-6, abs=1e-9)
            assert abs(command.hip_torque[i]) < 1e-9
        assert command.stiff_blend == b_s
        previous = command.knee_torque
        seen["clipped"] += abs(integral) == limit
        seen["impact"] += b_d == 1.0 and b_s < 1.0
        seen["quiet"] += b_d < 1.0
        seen["blend"] += 0.0 < b_s < 1.0
    assert min(seen.values()) > 20, seen  # each part of the law acted for a while


def test_the_suspension_logs_the_paper_stabilizers_sensing_leg_by_leg(robot):
    """The module doc's claim: the paper's estimator and detectors still run, so each leg's
    sensing channels are those of the paper's stabilizer on the same readings (its
    estimator subtracting each leg's own links, its contact from the force detector), and
    the legs' channels differ, so that a channel read from the wrong leg shows."""
    from wbr_dyn.model.leg_weight import LegWeight

    paper = HeadStabilizerParameters.for_robot(robot, start_delay=0.0, contact_method="force")
    paper = dataclasses.replace(
        paper, estimator=dataclasses.replace(paper.estimator, leg_weight=True)
    )
    weights = (LegWeight(robot, "left"), LegWeight(robot, "right"))
    law = SkyhookParameters.hybrid().law(robot.parameters.supported_mass)
    suspension = SuspensionStabilizer(robot.planar_leg, law, paper, leg_weights=weights)
    baseline = HeadStabilizer(robot.planar_leg, paper, leg_weights=weights)
    channels = (
        "contact_force_z",
        "support_force_z",
        "on_ground",
        "estimate_valid",
        "wheel_acceleration_z",
        "force_on_ground",
        "normal_force_z",
    )
    apart = dict.fromkeys(channels, 0)
    for step in range(400):
        observation = _asymmetric(robot, step)
        soft, paper_command = suspension.step(observation, 1e-3), baseline.step(observation, 1e-3)
        for name in channels:
            assert getattr(soft, name) == getattr(paper_command, name), (step, name)
            left, right = getattr(soft, name)
            apart[name] += left != right
        assert soft.leg_length_reference == pytest.approx(
            (observation.leg_length_command + 0.004, observation.leg_length_command - 0.004),
            abs=1e-15,
        )
        assert soft.length_adjustment == 0.0
    assert min(apart.values()) > 0, apart


def test_a_massless_wheel_on_a_tyre_by_hand(robot):
    """The default unsprung mass is none: with P = k + k_i / s + c_p s, Q = c_sky s and
    LP = 1 / (tau s + 1), the wheel's balance 0 = P (Z_s - Z_u) + Q (Z_s - LP Z_u)
    + k_t (Z_g - Z_u) and the head's m_s s^2 Z_s = -P (Z_s - Z_u) - Q (Z_s - LP Z_u) give
    Z_s / Z_g = k_t (P + Q LP) / ((m_s s^2 + P + Q)(P + Q LP + k_t) - (P + Q LP)(P + Q))."""
    law = SkyhookParameters.hybrid().law(robot.parameters.supported_mass)
    mass, tyre = robot.parameters.supported_mass, 2.0e4  # [kg], [N/m]
    frequencies = np.array([0.5, 2.0, 8.0])
    s = 2j * np.pi * frequencies
    p = law.spring + law.integral / s + law.passive_damping * s
    q, low = law.sky_damping * s, 1.0 / (law.settings.velocity_time_constant * s + 1.0)
    coupled = p + q * low
    expected = tyre * coupled / ((mass * s**2 + p + q) * (coupled + tyre) - coupled * (p + q))
    got = suspension_response(law, mass, frequencies, tyre_stiffness=tyre)
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    system = suspension_transfer_function(law, mass, tyre_stiffness=tyre)
    np.testing.assert_allclose(signal.freqs(*system, worN=2 * np.pi * frequencies)[1], expected)
    stiff = suspension_response(law, mass, frequencies)
    assert np.abs(got - stiff).max() > 1e-3  # the tyre matters at these frequencies


def test_the_suspensions_legs_take_the_papers_gravity_knee_limit_and_delay(robot):
    """On another planet's gravity (3.71 m/s^2) and a 2 N m knee limit, settling, the legs
    are the baseline's, both saturated at +/- 2 N m; a first step as long as the start
    delay still settles (t <= delay); a period that is not positive is refused by name."""
    paper = HeadStabilizerParameters.for_robot(robot, admittance_enabled=False, start_delay=1e-3)
    height = dataclasses.replace(paper.height, gravity=3.71, knee_effort_limit=2.0)
    paper = dataclasses.replace(paper, height=height)
    law = SkyhookParameters.hybrid().law(robot.parameters.supported_mass)
    suspension = SuspensionStabilizer(robot.planar_leg, law, paper)
    baseline = HeadStabilizer(robot.planar_leg, paper)
    observation = _varied(robot, 3)
    soft, stiff = suspension.step(observation, 1e-3), baseline.step(observation, 1e-3)
    assert soft.knee_torque == pytest.approx(stiff.knee_torque, abs=1e-12)
    assert max(abs(t) for t in soft.knee_torque) == 2.0
    paper = dataclasses.replace(paper, height=dataclasses.replace(height, knee_effort_limit=90.0))
    suspension = SuspensionStabilizer(robot.planar_leg, law, paper)
    baseline = HeadStabilizer(robot.planar_leg, paper)
    soft, stiff = suspension.step(observation, 1e-3), baseline.step(observation, 1e-3)
    assert soft.knee_torque == pytest.approx(stiff.knee_torque, abs=1e-9)
    assert max(abs(t) for t in soft.knee_torque) < 90.0
    with pytest.raises(ParameterError, match=r"^dt must be > 0"):
        suspension.step(observation, 0.0)


def test_in_the_air_the_head_velocity_filter_is_told_so(robot):
    """The suspension's head velocity estimate is the filter's fed the observation's
    airborne verdict, which changes it (the filter's leak stops in the air)."""
    from wbr_dyn.estimation.head_velocity_filter import HeadVelocityFilter

    law = SkyhookParameters.hybrid().law(robot.parameters.supported_mass)
    paper = HeadStabilizerParameters.for_robot(robot, start_delay=0.0)
    suspension = SuspensionStabilizer(robot.planar_leg, law, paper)
    tau = law.settings.velocity_time_constant
    told, untold = (HeadVelocityFilter(robot.planar_leg, tau, 9.81) for _ in range(2))
    for step in range(300):
        observation = _varied(robot, step, airborne=step >= 100)
        suspension.step(observation, 1e-3)
        told.update(observation.legs, observation.imu, 1e-3, observation.airborne)
        untold.update(observation.legs, observation.imu, 1e-3, False)
        assert suspension.head_velocity == told.velocity
    assert abs(told.velocity - untold.velocity) > 1e-6
