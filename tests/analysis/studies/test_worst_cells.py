"""A short form of the stress matrix's worst cells (``studies/robustness.toml``),
every shipped controller: none may fall inside the robustness envelope.

The cells are the mildest in which a shipped controller fell before the soft
suspensions protected themselves (``wbr_dyn.control.travel_guard``): a 4 cm
curb under one wheel, a 4 cm deep, 20 cm long pothole and a 5 cm drop-off at
0.5 m/s, and a 5 cm curb at 0.5 m/s and a 3 cm one at 1 m/s, the envelope's
corners. The terrains are the matrix's; the short form drives 0.3 m past their end, and
tops the 5 cm and the fast curb at 0.3 m.
"""

import pytest

from sim.runner import run
from wbr_dyn.control.registry import controller_names
from wbr_dyn.control.shipped_controllers import RECOMMENDED
from wbr_dyn.control.travel_guard import TravelGuardParameters
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.terrain.kinds import LedgeTerrain, StepTerrain

SHIPPED = controller_names()  # every registered one: the shipped controllers here
CELLS = {
    "curb-4cm-one-wheel": (StepTerrain(step_height=0.04, side="left"), 0.5),
    "pothole-4cm-20cm": (StepTerrain(step_height=-0.04, top_length=0.2), 0.5),
    "drop-off-5cm": (LedgeTerrain(ledge_height=-0.05, run_out=0.3), 0.5),
    "curb-5cm": (StepTerrain(step_height=0.05, top_length=0.3), 0.5),
    "curb-3cm-fast": (StepTerrain(step_height=0.03, top_length=0.3), 1.0),
}
SHORT = {"scenario.run_out": 0.3}
UPRIGHT = ("completed", "stopped-short", "stalled")


def test_the_recommended_controller_is_in_the_matrix():
    assert RECOMMENDED in SHIPPED


@pytest.mark.parametrize("cell", CELLS)
@pytest.mark.parametrize("controller", SHIPPED)
def test_no_fall_in_the_worst_cells_of_the_envelope(controller, cell):
    terrain, speed = CELLS[cell]
    log = run(terrain, controller, {**SHORT, "scenario.speed": speed})
    assert log.status in UPRIGHT, f"{controller} {log.status} on {cell} at {speed} m/s"


def test_the_travel_guard_keeps_the_recommended_suspensions_legs_off_their_end_stop():
    """A 4 cm curb under one wheel with the guard off: the soft legs run to their end
    stop (within a millimetre of it). With the guard on, the legs stiffen (the spring's
    blend past a quarter) and stay further from the stop than the guard's hard margin.
    The balance's push off: where the curb stops the wheel it holds the legs too, and
    the guard is measured alone."""
    terrain, speed = CELLS["curb-4cm-one-wheel"]
    overrides = {**SHORT, "scenario.speed": speed, "controller.balance.push.enabled": False}
    robot = load_robot_model()
    shortest, longest = robot.leg_length_range()

    def margin(log) -> float:  # [m] the nearest any leg came to an end stop
        lengths = log["leg_length"]
        return float(min(lengths.min() - shortest, longest - lengths.max()))

    guarded = run(terrain, RECOMMENDED, overrides, robot)
    assert guarded.status in UPRIGHT
    assert guarded["stiff_blend"].max() > 0.25
    assert margin(guarded) > TravelGuardParameters().hard_margin
    unguarded = run(
        terrain,
        RECOMMENDED,
        {**overrides, "controller.skyhook.settings.guard.enabled": False},
        robot,
    )
    assert abs(margin(unguarded)) < 1e-3


def test_the_hold_intent_on_a_curb_under_one_wheel_with_noise_seed_1():
    """The full cell of the stress matrix, not its short form, in which the hold fell
    before its travel guard: its legs drift long with the calibration's error while it
    drives, and the roll levelling's offset took the outer one to its end stop at the
    edge. With the guard, Delta L returns as a leg nears its stop, and it stays up."""
    terrain = StepTerrain(step_height=0.02, side="left")
    log = run(terrain, "wiener-hold", {"scenario.speed": 0.2, "scenario.seed": 1})
    assert log.status in UPRIGHT, f"wiener-hold {log.status}"
