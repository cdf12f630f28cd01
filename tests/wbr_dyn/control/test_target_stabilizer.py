"""The target stabilizer's leg reference against numpy's convolution and hand-derived cases."""

import math
from dataclasses import replace

import numpy as np
import pytest

from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from wbr_dyn.control.target_stabilizer import TargetParameters, TargetStabilizer, head_response
from wbr_dyn.control.travel_guard import TravelGuard
from wbr_dyn.control.wiener_target import design_taps
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.estimation.wheel_path_velocity import WheelPathVelocity
from wbr_dyn.exceptions import ParameterError

DT = 0.001  # [s]
NOMINAL = 0.2  # [m]


def _stabilizer(robot, **fields) -> tuple[TargetStabilizer, TargetParameters]:
    paper = HeadStabilizerParameters.for_robot(robot)
    parameters = TargetParameters.for_robot(robot, **fields)
    load = 0.5 * robot.parameters.weight
    stabilizer = TargetStabilizer(
        robot.planar_leg, parameters, paper, robot.leg_length_range(), load
    )
    return stabilizer, parameters


def _observations(robot, wheel_height: np.ndarray, standing_until: float = 0.0):
    """Rigid legs at the nominal length over wheels at ``wheel_height`` [m] per sample:
    the head moves with the wheels, the IMU reads its acceleration."""
    q1, q2 = robot.planar_leg.inverse_kinematics(NOMINAL, 0.0)
    sensors = LegSensors(q1, q2, 0.0, 0.0, 0.0, 0.0, 0.0)
    acceleration = np.gradient(np.gradient(wheel_height, DT), DT)
    g = robot.parameters.gravity
    return [
        HeadStabilizerObservation(
            (sensors, sensors),
            ImuReading(g + a, 0.0, 1.0),
            NOMINAL,
            standing=k * DT < standing_until,
        )
        for k, a in enumerate(acceleration)
    ]


def _adjustments(stabilizer, observations) -> np.ndarray:
    return np.array([stabilizer.step(o, DT).length_adjustment for o in observations])


def test_follow_is_the_designed_filter_of_the_estimate_by_numpy(robot):
    """After the start delay, Delta L = sum g_k V_hat[n - k], V_hat from its own
    estimator fed the same samples, the sum by numpy's convolution."""
    stabilizer, parameters = _stabilizer(robot)
    time = np.arange(0.0, 4.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    observations = _observations(robot, wheel)
    found = _adjustments(stabilizer, observations)
    start = round(stabilizer.start_delay / DT)  # the first sample past the delay
    estimator = WheelPathVelocity(
        robot.planar_leg, parameters.design.washout_time, robot.parameters.gravity
    )
    velocity = np.array([estimator.update(o.legs, o.imu, DT) for o in observations[start:]])
    paper = HeadStabilizerParameters.for_robot(robot)
    taps = design_taps(parameters.design, parameters.servo(paper))
    expected = np.convolve(velocity, taps)[: len(velocity)]
    assert np.all(found[:start] == 0.0)
    np.testing.assert_allclose(found[start:], expected, atol=1e-9)


def test_hold_takes_up_a_rise_and_gives_it_back_hand_derived(robot):
    """The wheels rise H = 20 mm in 0.4 s. Hold's Delta L = -T_h / (T_h s + 1) E V with
    E two washouts of T_h: for a step, -H T^3 s^2 / (T s + 1)^3, that is
    Delta L(t) = -H (1 - 2 t / T + t^2 / (2 T^2)) e^(-t / T) after it: the legs take
    up the rise, give it back over T_h, overshoot by 0.18 H at T_h and settle."""
    stabilizer, parameters = _stabilizer(robot, intent="hold")
    time = np.arange(0.0, 20.0, DT)
    ramp = np.clip((time - 1.0) / 0.4, 0.0, 1.0)
    wheel = 0.02 * (3.0 * ramp**2 - 2.0 * ramp**3)
    found = _adjustments(stabilizer, _observations(robot, wheel))
    after = time >= 1.6
    elapsed = (time[after] - 1.2) / parameters.hold_time  # from the rise's middle
    expected = -0.02 * (1.0 - 2.0 * elapsed + 0.5 * elapsed**2) * np.exp(-elapsed)
    assert np.max(np.abs(found[after] - expected)) < 5e-4  # [m]


def test_the_adjustment_stops_at_the_travel_margin(robot):
    """A 300 mm rise, more than the legs can take: Delta L stops at the shortest leg
    plus the margin, less the nominal length."""
    stabilizer, parameters = _stabilizer(robot, intent="hold")
    time = np.arange(0.0, 3.0, DT)
    ramp = np.clip((time - 1.0) / 1.0, 0.0, 1.0)
    found = _adjustments(stabilizer, _observations(robot, 0.3 * (3 * ramp**2 - 2 * ramp**3)))
    shortest = robot.leg_length_range()[0]
    assert found.min() == pytest.approx(shortest + parameters.travel_margin - NOMINAL)


def test_the_adjustment_stops_at_the_travel_margin_below_too(robot):
    """A 300 mm drop: Delta L stops at the longest leg less the margin, less the nominal
    length."""
    stabilizer, parameters = _stabilizer(robot, intent="hold")
    time = np.arange(0.0, 3.0, DT)
    ramp = np.clip((time - 1.0) / 1.0, 0.0, 1.0)
    found = _adjustments(stabilizer, _observations(robot, -0.3 * (3 * ramp**2 - 2 * ramp**3)))
    longest = robot.leg_length_range()[1]
    assert found.max() == pytest.approx(longest - parameters.travel_margin - NOMINAL)


def test_standing_calibrates_and_holds_the_legs(robot):
    """While the robot stands, nothing moves the legs and the bias is learnt."""
    stabilizer, _ = _stabilizer(robot)
    observations = _observations(robot, np.zeros(1500), standing_until=1.2)
    biased = [
        replace(o, imu=ImuReading(o.imu.vertical_specific_force + 0.2, 0.0, 1.0))
        for o in observations
    ]
    found = _adjustments(stabilizer, biased[:1200])
    assert np.all(found == 0.0)
    assert stabilizer._wheels.bias == pytest.approx(0.2, abs=1e-9)


def test_wrong_period_and_intent_are_refused_and_reset_restarts_the_clock(robot):
    stabilizer, _ = _stabilizer(robot)
    observation = _observations(robot, np.zeros(3))[0]
    with pytest.raises(ParameterError, match="sampling time"):
        stabilizer.step(observation, 0.002)
    with pytest.raises(ParameterError, match="sampling time"):
        stabilizer.step(observation, 1.02 * DT)  # allowed within 1%
    assert stabilizer.time == 0.0  # a refused period changes nothing
    stabilizer.step(observation, 0.995 * DT)
    stabilizer.reset()
    stabilizer.step(observation, DT)
    assert stabilizer.time == DT  # the clock restarts at the reset
    with pytest.raises(ParameterError, match="intent must be one of follow, hold"):
        TargetParameters(intent="float")
    parameters = TargetParameters.for_robot(robot)
    parameters = replace(parameters, design=replace(parameters.design, sampling_time=0.002))
    paper = HeadStabilizerParameters.for_robot(robot)
    with pytest.raises(ParameterError, match=r"sampling_time must be the admittance's \(0.001 s\)"):
        TargetStabilizer(robot.planar_leg, parameters, paper, robot.leg_length_range(), 50.0)


@pytest.mark.parametrize("frequency", [0.1, 1.0])
def test_hold_follows_its_model_response_over_a_sine(robot, frequency):
    """Steady state over a sinusoidal wheel path with rigid legs: w + Delta L over w is
    head_response's Z / W without the servo (1 + j omega E G), from the stabilizer's own
    time series (a short hold time, so that the washouts settle within the run)."""
    stabilizer, parameters = _stabilizer(robot, intent="hold", hold_time=1.5)  # not 1 s
    time = np.arange(0.0, 21.0, DT)
    wheel = 0.01 * np.sin(2.0 * math.pi * frequency * np.maximum(time - 1.0, 0.0))
    found = _adjustments(stabilizer, _observations(robot, wheel))
    settled = time > 11.0  # whole periods, 6.7 hold times after the sine starts
    phasor = np.exp(-2j * math.pi * frequency * time[settled])
    ratio = np.mean((wheel + found)[settled] * phasor) / np.mean(wheel[settled] * phasor)
    paper = HeadStabilizerParameters.for_robot(robot)
    model = head_response(parameters, paper, np.array([frequency]))[0]
    expected = model / parameters.servo(paper).response(np.array([frequency]))[0]
    assert abs(ratio - expected) < 0.02


def test_follow_rejoins_its_filter_bumplessly_after_the_travel_guard(robot):
    """For 0.3 s the legs sit 5 mm from their shortest stop (the travel guard blends;
    no joint moves, so V_hat is the unguarded run's): Delta L is kappa times the
    unguarded run's filter output, kappa falling at beta / return_time while the
    guard blends and returning towards 1 at 1 / return_time after (the docstring's law);
    no step of Delta L is larger than the unguarded run's plus its largest value
    times dt / return_time, and 5 return times after the release both runs agree."""
    stabilizer, parameters = _stabilizer(robot)
    time = np.arange(0.0, 4.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    free = _observations(robot, wheel)
    near = robot.planar_leg.inverse_kinematics(robot.leg_length_range()[0] + 0.005, 0.0)
    pinned = LegSensors(*near, 0.0, 0.0, 0.0, 0.0, 0.0)
    guarded = [
        replace(o, legs=(pinned, pinned)) if 1.5 <= t < 1.8 else o
        for t, o in zip(time, free, strict=True)
    ]
    unguarded = _adjustments(stabilizer, free)
    stabilizer.reset()
    found = _adjustments(stabilizer, guarded)
    guard = TravelGuard(parameters.guard, robot.leg_length_range(), 1.0)
    rate = DT / parameters.return_time
    share = np.ones(len(time))
    kappa = 1.0
    for k, observation in enumerate(guarded):
        if k * DT + DT > stabilizer.start_delay:
            length = robot.planar_leg.leg_length(observation.legs[0].knee_angle)
            blend, _ = guard.update((length, length), (0.0, 0.0), (), DT)
            kappa = kappa * (1.0 - blend * rate) if blend > 0.0 else kappa + (1.0 - kappa) * rate
        share[k] = kappa
    assert share.min() < 0.2  # the guard engaged
    np.testing.assert_allclose(found, share * unguarded, atol=1e-12)
    steps = np.abs(np.diff(found))
    assert steps.max() <= np.abs(np.diff(unguarded)).max() + np.abs(unguarded).max() * rate
    after = time > time[np.argmin(share)] + 5 * parameters.return_time
    assert np.abs(found - unguarded)[after].max() < 0.01 * np.abs(unguarded).max()


@pytest.mark.parametrize("intent", ["follow", "hold"])
def test_the_legs_track_the_nominal_length_plus_the_adjustment_at_its_rate(robot, intent):
    """Each period the torques are the baseline's (the stiff height controller,
    admittance off) tracking L_d + Delta L at L_d's rate plus Delta L's change over dt,
    Delta L the stabilizer's own output, fed the same sensors."""
    stabilizer, _ = _stabilizer(robot, intent=intent)
    paper = HeadStabilizerParameters.for_robot(robot, admittance_enabled=False)
    baseline = HeadStabilizer(robot.planar_leg, paper)
    time = np.arange(0.0, 2.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    previous, moved = 0.0, False
    for observation in _observations(robot, wheel):
        command = stabilizer.step(observation, DT)
        adjustment = command.length_adjustment
        rate = (adjustment - previous) / DT
        expected = baseline.track(observation, DT, NOMINAL + adjustment, rate)
        np.testing.assert_allclose(command.knee_torque, expected.knee_torque, atol=1e-9)
        np.testing.assert_allclose(command.hip_torque, expected.hip_torque, atol=1e-9)
        moved |= abs(adjustment) > 1e-3 and abs(rate) > 1e-3
        previous = adjustment
    assert moved


def test_the_design_for_a_robot_scales_the_terrains_speeds_by_sqrt_s(robot, upkie):
    """DIABLO (s = 1): the balanced design of the written spectrum; Upkie (r = 0.05 of
    0.0935 m): of the spectrum with each speed times sqrt(s), by hand, and the travel
    margin times s."""
    from wbr_dyn.control.wiener_target import TargetDesign, TerrainSpectrum

    written = TerrainSpectrum()
    assert TargetParameters.for_robot(robot).design == TargetDesign.balanced(written)
    s = 0.05 / 0.0935
    speeds = tuple(math.sqrt(s) * u for u in written.speeds)
    small = TargetParameters.for_robot(upkie)
    assert small.design == TargetDesign.balanced(replace(written, speeds=speeds))
    assert small.travel_margin == pytest.approx(s * TargetParameters.travel_margin, rel=1e-12)


def test_the_follow_intents_head_response_is_the_wiener_targets(robot):
    """``follow``: T (1 + j omega E G) of ``wiener_target.target_response`` with the taps
    its design gives; ``hold``'s differs."""
    from wbr_dyn.control.wiener_target import target_response

    paper = HeadStabilizerParameters.for_robot(robot)
    frequency = np.array([0.2, 1.0, 3.0])
    for intent in ("follow", "hold"):
        parameters = TargetParameters.for_robot(robot, intent=intent)
        servo = parameters.servo(paper)
        taps = design_taps(parameters.design, servo)
        found = head_response(parameters, paper, frequency)
        expected = target_response(parameters.design, servo, taps, frequency)
        if intent == "follow":
            np.testing.assert_allclose(found, expected, rtol=1e-12)
        else:
            assert np.abs(found - expected).max() > 1e-3


def test_follow_holds_its_filter_in_the_air_and_tells_its_estimator_of_flight(robot):
    """Airborne for the first 50 ms after the start delay and for 0.2 s later on: the
    estimator is told of each airborne sample, the filter's history advances on the
    ground samples alone (numpy's convolution of their V_hat), and in the air Delta L
    holds the last ground sample's output, 0 before the first."""
    stabilizer, parameters = _stabilizer(robot)
    time = np.arange(0.0, 3.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    observations = _observations(robot, wheel)
    clock = np.cumsum(np.full(len(time), DT))  # the stabilizer's, a sum of dt
    start = int(np.argmax(clock > stabilizer.start_delay))  # the first sample past the delay
    air = np.zeros(len(time), dtype=bool)
    air[start : start + 50] = True
    air[(time >= 1.5) & (time < 1.7)] = True
    observations = [replace(o, airborne=bool(a)) for o, a in zip(observations, air, strict=True)]
    found = _adjustments(stabilizer, observations)
    estimator = WheelPathVelocity(
        robot.planar_leg, parameters.design.washout_time, robot.parameters.gravity
    )
    velocity = np.array(
        [estimator.update(o.legs, o.imu, DT, o.airborne) for o in observations[start:]]
    )
    paper = HeadStabilizerParameters.for_robot(robot)
    taps = design_taps(parameters.design, parameters.servo(paper))
    ground = ~air[start:]
    filtered = np.convolve(velocity[ground], taps)[: ground.sum()]
    last = np.cumsum(ground) - 1  # the last ground sample so far, -1 before the first
    expected = np.where(last >= 0, filtered[np.maximum(last, 0)], 0.0)
    assert np.all(found[:start] == 0.0)
    np.testing.assert_allclose(found[start:], expected, atol=1e-9)
    assert np.ptp(found[(time >= 1.5) & (time < 1.7)]) == 0.0  # held through the spell


def test_an_impact_lets_delta_l_down_for_the_impact_time_then_it_follows_again(robot):
    """One sample's knee torque loads a wheel past 6 static loads: for the 0.5 s that
    follow, Delta L decays as Delta L (1 - dt / T_r) each period, by hand, the filter
    emptied; after them it follows the wheels again (and no longer decays so)."""
    stabilizer, parameters = _stabilizer(robot)
    time = np.arange(0.0, 3.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    observations = _observations(robot, wheel)
    hit = round(1.5 / DT)
    left, right = observations[hit].legs
    observations[hit] = replace(observations[hit], legs=(replace(left, knee_torque=-80.0), right))
    found = _adjustments(stabilizer, observations)
    assert (
        stabilizer.step(observations[hit], DT).normal_force_z[0]
        > 6.0 * 0.5 * robot.parameters.weight
    )
    assert abs(found[hit]) > 1e-4
    decay = 1.0 - DT / parameters.return_time
    window = round(parameters.impact_time / DT)
    np.testing.assert_allclose(
        found[hit + 1 : hit + window], found[hit] * decay ** np.arange(1, window), rtol=1e-9
    )
    after = found[hit + window + 50 : hit + window + 300]
    assert np.max(np.abs(after - found[hit] * decay ** np.arange(window + 50, window + 300))) > 1e-4


@pytest.mark.parametrize(("share", "off"), [(0.0, True), (1e-3, False)])
def test_impact_share_0_turns_impacts_off_and_a_threshold_under_1_n_acts(robot, share, off):
    """impact_share 0: no impact ever, Delta L the designed filter's (as without one);
    a threshold of 1e-3 static loads (under 1 N): every sample is an impact (each wheel
    carries its 29 N), and Delta L never leaves 0."""
    stabilizer, _ = _stabilizer(robot, impact_share=share)
    reference, _ = _stabilizer(robot, impact_share=1e6)  # no wheel load reaches it
    time = np.arange(0.0, 2.0, DT)
    wheel = 0.02 * np.sin(2.0 * math.pi * 0.8 * np.maximum(time - 0.6, 0.0)) ** 2
    observations = _observations(robot, wheel)
    found = _adjustments(stabilizer, observations)
    if off:
        np.testing.assert_array_equal(found, _adjustments(reference, observations))
        assert np.max(np.abs(found)) > 1e-3
    else:
        assert np.all(found == 0.0)


@pytest.mark.parametrize("impact_damping", [False, True])
def test_hold_lets_delta_l_down_at_the_guards_blend_near_an_end_stop(robot, impact_damping):
    """Hold takes up a 20 mm rise; then both legs read 20 mm from their longest: each
    period the travel guard blends (a TravelGuard fed the same lengths and rates, no
    normal forces), Delta L falls by beta dt / T_r of itself, by hand. The target gives
    its guard no normal forces, so its impact damper, if on, never acts."""
    guard_parameters = replace(
        TargetParameters.for_robot(robot).guard, impact_damping=impact_damping
    )
    stabilizer, parameters = _stabilizer(robot, intent="hold", guard=guard_parameters)
    time = np.arange(0.0, 3.0, DT)
    wheel = 0.02 * np.clip((time - 0.6) / 0.4, 0.0, 1.0)
    observations = _observations(robot, wheel)
    longest = robot.leg_length_range()[1]
    q1, q2 = robot.planar_leg.inverse_kinematics(longest - 0.02, 0.0)
    near = LegSensors(q1, q2, 0.0, 0.0, 0.0, 0.0, 0.0)
    late = time >= 2.0
    observations = [
        replace(o, legs=(near, near)) if is_late else o
        for o, is_late in zip(observations, late, strict=True)
    ]
    found = _adjustments(stabilizer, observations)
    guard = TravelGuard(parameters.guard, robot.leg_length_range(), 0.5 * robot.parameters.weight)
    clock = np.cumsum(np.full(len(time), DT))
    blended = 0
    for k in np.flatnonzero(clock > stabilizer.start_delay):
        sensors = observations[k].legs[0]
        length, rate = robot.planar_leg.leg_length_and_rate(
            sensors.knee_angle, sensors.knee_velocity
        )
        blend, _ = guard.update([length, length], [rate, rate], (), DT)
        if blend > 0.0:
            assert late[k]
            expected = found[k - 1] * (1.0 - blend * DT / parameters.return_time)
            assert found[k] == pytest.approx(expected, rel=1e-12)
            blended += 1
    assert blended > 500 and abs(found[round(2.0 / DT) - 1]) > 5e-3
