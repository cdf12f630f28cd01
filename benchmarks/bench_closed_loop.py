"""Closed-loop speed per terrain, against the same scene's bare physics.

Each paper terrain (and flat ground) is run in full with the admittance
controller. ``bare_steps_per_second`` counts only the time inside
``stepSimulation`` during that run (the same scene, the same contacts), so
``ratio_to_bare`` is the share of the step the physics takes: 1 - ratio is
the overhead of sensing, control and logging. Targets (issue): at least 10x
real time, and a ratio of at least 0.75.
"""

import time

from sim.runner import Simulation
from sim.scenario import prepare_run

TERRAINS = ("flat", "slope", "rugged", "sine")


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
        }
    results["targets"] = {"real_time_factor": 10.0, "ratio_to_bare": 0.75}
    return results
