"""Curbs just under and over DIABLO's friction limit, with the balance's push, in both
engines; the LQR alone at a curb; the statuses of runs that do not drive or meet a wall.

DIABLO's quasi-static curb limit with mu = 1 is 2.74 cm
(``tests/wbr_dyn/model/test_obstacle_limits.py``): 2.5 cm is 91% of it, 5 cm 183% (the engines
climb more than the quasi-static limit: MuJoCo climbs 4 cm).
"""

import math

import pytest

from sim.runner import run
from sim.scenario import ScenarioParameters
from wbr_dyn.control.curb_push import REFUSALS
from wbr_dyn.terrain.kinds import SlopeTerrain, StepTerrain

SLOW = {"scenario.speed": 0.2}


def _curb(height):
    return StepTerrain(step_height=height, top_length=0.5)


def test_without_the_push_the_lqr_stalls_at_a_1_cm_curb_at_0_2_m_s():
    log = run(_curb(0.01), "baseline", {**SLOW, "controller.balance.push.enabled": False})
    assert log.status == "stalled"
    wheels = log["wheel_position"][-1]
    assert 0.5 * (wheels[0] + wheels[3]) < 1.0  # held at the edge


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_the_push_climbs_a_curb_just_under_the_limit(simulator, robot):
    log = run(_curb(0.025), "baseline", {**SLOW, "world.simulator": simulator})
    assert log.status == "completed"
    assert log["push_refusal"].max() == 0.0
    # the push rose to the quasi-static torque of the curb, W sqrt(2 r h - h^2)
    weight, radius, height = robot.parameters.total_mass * 9.81, 0.0935, 0.025
    needed = weight * math.sqrt(2.0 * radius * height - height**2)
    assert log["push_torque"].max() > 0.8 * needed


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_the_push_refuses_a_curb_over_the_limit_and_stands(simulator):
    log = run(_curb(0.05), "baseline", {**SLOW, "world.simulator": simulator})
    assert log.status == "stalled"
    assert log["push_refusal"].max() in REFUSALS.values()
    assert abs(log["pitch"]).max() < 0.1  # no fall, no rocking


def test_a_body_heavier_than_the_model_at_a_curb_past_the_limit_does_not_fall():
    """A payload of 30% of the body link's mass the controller does not know of, at a 3 cm curb
    (1.1x the limit): the push stops on the torque the wheels apply and the lean they hold,
    not on the model's mass, so the robot either climbs or stands, level."""
    log = run(_curb(0.03), "baseline", {**SLOW, "world.payload_share": 0.3})
    assert log.status in ("completed", "stalled")
    assert abs(log["pitch"]).max() < 0.1


def test_a_run_never_told_to_drive_completes():
    log = run("flat", "baseline", {"scenario.duration": 1.0})  # the drive starts at 1.5 s
    assert log.status == "completed"


def test_a_wall_stalls_the_robot_without_a_fall():
    log = run(_curb(0.25), "baseline", SLOW)
    assert log.status == "stalled"


def test_with_extra_time_a_drive_ends_on_arrival_and_no_further():
    overrides = {"scenario.speed": 1.0, "scenario.extra_time": 5.0}
    terrain = _curb(0.01)
    log = run(terrain, "baseline", overrides)
    axle_x = 0.5 * (log["wheel_position"][:, 0] + log["wheel_position"][:, 3])
    arrival = terrain.length + 0.5  # scenario.run_out's default
    assert log.status == "completed"
    assert axle_x[-1] > arrival >= axle_x[-2]  # the step it arrived, not a step later
    # well before its longest: the drive at 1 m/s plus the 5 s to spare
    assert log["time"][-1] < ScenarioParameters(speed=1.0, extra_time=5.0).duration_for(terrain)


def test_with_extra_time_a_run_held_at_a_wall_lasts_its_drive_and_the_extra_time():
    terrain = _curb(0.25)
    log = run(terrain, "baseline", {**SLOW, "scenario.extra_time": 2.0})
    drive = ScenarioParameters(speed=0.2).duration_for(terrain)
    assert log.status == "stalled"
    assert log["time"][-1] == pytest.approx(drive + 2.0, abs=2e-3)


@pytest.mark.simulation
def test_upkie_holding_its_head_up_a_15_deg_ramp_keeps_its_hips_off_their_stops(upkie):
    """wiener-hold keeps the head's world height by shortening the legs up the ramp; over
    the knee's range alone Upkie's hips (+-1.26 rad) met their stops and the body pitched
    over. Within the standing range they keep clear of the stops."""
    from wbr_dyn.model.standing_range import HIP_MARGIN
    from wbr_dyn.terrain.kinds import SlopeTerrain

    ramp = SlopeTerrain(angle=0.2618, ramp_length=0.5, top_length=0.5)
    log = run(ramp, "wiener-hold", {"scenario.speed": 0.5}, robot=upkie)
    assert log.status == "completed"
    lower, upper = upkie.parameters.hip_lower, upkie.parameters.hip_upper
    for side in ("left", "right"):
        leg = upkie.legs[side]
        q1 = leg.hip_sign * log["joint_positions"][:, upkie.columns(side)[0]] + leg.hip_offset
        assert q1.min() > lower + 0.5 * HIP_MARGIN and q1.max() < upper - 0.5 * HIP_MARGIN


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_up_and_down_a_long_20_deg_ramp_at_1_m_s_the_push_holds_the_grade(simulator, robot):
    """The LQR holds a grade only through its position error (about 10 N m/m at rest), and
    falls behind up a 20 deg ramp: 2 m long, it climbs at 0.67 m/s of the 1 m/s asked and
    the run ends short. Off pace, the push takes the torque the ground resists with, which
    on the ramp is the robot's weight along it: W r sin(alpha), hand-derived, up the ramp
    and (braking, ahead of its reference) by the end of the way down."""
    angle = math.radians(20.0)
    terrain = SlopeTerrain(angle=angle, ramp_length=2.0)
    log = run(terrain, "baseline", {"scenario.speed": 1.0, "world.simulator": simulator})
    assert log.status == "completed"
    grade = robot.parameters.weight * robot.parameters.wheel_radius * math.sin(angle)
    wheels = log["wheel_position"]
    axle_x = 0.5 * (wheels[:, 0] + wheels[:, 3])
    climbing = (axle_x > 2.2) & (axle_x < 2.8)  # the ramp rises from 1 to 3 m
    # and falls from 4 to 6 m: the push brakes once the robot is lag_threshold ahead
    descending = (axle_x > 5.65) & (axle_x < 5.95)
    resistance, push = log["resistance_torque"], log["push_torque"]
    assert resistance[climbing] == pytest.approx(grade, rel=0.03)
    assert push[climbing] == pytest.approx(grade, rel=0.03)
    assert resistance[descending] == pytest.approx(-grade, rel=0.05)
    assert push[descending] == pytest.approx(-grade, rel=0.05)
