"""Per-step cost of the whole height channel, both legs (issue target: 20 us median).

Each step is timed alone with perf_counter_ns over a replayed sequence of
observations that exercises every stage (on the ground, admittance active),
the paper's channel with and without the admittance and the target
stabilizer with either intent (its 2000-tap filter included), side by side.
"""

import math
import statistics
import time
from dataclasses import replace

from wbr_dyn import load_robot_model
from wbr_dyn.control import design_rules
from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerObservation,
    HeadStabilizerParameters,
)
from wbr_dyn.control.target_stabilizer import INTENTS, TargetParameters, TargetStabilizer
from wbr_dyn.estimation.readings import ImuReading, LegSensors

STEPS = 50_000
DT = 0.001


def _observations(robot, count: int) -> list[HeadStabilizerObservation]:
    leg = robot.planar_leg
    sequence = []
    for k in range(count):
        phase = 2 * math.pi * 2.0 * k * DT
        q1, q2 = leg.inverse_kinematics(0.2 + 0.01 * math.sin(phase), 0.05)
        sensors = LegSensors(q1, q2, 0.3 * math.cos(phase), -0.6 * math.cos(phase), -1.2, -8.0, 0.4)
        imu = ImuReading(9.81 + 0.5 * math.sin(phase), 0.01, 0.9999)
        sequence.append(HeadStabilizerObservation((sensors, sensors), imu, 0.2))
    return sequence


def run() -> dict[str, object]:
    robot = load_robot_model()
    results: dict[str, object] = {}
    observations = _observations(robot, 1000)
    paper = HeadStabilizerParameters.for_robot(robot)
    stabilizers = {
        "admittance": HeadStabilizer(robot.planar_leg, paper),
        "baseline": HeadStabilizer(robot.planar_leg, replace(paper, admittance_enabled=False)),
        **{
            f"target, {intent}": TargetStabilizer(
                robot.planar_leg,
                TargetParameters.for_robot(robot, intent=intent),
                paper,
                robot.leg_length_range(),
                design_rules.wheel_static_load(robot),
            )
            for intent in INTENTS
        },
    }
    for name, stabilizer in stabilizers.items():
        timings = []
        clock = time.perf_counter_ns
        for k in range(STEPS):
            observation = observations[k % len(observations)]
            start = clock()
            stabilizer.step(observation, DT)
            timings.append(clock() - start)
        timings.sort()
        results[name] = {
            "median_us": statistics.median(timings) / 1e3,
            "p99_us": timings[int(0.99 * len(timings))] / 1e3,
            "max_us": timings[-1] / 1e3,
            "steps": STEPS,
        }
    results["target_median_us"] = 20.0
    return results
