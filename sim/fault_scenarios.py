"""The fault catalogue: what real robots meet, one scenario each.

Each scenario is a terrain and parameter overrides on top of a controller's
defaults; ``wbr run --scenario NAME`` runs one, ``wbr faults`` all of them.
"""

from dataclasses import dataclass, field

import numpy as np

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.terrain.kinds import GridTerrain, StepTerrain, Terrain

STAND = {"scenario.speed": 0.0}


@dataclass(frozen=True)
class FaultScenario:
    """A named situation: the terrain and the overrides that make it."""

    description: str
    terrain: "str | Terrain"
    overrides: dict[str, object] = field(default_factory=dict)


def curb_under_one_wheel(height: float = 0.03) -> GridTerrain:
    """A curb of ``height`` [m] under the left wheel only, 1 m long, 1 m ahead."""
    x = np.arange(0.0, 4.0 + 1e-9, 0.01)
    y = np.arange(-0.6, 0.6 + 1e-9, 0.05)
    grid = np.zeros((len(y), len(x)))
    grid[np.ix_(y > 0.05, (x >= 1.0) & (x <= 2.0))] = height
    return GridTerrain(
        heights=tuple(map(tuple, grid)), spacing=(0.01, 0.05), origin=(0.0, -0.6), name="curb"
    )


def fault_scenarios() -> dict[str, FaultScenario]:
    """The catalogue, by name."""
    carried = load_robot_model(default_urdf_path()).parameters.supported_mass
    heavier = {
        "controller.stabilizer.height.gravity_compensation_mass": 1.2 * carried / 2,
        "controller.stabilizer.height.feedforward_mass": 1.2 * carried / 2,
    }
    return {
        "picked-up": FaultScenario(
            "a hand lifts the body 15 cm, holds it 1 s, sets it down",
            "flat",
            {
                **STAND,
                "scenario.lift_height": 0.15,
                "scenario.lift_start": 2.0,
                "scenario.duration": 5.5,
            },
        ),
        "platform": FaultScenario(
            "a hand lifts the body 15 cm, carries it 1 m forward, sets it on a 5 cm platform",
            StepTerrain(start=0.5, step_height=0.05, top_length=2.0),
            {
                **STAND,
                "scenario.lift_height": 0.15,
                "scenario.lift_start": 2.0,
                "scenario.lift_forward": 1.0,
                "scenario.lift_set_down_height": 0.05,
                "scenario.duration": 6.0,
            },
        ),
        "dropped": FaultScenario(
            "released 10 cm above the ground",
            "flat",
            {**STAND, "scenario.drop_height": 0.1, "scenario.duration": 3.5},
        ),
        "push-forward": FaultScenario(
            "50 N forward on the body for 0.2 s, standing",
            "flat",
            {
                **STAND,
                "scenario.push_force": "50,0,0",
                "scenario.push_start": 2.0,
                "scenario.push_duration": 0.2,
                "scenario.duration": 6.0,
            },
        ),
        "push-sideways": FaultScenario(
            "50 N sideways on the body for 0.2 s, standing",
            "flat",
            {
                **STAND,
                "scenario.push_force": "0,50,0",
                "scenario.push_start": 2.0,
                "scenario.push_duration": 0.2,
                "scenario.duration": 6.0,
            },
        ),
        "curb-one-wheel": FaultScenario(
            "a 3 cm curb under the left wheel only, at 0.5 m/s", curb_under_one_wheel()
        ),
        "imu-bias": FaultScenario(
            "accelerometer bias 0.3 m/s^2 up, gyro bias 0.01 rad/s in pitch, 10x IMU noise, "
            "rugged ground",
            "rugged",
            {
                "sensors.accelerometer_bias": "0,0,0.3",
                "sensors.gyro_bias": "0,0.01,0",
                "sensors.accelerometer_noise": 0.5,
                "sensors.gyro_noise": 0.02,
                "sensors.orientation_noise": 0.01,
            },
        ),
        "sensor-noise": FaultScenario(
            "10x encoder, joint-velocity and joint-torque noise, rugged ground",
            "rugged",
            {
                "sensors.encoder_noise": 1e-3,
                "sensors.joint_velocity_noise": 0.05,
                "sensors.joint_torque_noise": 0.5,
            },
        ),
        "mass-error": FaultScenario(
            "the controller assumes 20% more carried mass, rugged ground", "rugged", heavier
        ),
        "torque-saturation": FaultScenario(
            "the height controller limited to 20 N m at hip and knee, rugged ground",
            "rugged",
            {
                "controller.stabilizer.height.knee_effort_limit": 20.0,
                "controller.stabilizer.height.hip_effort_limit": 20.0,
            },
        ),
    }


def scenario(name: str) -> FaultScenario:
    """One scenario by name, or a clear error listing the names."""
    catalogue = fault_scenarios()
    if name not in catalogue:
        raise ParameterError(f"unknown scenario {name!r}; allowed: {', '.join(sorted(catalogue))}")
    return catalogue[name]
