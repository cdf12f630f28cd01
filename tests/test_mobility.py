"""Curbs within the friction limit, with and without the balance's push, in both engines;
the statuses of runs that do not drive or meet a wall.

DIABLO's quasi-static curb limit with mu = 1 is 2.74 cm
(``tests/test_obstacle_limits.py``); 2 cm is 73% of it.
"""

import math

import pytest

from sim.runner import run
from wbr_dyn.terrain.kinds import StepTerrain

CURB = StepTerrain(step_height=0.02, top_length=0.5)
NO_PUSH = {"controller.balance.push.enabled": False}


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_without_the_push_the_lqr_stalls_at_a_2_cm_curb_at_0_2_m_s(simulator):
    log = run(CURB, "baseline", {"scenario.speed": 0.2, "world.simulator": simulator, **NO_PUSH})
    assert log.status == "stalled"
    wheels = log["wheel_position"][-1]
    assert 0.5 * (wheels[0] + wheels[3]) < CURB.start  # held at the edge


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
def test_the_push_climbs_a_2_cm_curb_at_0_2_m_s(simulator, robot):
    """On by default."""
    log = run(CURB, "baseline", {"scenario.speed": 0.2, "world.simulator": simulator})
    assert log.status == "completed"
    assert log["push_refusal"].max() == 0.0
    # the push rose to the quasi-static torque of the curb, W sqrt(2 r h - h^2)
    weight, radius, height = robot.parameters.total_mass * 9.81, 0.0935, 0.02
    needed = weight * math.sqrt(2.0 * radius * height - height**2)
    assert log["push_torque"].max() > 0.8 * needed


def test_a_run_never_told_to_drive_completes():
    log = run("flat", "baseline", {"scenario.duration": 1.0})  # the drive starts at 1.5 s
    assert log.status == "completed"


def test_a_wall_stalls_the_robot_without_a_fall():
    wall = StepTerrain(step_height=0.25, top_length=0.5)
    log = run(wall, "baseline", {"scenario.speed": 0.2})
    assert log.status == "stalled"
