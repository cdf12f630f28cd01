"""The compiled MuJoCo loop against the runner's per-step loop (the reference).

The same run both ways, the compiled controller in each (``world.compiled``), the loop's
rows against the rows :meth:`~sim.runner.Simulation.step` gives: bit for bit, through
every way the loop hands back to Python (a wheel's contacts overflowing its sensor, the
terrain asked about the body, a fall, a divergence, Ctrl-C). Against the Python
controllers, ``test_compiled_controller`` holds them within 1e-9.
"""

import math

import numpy as np
import pytest

from sim.backends import mujoco_model
from sim.backends.mujoco_backend import MujocoBackend
from sim.compiled import loop_kernel
from sim.compiled.mujoco_loop import CHUNK, MujocoLoop, unsupported
from sim.runner import Simulation
from sim.scenario import prepare_run
from wbr_dyn.control.shipped_controllers import SHIPPED as SHIPPED_CONTROLLERS
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.terrain.kinds import StepTerrain

pytestmark = pytest.mark.simulation

SHIPPED = [name for name, *_ in SHIPPED_CONTROLLERS]


def _simulation(terrain, controller, overrides):
    robot, terrain, params = prepare_run(
        terrain, controller, {"world.simulator": "mujoco", "world.compiled": True, **overrides}
    )
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    return Simulation(robot, terrain, params, controller), steps


def _both(terrain, controller, overrides, progress=None):
    """(per-step rows, loop rows, the per-step simulation, the loop's), run to the end."""
    stepped, steps = _simulation(terrain, controller, overrides)
    assert stepped._loop is not None
    stepped._loop = None
    looped, _ = _simulation(terrain, controller, overrides)
    return stepped.run_steps(steps), looped.run_steps(steps, progress), stepped, looped


def _assert_same_run(stepped_rows, looped_rows, stepped, looped):
    np.testing.assert_array_equal(looped_rows, stepped_rows)
    assert (looped.status, looped.arrived) == (stepped.status, stepped.arrived)
    assert (looped.time, looped.steps) == (stepped.time, stepped.steps)


@pytest.mark.parametrize("controller", SHIPPED)
def test_the_loop_gives_the_per_step_rows_bit_for_bit_over_2_s_of_rugged_ground(controller):
    stepped_rows, looped_rows, stepped, looped = _both(
        "rugged", controller, {"scenario.duration": 2.0}
    )
    assert len(looped_rows) == 2000 > CHUNK
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


def test_an_arrival_ends_the_loop_on_the_step_the_per_step_loop_ends():
    stepped_rows, looped_rows, stepped, looped = _both(
        "flat", "baseline", {"scenario.extra_time": 10.0}
    )
    assert looped.arrived and looped.status == "completed"
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


def test_contacts_past_the_sensor_s_slots_are_read_from_python_and_agree(monkeypatch):
    """One slot per wheel: where a wheel meets rugged ground's blocks at two points (from
    about 4.2 s on), its contacts overflow the sensor."""
    monkeypatch.setattr(mujoco_model, "CONTACT_SLOTS", 1)
    reads = []
    read = MujocoBackend._read_contacts

    def counted(backend):
        reads.append(1)
        return read(backend)

    stepped_rows, _, stepped, _ = _both("rugged", "admittance", {"scenario.duration": 5.0})
    monkeypatch.setattr(MujocoBackend, "_read_contacts", counted)
    looped, steps = _simulation("rugged", "admittance", {"scenario.duration": 5.0})
    looped_rows = looped.run_steps(steps)
    assert 0 < len(reads) < steps  # only the steps that overflowed
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


def test_the_terrain_is_asked_when_the_body_is_below_the_highest_ground(monkeypatch):
    """A 0.6 m wall far ahead: the body is below its top all along, never down."""
    wall = StepTerrain(step_height=0.6, top_length=0.5, start=5.0)
    asked = []
    below = Simulation._body_below_ground

    def counted(simulation, *arguments):
        asked.append(1)
        return below(simulation, *arguments)

    monkeypatch.setattr(Simulation, "_body_below_ground", counted)
    stepped_rows, looped_rows, stepped, looped = _both(wall, "baseline", {"scenario.duration": 1.0})
    assert len(asked) == 2 * 100  # every 10th of 1000 steps, in each loop
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


@pytest.mark.parametrize(
    ("drop_height", "max_pitch"),
    [(0.3, 0.02), (2.0, 3.0)],
    ids=["pitched-over", "body-down"],
)
def test_a_fall_ends_the_loop_on_the_per_step_loop_s_step(drop_height, max_pitch):
    stepped_rows, looped_rows, stepped, looped = _both(
        "rugged",
        "admittance",
        {"scenario.drop_height": drop_height, "scenario.max_pitch": max_pitch},
    )
    assert looped.status == "fell"
    pitch = abs(looped_rows[-1, looped.columns("pitch")][0])
    assert (pitch > max_pitch) == (max_pitch < 1.0)  # the pitch, else the body down
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


def test_a_state_not_finite_ends_the_run_as_diverged_with_no_row(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo's warning of the bad state goes to MUJOCO_LOG.TXT
    stepped, steps = _simulation("flat", "baseline", {"scenario.duration": 1.0})
    looped, _ = _simulation("flat", "baseline", {"scenario.duration": 1.0})
    stepped._loop = None
    for simulation in (stepped, looped):
        simulation.backend.data.qvel[0] = math.nan
    rows = stepped.run_steps(steps), looped.run_steps(steps)
    assert stepped.status == looped.status == "diverged"
    assert len(rows[0]) == len(rows[1]) == 0


def test_ctrl_c_ends_the_loop_as_interrupted_and_keeps_the_chunks_run():
    def interrupt(done, steps):
        if done > CHUNK:
            raise KeyboardInterrupt

    looped, steps = _simulation("rugged", "admittance", {"scenario.duration": 2.0})
    rows = looped.run_steps(steps, interrupt)
    assert looped.status == "interrupted"
    assert len(rows) == 2 * CHUNK
    stepped, _ = _simulation("rugged", "admittance", {"scenario.duration": 2.0})
    stepped._loop = None
    np.testing.assert_array_equal(rows, stepped.run_steps(steps)[: 2 * CHUNK])


@pytest.mark.parametrize(
    "disturbance",
    [
        {"scenario.push_force": "30,-40,10", "scenario.push_start": 0.5,
         "scenario.push_duration": 0.2},
        {"scenario.lift_height": 0.05, "scenario.lift_start": 0.3, "scenario.lift_rise_time": 0.3,
         "scenario.lift_hold_time": 0.2},
    ],
    ids=["push", "lift"],
)  # fmt: skip
def test_a_push_and_the_lifting_hand_act_in_the_loop_as_in_the_per_step_loop(disturbance):
    """A shove across a chunk's end; the hand takes hold, lifts, sets down and lets go."""
    stepped_rows, looped_rows, stepped, looped = _both(
        "rugged", "admittance", {"scenario.duration": 1.5, **disturbance}
    )
    assert looped.python_loop_reason == ""
    velocity = looped_rows[:, looped.columns("head_velocity")]
    assert np.abs(velocity[:, 1]).max() > 0.01 or np.abs(velocity[:, 2]).max() > 0.05
    _assert_same_run(stepped_rows, looped_rows, stepped, looped)


def test_runs_the_loop_cannot_take_keep_the_per_step_loop_and_say_why():
    bullet, _ = _simulation("flat", "baseline", {"world.simulator": "pybullet"})
    assert bullet.python_loop_reason == "pybullet is called from Python every step"
    python, _ = _simulation("flat", "baseline", {"world.compiled": False})
    assert python.python_loop_reason == "world.compiled is false"
    assert unsupported(python.controller, python.backend) == "the controller's step is not compiled"
    with pytest.raises(ParameterError, match=r"^no compiled loop: the controller's step is not"):
        MujocoLoop(python.controller, python.backend, python.sensors, None)  # type: ignore[arg-type]


def test_the_contact_sensors_read_as_mujoco_s_contact_list_to_the_bit():
    """5 s of rugged ground, step by step: each wheel's contact sensor, summed by the
    loop's kernel, against MujocoBackend's sums over MuJoCo's contact list and constraint
    forces (the per-step loop's), through one and two contacts a wheel."""
    simulation, steps = _simulation("rugged", "admittance", {"scenario.duration": 5.0})
    loop, simulation._loop = simulation._loop, None
    sensed = np.zeros(loop_kernel.CONTACTS_WIDTH)
    data = simulation.backend.data
    sensor = simulation.backend.model.sensor_adr[
        simulation.backend.model.sensor(mujoco_model.contact_sensor("left")).id
    ]
    most = 0
    for _ in range(steps):
        simulation.step()
        assert loop_kernel.sensed_contacts(data.sensordata, loop._links, sensed)
        normal, touch, force, point = simulation.backend.contacts()
        assert sensed.tolist() == [*normal, *touch, *force, *point]
        most = max(most, int(data.sensordata[sensor]))
    assert most == 2


def test_the_contact_sensor_s_slots_are_the_loop_kernel_s():
    simulation, _ = _simulation("flat", "baseline", {})
    model = simulation.backend.model
    sensor = model.sensor(mujoco_model.contact_sensor("left"))
    assert mujoco_model.CONTACT_SLOT_WIDTH == loop_kernel.SLOT_WIDTH
    assert int(sensor.dim[0]) == mujoco_model.CONTACT_SLOTS * loop_kernel.SLOT_WIDTH
