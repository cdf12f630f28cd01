"""Closed-loop speed per terrain, against the same scene's bare physics.

Each paper terrain (and flat ground) is run in full with the admittance
controller. ``bare_steps_per_second`` counts only the time inside
``stepSimulation`` during that run (the same scene, the same contacts), so
``ratio_to_bare`` is the share of the step the physics takes: 1 - ratio is
the overhead of sensing, control and logging. Targets (issue): at least 10x
real time, and a ratio of at least 0.75.

A second, instrumented pass of each run splits the overhead: the
controller's step and the sensor model, each timed around its call (the
timers add well under a microsecond), and the rest (PyBullet queries,
contacts, the log row).
"""

import time
from collections.abc import Callable

from sim.runner import Simulation
from sim.scenario import prepare_run

TERRAINS = ("flat", "slope", "rugged", "sine")


def _timed(function: Callable, totals: dict[str, float], key: str) -> Callable:
    def wrapper(*args: object) -> object:
        start = time.perf_counter()
        result = function(*args)
        totals[key] += time.perf_counter() - start
        return result

    return wrapper


def _breakdown(name: str, overrides: dict[str, object]) -> dict[str, float]:
    """[us per step] of the controller, the sensors and the rest, in a timed pass."""
    robot, terrain, params = prepare_run(name, "admittance", overrides)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params)
    totals = {"controller": 0.0, "sensors": 0.0}
    simulation.controller.step = _timed(simulation.controller.step, totals, "controller")
    simulation.sensors.read = _timed(simulation.sensors.read, totals, "sensors")
    start = time.perf_counter()
    for _ in range(steps):
        simulation.step()
    wall = time.perf_counter() - start
    physics = simulation.physics_seconds
    simulation.close()
    rest = wall - physics - totals["controller"] - totals["sensors"]
    return {
        "physics_us": physics / steps * 1e6,
        "controller_us": totals["controller"] / steps * 1e6,
        "sensors_us": totals["sensors"] / steps * 1e6,
        "rest_us": rest / steps * 1e6,
    }


def run() -> dict[str, object]:
    results: dict[str, object] = {}
    for name in TERRAINS:
        overrides = {"scenario.duration": 8.0} if name == "flat" else {}
        robot, terrain, params = prepare_run(name, "admittance", overrides)
        steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
        simulation = Simulation(robot, terrain, params)
        start = time.perf_counter()
        for _ in range(steps):
            simulation.step()
        wall = time.perf_counter() - start
        physics = simulation.physics_seconds
        shape = simulation.world.ground_shape
        simulation.close()
        closed = steps / wall
        results[name] = {
            "ground_shape": shape,
            "steps": steps,
            "closed_loop_steps_per_second": closed,
            "real_time_factor": closed * params.world.time_step,
            "bare_steps_per_second": steps / physics,
            "ratio_to_bare": physics / wall,
            "overhead_us_per_step": (wall - physics) / steps * 1e6,
            "instrumented_pass": _breakdown(name, overrides),
        }
    results["targets"] = {"real_time_factor": 10.0, "ratio_to_bare": 0.75}
    return results
