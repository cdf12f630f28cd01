"""Closed-loop speed per terrain, against the same scene's bare physics.

Each paper terrain (and flat ground) is run in full with the admittance
controller, ``PASSES`` times; the figures are the fastest pass's, with the
median pass's real-time factor beside. ``bare_steps_per_second`` counts only the time inside
``stepSimulation`` during that run (the same scene, the same contacts), so
``ratio_to_bare`` is the share of the step the physics takes: 1 - ratio is
the overhead of sensing, control and logging. Targets (issue): at least 10x
real time, and a ratio of at least 0.75.

A second, instrumented pass of each run splits the overhead: the
controller's step and the sensor model, each timed around its call (the
timers add well under a microsecond), and the rest (PyBullet queries,
contacts, the log row). Half-way through it, on the terrain, the PyBullet
calls no closed loop can do without (joint states, base pose and velocity
for the IMU, the torque command, the contacts for the ground truth) are
timed on their own, repeated in place: ``api_floor_us``. The best ratio any
controller could reach in this stack, with a control step that cost
nothing, is ``physics / (physics + api_floor)``: ``best_possible_ratio``.
"""

import time
import timeit
from collections.abc import Callable

import pybullet as p

from sim.runner import Simulation
from sim.scenario import prepare_run

_FLOOR_REPEATS = 2000


def _api_floor(simulation: Simulation) -> float:
    """[us] of one step's indispensable PyBullet calls, in the current scene."""
    bullet = simulation.world.robot
    client, body = bullet.client, bullet.body_id
    joints = [bullet.joint_index[name] for name in simulation.robot.joint_names()]
    torques = [0.0] * len(joints)

    def calls() -> None:
        p.getJointStates(body, joints, physicsClientId=client)
        p.getBasePositionAndOrientation(body, physicsClientId=client)
        p.getBaseVelocity(body, physicsClientId=client)
        p.setJointMotorControlArray(
            body, joints, p.TORQUE_CONTROL, forces=torques, physicsClientId=client
        )
        p.getContactPoints(body, physicsClientId=client)

    best = min(timeit.repeat(calls, number=_FLOOR_REPEATS, repeat=3))
    # The commands are overwritten by the next step's; nothing was stepped.
    return best / _FLOOR_REPEATS * 1e6


TERRAINS = ("flat", "slope", "rugged", "sine")
CONTROLLER = "admittance"  # the full stack: estimator, detector, admittance, balance
PASSES = 3  # timed full runs per terrain


def _timed(function: Callable, totals: dict[str, float], key: str) -> Callable:
    def wrapper(*args: object) -> object:
        start = time.perf_counter()
        result = function(*args)
        totals[key] += time.perf_counter() - start
        return result

    return wrapper


def _breakdown(name: str, overrides: dict[str, object]) -> dict[str, float]:
    """[us per step] of the controller, the sensors, the rest and the API floor."""
    robot, terrain, params = prepare_run(name, CONTROLLER, overrides)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params, CONTROLLER)
    totals = {"controller": 0.0, "sensors": 0.0}
    simulation.controller.step = _timed(simulation.controller.step, totals, "controller")
    simulation.sensors.read = _timed(simulation.sensors.read, totals, "sensors")
    wall = 0.0
    floor = 0.0
    for k in range(steps):
        start = time.perf_counter()
        simulation.step()
        wall += time.perf_counter() - start
        if k == steps // 2:
            floor = _api_floor(simulation)
    physics = simulation.physics_seconds
    simulation.close()
    rest = wall - physics - totals["controller"] - totals["sensors"]
    physics_us = physics / steps * 1e6
    return {
        "physics_us": physics_us,
        "controller_us": totals["controller"] / steps * 1e6,
        "sensors_us": totals["sensors"] / steps * 1e6,
        "rest_us": rest / steps * 1e6,
        "api_floor_us": floor,
        "best_possible_ratio": physics_us / (physics_us + floor),
    }


def _timed_pass(name: str, overrides: dict[str, object]) -> dict[str, object]:
    """One full run, timed around each step, with the physics inside it."""
    robot, terrain, params = prepare_run(name, CONTROLLER, overrides)
    steps = round(params.scenario.duration_for(terrain) / params.world.time_step)
    simulation = Simulation(robot, terrain, params, CONTROLLER)
    start = time.perf_counter()
    for _ in range(steps):
        simulation.step()
    wall = time.perf_counter() - start
    physics = simulation.physics_seconds
    shape = simulation.world.ground_shape
    simulation.close()
    return {
        "ground_shape": shape,
        "steps": steps,
        "wall": wall,
        "physics": physics,
        "time_step": params.world.time_step,
    }


def run() -> dict[str, object]:
    """Per terrain: the best and the median of ``PASSES`` full runs, and a breakdown.

    The machine's speed drifts (runs an hour apart differ by 40%): the best
    pass is what the code can do, the median what a user sees.
    """
    results: dict[str, object] = {}
    for name in TERRAINS:
        overrides = {"scenario.duration": 8.0} if name == "flat" else {}
        passes = sorted(
            (_timed_pass(name, overrides) for _ in range(PASSES)), key=lambda run: run["wall"]
        )
        best, median = passes[0], passes[len(passes) // 2]
        steps, wall, physics = best["steps"], best["wall"], best["physics"]
        closed = steps / wall
        results[name] = {
            "ground_shape": best["ground_shape"],
            "steps": steps,
            "passes": PASSES,
            "closed_loop_steps_per_second": closed,
            "real_time_factor": closed * best["time_step"],
            "median_real_time_factor": steps / median["wall"] * best["time_step"],
            "bare_steps_per_second": steps / physics,
            "ratio_to_bare": physics / wall,
            "overhead_us_per_step": (wall - physics) / steps * 1e6,
            "instrumented_pass": _breakdown(name, overrides),
        }
    results["targets"] = {"real_time_factor": 10.0, "ratio_to_bare": 0.75}
    return results
