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
``compile`` times the kernels' first compile (a fresh numba cache, in a
process of its own) and their load from the cache in a second process.
"""

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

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
    """[us per step] of the physics, the API calls, controller, sensors and the rest."""
    simulation, steps = _simulation(name, simulator, compiled)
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


def _timed_pass(name: str, simulator: str, compiled: bool = False) -> dict[str, object]:
    """One full run, timed around its steps, with the physics inside it."""
    simulation, steps = _simulation(name, simulator, compiled)
    start = time.perf_counter()
    for _ in range(steps):
        simulation.step()
    wall = time.perf_counter() - start
    entry = {
        "ground_shape": simulation.backend.ground_kind,
        "steps": steps,
        "wall": wall,
        "physics": simulation.physics_seconds,
        "time_step": simulation.parameters.world.time_step,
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


# The kernels' first step, timed in a process of its own.
_FIRST_STEP = """
import time
from wbr_dyn.control.controller import Observation
from wbr_dyn.control.registry import make_controller
from wbr_dyn.model.robot_model import load_robot_model
controller = make_controller("admittance", load_robot_model())
start = time.perf_counter()
from sim.compiled.compiled_controller import CompiledController
compiled = CompiledController(controller)
zeros = (0.0,) * 6
standing = Observation(zeros, zeros, zeros, (0.0, 0.0, 0.0, 1.0), zeros[:3], (0.0, 0.0, 9.81))
compiled.step(standing, 1e-3)
print(time.perf_counter() - start)
"""


def _compile_times() -> dict[str, float]:
    """[s] numba's import and the kernels' first step: compiled afresh, then from the cache."""
    with tempfile.TemporaryDirectory() as cache:
        environment = {**os.environ, "NUMBA_CACHE_DIR": cache}
        times = [
            float(
                subprocess.run(
                    [sys.executable, "-c", _FIRST_STEP],
                    env=environment,
                    capture_output=True,
                    text=True,
                    check=True,
                ).stdout
            )
            for _ in range(2)
        ]
    return {"first_compile_s": times[0], "cached_s": times[1]}
