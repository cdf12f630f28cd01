"""Closed-loop speed per terrain in both engines, measured side by side.

Each paper terrain (and flat ground) is run in full with the admittance
controller (the full stack: estimator, detector, admittance, balance) in
PyBullet and in MuJoCo, the engines interleaved pass by pass, ``PASSES``
times each; the figures are the fastest pass's, with the median pass's
real-time factor beside. ``mujoco_over_pybullet`` is the ratio of the two
engines' closed-loop steps per second on the same terrain, in the same run.

A further, instrumented pass of each splits a step: the engine's own step
(``physics_us``), its API calls around it (the state, the torques, the
contacts and the wheel axles through the simulator interface:
``api_us``), the controller's step and the sensor model (each timed
around its call; the timers add well under a microsecond each), and the
rest (the runner's glue: the IMU's kinematics, the scenario, the log row).
``bare_ratio`` is the best closed-loop ratio any Python stack could reach
on this terrain: both engines' physics and API calls alone, what a control
step costing nothing would leave.

Each engine's entry is the Python path's (``world.compiled`` false); beside it,
``compiled`` holds the same figures with the sensor model and the controller's step
compiled as one call (``sim.compiled``; its ``controller_us`` holds both, its
``sensors_us`` is 0), its passes interleaved with the Python path's, and
``compiled_over_python`` the ratio of their closed-loop steps per second.
In MuJoCo the compiled path runs whole chunks of steps in one kernel
(``sim.compiled.mujoco_loop``), with no Python per step to time: its split is the
loop's run against the physics alone, the same run's torques replayed on a fresh
world (``_loop_breakdown``); ``loop`` says which loop a pass ran. ``compile`` times a
MuJoCo run's start to the end of its first step, each in a process of its own: compiled
with a fresh numba cache, compiled again from that cache, and on the Python path.
"""

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

import mujoco
import numpy as np

from sim.backends.mujoco_backend import MujocoBackend
from sim.runner import Simulation
from sim.scenario import prepare_run
from sim.world_parameters import SIMULATORS

TERRAINS = ("flat", "slope", "rugged", "sine")
CONTROLLER = "admittance"
PASSES = 3  # timed full runs per terrain and engine
API_CALLS = ("state", "contacts", "wheel_centres", "step")  # the backend's, per step


def _timed(function: Callable, totals: dict[str, float], key: str) -> Callable:
    def wrapper(*args: object) -> object:
        start = time.perf_counter()
        result = function(*args)
        totals[key] += time.perf_counter() - start
        return result

    return wrapper


def _simulation(name: str, simulator: str, compiled: bool = False) -> tuple[Simulation, int]:
    overrides: dict[str, object] = {"world.simulator": simulator, "world.compiled": compiled}
    if name == "flat":
        overrides["scenario.duration"] = 8.0
    robot, terrain, params = prepare_run(name, CONTROLLER, overrides)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    return Simulation(robot, terrain, params, CONTROLLER), steps


def _breakdown(name: str, simulator: str, compiled: bool = False) -> dict[str, float]:
    """[us per step] of the physics, the API calls, controller, sensors and the rest.

    A run in the compiled loop (``sim.compiled.mujoco_loop``) has no Python per step to
    time: :func:`_loop_breakdown` splits it.
    """
    simulation, steps = _simulation(name, simulator, compiled)
    if simulation._loop is not None:
        return _loop_breakdown(simulation, steps, name, simulator)
    totals = dict.fromkeys(("controller", "sensors", "api"), 0.0)
    compiled = simulation._compiled
    if compiled is None:
        simulation.controller.step = _timed(simulation.controller.step, totals, "controller")
        simulation.sensors.read = _timed(simulation.sensors.read, totals, "sensors")
    else:  # one call: the sensor model's share is in the controller's
        compiled.sense_and_step = _timed(compiled.sense_and_step, totals, "controller")
    backend = simulation.backend
    for call in API_CALLS:
        setattr(backend, call, _timed(getattr(backend, call), totals, "api"))
    start = time.perf_counter()
    for _ in range(steps):
        simulation.step()
    wall = time.perf_counter() - start
    physics = simulation.physics_seconds
    simulation.close()
    api = totals["api"] - physics  # the engine's step is inside the timed backend.step
    rest = wall - physics - api - totals["controller"] - totals["sensors"]
    per_step = 1e6 / steps
    return {
        "step_us": wall * per_step,
        "physics_us": physics * per_step,
        "api_us": api * per_step,
        "controller_us": totals["controller"] * per_step,
        "sensors_us": totals["sensors"] * per_step,
        "rest_us": rest * per_step,
        "api_share": api / wall,
    }


def _loop_breakdown(
    simulation: Simulation, steps: int, name: str, simulator: str
) -> dict[str, float]:
    """The compiled loop's step against the physics alone.

    The loop's run, timed whole; then the same run's torques replayed on a fresh world
    (the same start, no controller: the same trajectory, bit for bit), each
    ``mj_step2`` and ``mj_step1`` timed as the backend times them. The rest is the
    kernels' (the state, the IMU, the sensors, the controller, the contacts, the row) and
    the loop's Python per chunk.
    """
    start = time.perf_counter()
    rows = simulation.run_steps(steps)
    wall = time.perf_counter() - start
    torques = rows[:, simulation.columns("joint_torques")]
    replay, _ = _simulation(name, simulator, True)
    backend = replay.backend
    assert isinstance(backend, MujocoBackend)
    model, data = backend.model, backend.data
    physics = 0.0
    for row in torques:
        data.ctrl[:] = row
        begin = time.perf_counter()
        mujoco.mj_step2(model, data)
        middle = time.perf_counter()
        mujoco.mj_step1(model, data)
        physics += middle - begin + time.perf_counter() - middle
    if not np.array_equal(data.qpos, simulation.backend.data.qpos):  # type: ignore[attr-defined]
        raise AssertionError(f"the replay of {name} in {simulator} left the loop's trajectory")
    per_step = 1e6 / len(rows)
    return {
        "step_us": wall * per_step,
        "physics_us": physics * per_step,
        "api_us": 0.0,
        "controller_us": (wall - physics) * per_step,
        "sensors_us": 0.0,
        "rest_us": 0.0,
        "api_share": 0.0,
    }


def _timed_pass(name: str, simulator: str, compiled: bool = False) -> dict[str, object]:
    """One full run, timed around its steps, with the physics inside it."""
    simulation, steps = _simulation(name, simulator, compiled)
    start = time.perf_counter()
    simulation.run_steps(steps)
    wall = time.perf_counter() - start
    entry = {
        "ground_shape": simulation.backend.ground_kind,
        "steps": steps,
        "wall": wall,
        "physics": simulation.physics_seconds,
        "time_step": simulation.parameters.world.time_step,
        "loop": "python" if simulation.python_loop_reason else "compiled",
    }
    simulation.close()
    return entry


def _summary(passes: list[dict[str, object]], split: dict[str, float]) -> dict[str, object]:
    passes = sorted(passes, key=lambda run: run["wall"])
    best, median = passes[0], passes[len(passes) // 2]
    steps, wall, physics = best["steps"], best["wall"], best["physics"]
    closed = steps / wall
    return {
        "ground_shape": best["ground_shape"],
        "loop": best["loop"],
        "steps": steps,
        "passes": len(passes),
        "closed_loop_steps_per_second": closed,
        "real_time_factor": closed * best["time_step"],
        "median_real_time_factor": steps / median["wall"] * best["time_step"],
        "physics_share": physics / wall,
        "instrumented_pass": split,
    }


def run() -> dict[str, object]:
    """Per terrain and engine: the best and the median of ``PASSES`` full runs, a split;
    per terrain the MuJoCo / PyBullet ratio of closed-loop steps per second.

    The machine's speed drifts (runs an hour apart differ by 40%): the passes of the
    two engines alternate, so a drift reaches both.
    """
    results: dict[str, object] = {"compile": _compile_times()}
    for name in TERRAINS:
        paths = [(simulator, compiled) for simulator in SIMULATORS for compiled in (False, True)]
        passes: dict[tuple[str, bool], list] = {path: [] for path in paths}
        for _ in range(PASSES):
            for simulator, compiled in paths:
                passes[simulator, compiled].append(_timed_pass(name, simulator, compiled))
        entry: dict[str, object] = {}
        for simulator in SIMULATORS:
            python = _summary(passes[simulator, False], _breakdown(name, simulator))
            compiled = _summary(passes[simulator, True], _breakdown(name, simulator, True))
            python["compiled"] = compiled
            python["compiled_over_python"] = (
                compiled["closed_loop_steps_per_second"] / python["closed_loop_steps_per_second"]
            )
            entry[simulator] = python
        pybullet, mujoco = entry["pybullet"], entry["mujoco"]
        entry["mujoco_over_pybullet"] = (
            mujoco["closed_loop_steps_per_second"] / pybullet["closed_loop_steps_per_second"]
        )
        a, b = pybullet["instrumented_pass"], mujoco["instrumented_pass"]
        entry["bare_ratio"] = (a["physics_us"] + a["api_us"]) / (b["physics_us"] + b["api_us"])
        results[name] = entry
    results["targets"] = {
        "mujoco_over_pybullet": 2.0,
        "api_share": 0.2,
        "real_time_factor": 10.0,
        # issue 34: the compiled closed loop, the full shipped stack
        "compiled_real_time_factor": {"mujoco": 50.0, "pybullet": 25.0},
    }
    return results


# A run's start to the end of its first step, in a process of its own (the robot loaded):
# the world's build, numba's import and the kernels' compile or load when compiled.
_FIRST_STEP = """
import sys, time
from sim.runner import Simulation
from sim.scenario import prepare_run
overrides = {"world.simulator": "mujoco", "world.compiled": sys.argv[1] == "1"}
robot, terrain, params = prepare_run("flat", "admittance", overrides)
start = time.perf_counter()
Simulation(robot, terrain, params, "admittance").run_steps(1)
print(time.perf_counter() - start)
"""


def _compile_times() -> dict[str, float]:
    """[s] a MuJoCo run's start to its first step: compiled afresh, from the cache, Python."""

    def first_step(compiled: bool, environment: dict[str, str]) -> float:
        command = [sys.executable, "-c", _FIRST_STEP, "1" if compiled else "0"]
        done = subprocess.run(command, env=environment, capture_output=True, text=True, check=True)
        return float(done.stdout)

    with tempfile.TemporaryDirectory() as cache:
        environment = {**os.environ, "NUMBA_CACHE_DIR": cache}
        fresh, cached = first_step(True, environment), first_step(True, environment)
        python = first_step(False, environment)
    return {"first_compile_s": fresh, "cached_s": cached, "python_s": python}
