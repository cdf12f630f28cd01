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
"""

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


def _simulation(name: str, simulator: str) -> tuple[Simulation, int]:
    overrides = {"world.simulator": simulator}
    if name == "flat":
        overrides["scenario.duration"] = 8.0
    robot, terrain, params = prepare_run(name, CONTROLLER, overrides)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    return Simulation(robot, terrain, params, CONTROLLER), steps


def _breakdown(name: str, simulator: str) -> dict[str, float]:
    """[us per step] of the physics, the API calls, controller, sensors and the rest."""
    simulation, steps = _simulation(name, simulator)
    totals = dict.fromkeys(("controller", "sensors", "api"), 0.0)
    simulation.controller.step = _timed(simulation.controller.step, totals, "controller")
    simulation.sensors.read = _timed(simulation.sensors.read, totals, "sensors")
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


def _timed_pass(name: str, simulator: str) -> dict[str, object]:
    """One full run, timed around its steps, with the physics inside it."""
    simulation, steps = _simulation(name, simulator)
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
    results: dict[str, object] = {}
    for name in TERRAINS:
        passes: dict[str, list] = {simulator: [] for simulator in SIMULATORS}
        for _ in range(PASSES):
            for simulator in SIMULATORS:
                passes[simulator].append(_timed_pass(name, simulator))
        entry: dict[str, object] = {
            simulator: _summary(passes[simulator], _breakdown(name, simulator))
            for simulator in SIMULATORS
        }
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
    }
    return results
