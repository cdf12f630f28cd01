"""The wheel's normal force estimate (leg + wheel inertia) and the airborne mode."""

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from sim.fault_scenarios import scenario
from sim.runner import run
from wbr_dyn.control.airborne import AirborneMonitor, AirborneParameters, hanging_torques
from wbr_dyn.control.balance_controller import BalanceOutput
from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.estimation.contact_detection import ContactDetectionParameters
from wbr_dyn.estimation.contact_force_estimator import ForceEstimatorParameters
from wbr_dyn.estimation.force_contact_detection import ForceContactParameters
from wbr_dyn.estimation.leg_sensing import LegSensing
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.leg_weight import LegWeight
from wbr_dyn.model.planar_leg import PlanarLeg
from wbr_dyn.model.static_stance import balanced_stance

DT = 0.001


@pytest.mark.parametrize("leg_length", [0.14, 0.2, 0.26])
def test_standing_the_estimate_is_pinocchios_contact_force(robot, leg_length):
    """Static stance from the full model: N = contact force within the leg links' weight."""
    stance = balanced_stance(robot, leg_length)
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    q1, q2 = robot.leg_configuration(stance.q, "left")
    hip, knee, wheel = stance.joint_torques["left"]
    sensing = HeadStabilizerParameters.for_robot(robot).leg_sensing(robot.planar_leg)
    imu = ImuReading(robot.parameters.gravity, rotation[2, 0], rotation[2, 2])
    for _ in range(3):
        sensing.sense(LegSensors(q1, q2, 0.0, 0.0, hip, knee, wheel), imu, DT)
    contact = stance.contact_forces["left"][2]
    tolerance = robot.parameters.leg_mass * robot.parameters.gravity
    assert sensing.normal_force_z == pytest.approx(contact, abs=tolerance)
    assert sensing.force_on_ground


@pytest.mark.parametrize("leg_length", [0.14, 0.2, 0.26])
def test_standing_with_the_legs_links_the_estimate_is_pinocchios_contact_force(robot, leg_length):
    """Given the leg's links, N takes their weight off (the paper's estimator left as it is,
    without ``leg_weight``): Pinocchio's static contact force to 1e-6 of the weight."""
    stance = balanced_stance(robot, leg_length)
    rotation = pin.Quaternion(stance.q[3:7]).toRotationMatrix()
    q1, q2 = robot.leg_configuration(stance.q, "left")
    hip, knee, wheel = stance.joint_torques["left"]
    parameters = HeadStabilizerParameters.for_robot(robot)
    assert not parameters.estimator.leg_weight
    sensing = parameters.leg_sensing(robot.planar_leg, LegWeight(robot, "left"))
    imu = ImuReading(robot.parameters.gravity, rotation[2, 0], rotation[2, 2])
    for _ in range(3):
        sensing.sense(LegSensors(q1, q2, 0.0, 0.0, hip, knee, wheel), imu, DT)
    contact = stance.contact_forces["left"][2]
    assert sensing.normal_force_z == pytest.approx(contact, abs=1e-6 * robot.parameters.weight)
    without = (
        sensing.estimator.support_force_z
        + robot.parameters.wheel_mass * imu.vertical_specific_force
    )
    assert abs(without - contact) > 1e-3 * robot.parameters.weight  # the paper's massless legs


def test_in_the_air_the_estimate_is_zero_whatever_the_leg_does(robot):
    """A massless leg swinging a point-mass wheel under a hanging body (hand-derived).

    The leg's force on the axle is f = m_w (a_w - g) (world vertical: the body is
    held still, s_z = g); the joint torques are J^T f; N must read 0.
    """
    leg, params = robot.planar_leg, robot.parameters
    m_w, g = params.wheel_mass, params.gravity
    sensing = HeadStabilizerParameters.for_robot(robot).leg_sensing(leg)
    imu = ImuReading(g, 0.0, 1.0)
    normals = []
    for k in range(400):
        t = k * DT
        # knee swinging at 3 Hz, hip following: the wheel accelerates in both axes
        q1 = -0.7 + 0.1 * math.sin(2 * math.pi * 3 * t)
        q2 = 1.4 + 0.2 * math.sin(2 * math.pi * 3 * t)
        dq1 = 0.1 * 2 * math.pi * 3 * math.cos(2 * math.pi * 3 * t)
        dq2 = 0.2 * 2 * math.pi * 3 * math.cos(2 * math.pi * 3 * t)
        ddq1 = -0.1 * (2 * math.pi * 3) ** 2 * math.sin(2 * math.pi * 3 * t)
        ddq2 = -0.2 * (2 * math.pi * 3) ** 2 * math.sin(2 * math.pi * 3 * t)
        a_x, a_z = leg.wheel_acceleration(q1, q2, dq1, dq2, ddq1, ddq2)
        f_x, f_z = m_w * a_x, m_w * (a_z + g)  # leg on axle: accelerates it, holds it up
        j11, j12, j21, j22 = leg.jacobian(q1, q2)
        hip, knee = j11 * f_x + j21 * f_z, j12 * f_x + j22 * f_z
        sensing.sense(LegSensors(q1, q2, dq1, dq2, hip, knee, 0.0), imu, DT)
        normals.append(sensing.normal_force_z)
    # Backward differences lag the true acceleration by half a step: O(m_w a dt w).
    assert np.max(np.abs(normals[5:])) < 2.0
    assert not sensing.force_on_ground


def test_airborne_enters_after_both_wheels_are_off_for_lift_off_time_and_leaves_at_a_touchdown():
    dt = 0.001  # [s]
    monitor = AirborneMonitor(AirborneParameters(lift_off_time=0.003))
    assert monitor.airborne is False
    assert monitor.update((False, True), dt) == "" and monitor.airborne is False  # one: a curb
    assert monitor.update((False, False), dt) == ""  # 1 ms of the 3 ms
    assert monitor.update((False, False), dt) == ""  # 2 ms
    assert monitor.update((True, False), dt) == ""  # an unloading, not a flight: starts over
    assert monitor.update((False, False), dt) == "" and monitor.update((False, False), dt) == ""
    assert monitor.update((False, False), dt) == "lift-off" and monitor.airborne is True  # 3 ms
    assert monitor.update((False, False), dt) == ""
    assert monitor.update((True, False), dt) == "touchdown" and monitor.airborne is False
    # after a touchdown the wait starts over: one step off is not a flight
    assert monitor.update((False, False), dt) == "" and monitor.airborne is False
    monitor.update((False, False), dt)
    monitor.reset()  # on the ground, the wait from zero
    assert monitor.airborne is False and monitor.update((False, False), dt) == ""
    at_once = AirborneMonitor(AirborneParameters(lift_off_time=0.0))
    assert at_once.update((False, False), dt) == "lift-off"
    off = AirborneMonitor(AirborneParameters(enabled=False))
    assert off.update((False, False), 1.0) == "" and not off.airborne


@pytest.mark.parametrize("name", ["wheel_damping", "lift_off_time"])
def test_airborne_parameters_refuse_a_negative_value_by_its_name(name):
    with pytest.raises(ParameterError, match=rf"^{name} must be"):
        AirborneParameters(**{name: -0.1})


def test_hanging_torques_brake_the_wheels_and_hold_the_legs_under_the_hips(robot):
    last = BalanceOutput((1.0, 1.0), (5.0, 5.0), (0.01, -0.01), 0.1, 0.2, 0.3, 0.4)
    last = dataclasses.replace(last, position=0.5, speed_command=0.6)
    under = LegSensors(-0.7, 1.4, 0.0, 0.0, 0.0, 0.0, 0.0)  # q1 = -q2 / 2: straight below
    forward = LegSensors(-0.6, 1.4, 0.5, 0.0, 0.0, 0.0, 0.0)  # and swinging at 0.5 rad/s
    out = hanging_torques(AirborneParameters(wheel_damping=0.5), robot.planar_leg,
                          (under, forward), (10.0, -4.0), (30.0, 2.0), last)  # fmt: skip
    assert out.wheel_torque == pytest.approx((-5.0, 2.0))
    assert out.hip_torque[0] == pytest.approx(0.0)
    assert out.hip_torque[1] == pytest.approx(-30.0 * 0.1 - 2.0 * 0.5)  # PD: -k angle - d rate
    assert out.leg_length_offset == (0.0, 0.0)
    # the balance's own figures pass through for its log
    assert (out.lean, out.pitch, out.speed, out.lean_rate) == (0.1, 0.2, 0.3, 0.4)
    assert (out.position, out.speed_command) == (0.5, 0.6)


@pytest.mark.simulation
@pytest.mark.parametrize("name", ["picked-up", "platform", "dropped"])
def test_lifted_set_down_or_dropped_the_robot_lands_on_still_wheels(robot, name):
    entry = scenario(name)
    log = run(entry.terrain, "admittance", entry.overrides)
    assert log.status == "completed"
    airborne = np.ravel(log["airborne"]) > 0.5
    truly_off = log["contact_true"].max(axis=1) < 0.5
    # The mode covers the flight past its first lift_off_time (the wait for a flight).
    off_since = np.cumsum(truly_off) * (log.time[1] - log.time[0])
    wait = AirborneParameters().lift_off_time
    assert np.mean(airborne[truly_off & (off_since > wait + 0.005)]) > 0.9
    wheels = list(robot.wheel_columns())
    # No runaway (unbraked, they spin up to their 100 rad/s limit): the brake
    # takes the spin the lift-off left to below 2 rad/s within 0.3 s.
    speeds = np.abs(log["joint_velocities"][:, wheels]).max(axis=1)
    assert np.max(speeds[truly_off]) < 20.0
    off = np.flatnonzero(truly_off)
    segments = np.split(off, np.flatnonzero(np.diff(off) > 1) + 1)
    flight = max(segments, key=len)  # the lift or the fall, not the bounces of the landing
    settled = flight[log.time[flight] > log.time[flight[0]] + 0.3]
    if name == "dropped":  # a 10 cm fall lasts 0.14 s: nothing to settle
        assert settled.size == 0
    else:
        assert settled.size > 0 and np.max(speeds[settled]) < 2.0
    # No jump of the leg reference at touchdown: nominal in the air, and the
    # admittance restarts from rest. (At lift-off it drops its Delta L: the paper's reset.)
    touchdowns = np.flatnonzero(airborne[:-1] & ~airborne[1:]) + 1
    assert touchdowns.size >= 1
    steps = np.abs(np.diff(log["leg_length_reference"], axis=0))
    for k in touchdowns:
        assert np.max(steps[k - 5 : k + 20]) < 1e-3
    assert np.max(np.abs(log["pitch"])) < 0.1


# A hand-checkable leg: DIABLO-like links, standing bent (q2 = 1.2 rad, far from the
# straight leg's singularity), joint torques zero so the support through the leg is 0.
HAND_LEG = PlanarLeg(0.14, 0.14)
G = 9.81  # [m/s^2]
IMMEDIATE = ForceContactParameters(filter_cutoff=0.0, off_confirm_time=0.0, on_confirm_time=0.0)


def _hand_sensing(force_contact=IMMEDIATE, **options):
    return LegSensing(
        HAND_LEG,
        ForceEstimatorParameters(mass=20.0),
        ContactDetectionParameters(),
        force_contact,
        **options,
    )


def _still(q2=1.2, dq1=0.0, dq2=0.0):
    return LegSensors(0.3, q2, dq1, dq2, 0.0, 0.0, 0.0)


def test_table_i_gates_the_admittance_unless_the_force_detector_is_asked_for():
    """A leg at rest (Table I: on the ground) carrying no force (the force detector: off):
    by default the verdict returned is Table I's, and the force detector's when asked."""
    table = _hand_sensing()
    force = _hand_sensing(use_force_detector=True)
    for _ in range(30):
        on_table, _ = table.sense(_still(), ImuReading(G), DT)
        on_force, _ = force.sense(_still(), ImuReading(G), DT)
    assert on_table and not table.force_on_ground
    assert not on_force and not force.force_on_ground


def test_the_normal_force_adds_the_wheels_weight_and_meets_the_given_thresholds():
    """N = P + m_w (s_z + a_z): no support and a still wheel of 2 kg, N = 2 g = 19.62 N,
    above an off threshold of 10 N (on the ground), below the default 25 N."""
    low = ForceContactParameters(
        off_force=10.0, on_force=15.0, filter_cutoff=0.0, wheel_mass=2.0, off_confirm_time=0.0
    )
    sensing = _hand_sensing(low)
    for _ in range(100):
        sensing.sense(_still(), ImuReading(G), DT)
    assert sensing.normal_force_z == pytest.approx(2.0 * G, rel=1e-12)
    assert sensing.force_on_ground
    default = _hand_sensing(ForceContactParameters(wheel_mass=2.0, off_confirm_time=0.0))
    for _ in range(100):
        default.sense(_still(), ImuReading(G), DT)
    assert not default.force_on_ground


def test_asked_for_the_force_detector_returns_its_verdict_on_the_ground_too():
    """The same still 2 kg wheel, 2 g = 19.62 N above an off threshold of 10 N: on the
    ground by the force detector, which ``sense`` returns when asked for it."""
    low = ForceContactParameters(
        off_force=10.0, on_force=15.0, filter_cutoff=0.0, wheel_mass=2.0, off_confirm_time=0.0
    )
    sensing = _hand_sensing(low, use_force_detector=True)
    for _ in range(100):
        on_ground, _ = sensing.sense(_still(), ImuReading(G), DT)
    assert on_ground is True


def test_reset_forgets_the_normal_force_and_stands_on_the_ground():
    sensing = _hand_sensing(ForceContactParameters(filter_cutoff=0.0, wheel_mass=2.0))
    for _ in range(10):
        sensing.sense(_still(), ImuReading(G), DT)
    assert sensing.normal_force_z != 0.0 and not sensing.force_on_ground
    sensing.reset()
    assert sensing.normal_force_z == 0.0 and sensing.force_on_ground is True


def test_the_wheels_acceleration_uses_backward_differences_and_none_at_the_first_sample():
    """First sample: no previous velocity, so no joint acceleration; a still leg's
    a_z is 0. Next: ddq = (dq - dq_prev) / dt in the planar leg's eq. (4)."""
    sensing = _hand_sensing()
    _, first = sensing.sense(_still(), ImuReading(G), DT)
    assert first == 0.0
    _, second = sensing.sense(_still(dq1=0.5, dq2=-0.8), ImuReading(G), DT)
    expected = HAND_LEG.wheel_acceleration(0.3, 1.2, 0.5, -0.8, 0.5 / DT, -0.8 / DT)[1]
    assert second == pytest.approx(expected, rel=1e-12) and abs(second) > 1.0


def test_a_non_finite_joint_sample_gives_a_zero_acceleration_not_nan():
    sensing = _hand_sensing()
    sensing.sense(_still(), ImuReading(G), DT)
    on_ground, a_z = sensing.sense(_still(dq1=math.nan), ImuReading(G), DT)
    assert a_z == 0.0 and on_ground


def test_a_singular_leg_holds_the_last_normal_force():
    """The estimator cannot invert a straight leg (q2 = 0): the normal force keeps its last
    valid value, though the accelerometer changed."""
    sensing = _hand_sensing(ForceContactParameters(filter_cutoff=0.0, wheel_mass=2.0))
    sensing.sense(_still(), ImuReading(G), DT)
    held = sensing.normal_force_z
    sensing.sense(_still(q2=0.0), ImuReading(G + 5.0), DT)
    assert not sensing.estimator.valid
    assert sensing.normal_force_z == held


def test_an_estimator_that_subtracts_the_leg_weight_gets_the_legs_links(robot):
    """Still joints, no torque: the support through the leg is minus the links' own
    weight held at the joints (Pinocchio's gravity torques, model.leg_weight)."""
    weight = LegWeight(robot, "left")
    sensing = LegSensing(
        robot.planar_leg,
        ForceEstimatorParameters(mass=robot.parameters.supported_mass, leg_weight=True),
        ContactDetectionParameters(),
        IMMEDIATE,
        leg_weight=weight,
    )
    q1, q2 = 0.3, 1.2
    sensing.sense(LegSensors(q1, q2, 0.0, 0.0, 0.0, 0.0, 0.0), ImuReading(G), DT)
    hip, knee = weight.torques(q1, q2, 0.0, 1.0)
    _, f_z = robot.planar_leg.solve_jacobian_transpose(q1, q2, -hip, -knee)
    assert sensing.estimator.valid
    assert sensing.estimator.support_force_z == pytest.approx(-f_z, rel=1e-9)
    assert abs(f_z) > 0.5
