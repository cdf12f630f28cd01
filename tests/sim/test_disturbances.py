"""Scenario disturbances: a push on the body, a lifting hand, a drop."""

import numpy as np
import pytest

from sim.runner import run
from sim.scenario import ScenarioParameters
from sim.world_parameters import SIMULATORS
from wbr_dyn.exceptions import ParameterError

STANDING = {"scenario.speed": 0.0}


def test_lift_profile_is_smooth_up_hold_down():
    scenario = ScenarioParameters(
        lift_height=0.1, lift_start=1.0, lift_rise_time=0.5, lift_hold_time=1.0
    )
    assert scenario.lift_at(0.9) is None
    assert scenario.lift_at(1.0) == pytest.approx((0.0, 0.0))
    assert scenario.lift_at(1.25) == pytest.approx((0.0, 0.05))
    assert scenario.lift_at(2.0) == pytest.approx((0.0, 0.1))
    assert scenario.lift_at(2.75) == pytest.approx((0.0, 0.05))
    assert scenario.lift_at(3.1) is None


def test_the_hand_carries_forward_and_sets_down_on_a_platform():
    scenario = ScenarioParameters(
        lift_height=0.1,
        lift_start=1.0,
        lift_rise_time=0.5,
        lift_hold_time=1.0,
        lift_forward=0.8,
        lift_set_down_height=0.04,
    )
    assert scenario.lift_at(1.5) == pytest.approx((0.0, 0.1))
    assert scenario.lift_at(2.0) == pytest.approx((0.4, 0.1))  # half-way, half the hold
    assert scenario.lift_at(2.5) == pytest.approx((0.8, 0.1))
    assert scenario.lift_at(2.75) == pytest.approx((0.8, 0.07))
    assert scenario.lift_at(3.0) == pytest.approx((0.8, 0.04))
    with pytest.raises(ParameterError, match="set_down"):
        ScenarioParameters(lift_height=0.1, lift_set_down_height=0.2)


def test_push_window():
    scenario = ScenarioParameters(push_force=(50.0, 0.0, 0.0), push_start=2.0, push_duration=0.2)
    assert scenario.push_at(1.99) is None
    assert scenario.push_at(2.1) == (50.0, 0.0, 0.0)
    assert scenario.push_at(2.2) is None
    with pytest.raises(ParameterError, match="push_force"):
        ScenarioParameters(push_force=(1.0, float("nan"), 0.0))


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_forward_push_moves_the_robot_and_it_recovers(simulator):
    push = {
        "scenario.push_force": "50,0,0",
        "scenario.push_start": 2.0,
        "scenario.push_duration": 0.2,
    }
    engine = {"world.simulator": simulator}
    log = run("flat", "baseline", {**STANDING, "scenario.duration": 8.0, **push, **engine})
    quiet = run("flat", "baseline", {**STANDING, "scenario.duration": 2.4, **engine})
    assert log.status == "completed"
    during = (log.time > 2.0) & (log.time < 2.4)
    still = np.max(np.abs(quiet["head_velocity"][quiet.time > 2.0, 0]))
    assert np.max(log["head_velocity"][during, 0]) > still + 0.2
    # The position loop brings it back to where it stood.
    assert abs(log["head_velocity"][-1, 0]) < 0.03
    start = log["head_position"][log.time < 2.0, 0].mean()
    assert abs(log["head_position"][-1, 0] - start) < 0.05


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_hand_lifts_the_robot_off_the_ground(simulator):
    lift = {"scenario.lift_height": 0.12, "scenario.lift_start": 2.0, "scenario.duration": 3.4}
    log = run("flat", "baseline", {**STANDING, **lift, "world.simulator": simulator})
    held = (log.time > 2.6) & (log.time < 3.4)
    before = log["head_position"][(log.time > 1.5) & (log.time < 2.0), 2].mean()
    assert log["head_position"][held, 2].mean() == pytest.approx(before + 0.12, abs=0.02)
    assert log["contact_true"][held].max() == 0.0  # both wheels in the air


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_drop_starts_above_the_ground(simulator):
    drop = {"scenario.drop_height": 0.1, "scenario.duration": 0.1, "world.simulator": simulator}
    log = run("flat", "baseline", {**STANDING, **drop})
    assert log["contact_true"][:20].max() == 0.0
    assert log["head_position"][0, 2] > 0.38
