"""The fault catalogue: what real robots meet, one scenario each.

Each scenario is a terrain and parameter overrides on top of a controller's
defaults; ``wbr run --scenario NAME`` runs one, ``wbr faults`` all of them.
The catalogue is sized for DIABLO and scaled to a robot as the paper's
terrains are (``wbr_dyn.terrain.scaling``): lengths (lifts, drops, curbs,
platforms) by s = r / r_DIABLO, pushes as a share of the robot's weight, the
derated motors' torque as a share of the knee's standing torque.
"""

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_model import RobotModel, load_robot_model
from wbr_dyn.model.static_stance import balanced_stance
from wbr_dyn.paths import default_urdf_path
from wbr_dyn.terrain.kinds import GridTerrain, StepTerrain, Terrain
from wbr_dyn.terrain.scaling import scale_for

STAND = {"scenario.speed": 0.0}
PUSH_SHARE = 0.24  # [-] of the robot's weight: 50 N for DIABLO
# [-] of the knee's torque standing balanced: the derated leg motors still hold the
# robot up, and saturate on the rugged ground's bumps
DERATED_SHARE = 1.4


@dataclass(frozen=True)
class FaultScenario:
    """A named situation: the terrain and the overrides that make it."""

    description: str
    terrain: "str | Terrain"
    overrides: Mapping[str, object] = field(default_factory=dict)


def curb_under_one_wheel(height: float = 0.03, scale: float = 1.0) -> GridTerrain:
    """A curb of ``height`` [m] under the left wheel only.

    1 m long and 1 m ahead (times ``scale``).
    """
    x = np.arange(0.0, 4.0 * scale + 1e-9, 0.01)
    y = np.arange(-0.6, 0.6 + 1e-9, 0.05)
    grid = np.zeros((len(y), len(x)))
    grid[np.ix_(y > 0.05, (x >= 1.0 * scale) & (x <= 2.0 * scale))] = height
    return GridTerrain(
        heights=tuple(map(tuple, grid)), spacing=(0.01, 0.05), origin=(0.0, -0.6), name="curb"
    )


def fault_scenarios(robot: RobotModel | None = None) -> dict[str, FaultScenario]:
    """The catalogue for ``robot`` (default: the shipped DIABLO), by name."""
    robot = robot or load_robot_model(default_urdf_path())
    params = robot.parameters
    s = scale_for(params.wheel_radius)
    carried = params.supported_mass
    push = PUSH_SHARE * params.weight
    standing = balanced_stance(robot, robot.nominal_leg_length()).joint_torques["left"]
    torque = DERATED_SHARE * abs(standing[1])
    heavier = {
        "controller.stabilizer.height.gravity_compensation_mass": 1.2 * carried / 2,
        "controller.stabilizer.height.feedforward_mass": 1.2 * carried / 2,
    }
    return {
        "picked-up": FaultScenario(
            f"a hand lifts the body {100 * 0.15 * s:.3g} cm, holds it 1 s, sets it down",
            "flat",
            {
                **STAND,
                "scenario.lift_height": 0.15 * s,
                "scenario.lift_start": 2.0,
                "scenario.duration": 5.5,
            },
        ),
        "platform": FaultScenario(
            f"a hand lifts the body {100 * 0.15 * s:.3g} cm, carries it {s:.3g} m forward, "
            f"sets it on a {100 * 0.05 * s:.3g} cm platform",
            StepTerrain(start=0.5 * s, step_height=0.05 * s, top_length=2.0 * s),
            {
                **STAND,
                "scenario.lift_height": 0.15 * s,
                "scenario.lift_start": 2.0,
                "scenario.lift_forward": 1.0 * s,
                "scenario.lift_set_down_height": 0.05 * s,
                "scenario.duration": 6.0,
            },
        ),
        "dropped": FaultScenario(
            f"released {100 * 0.1 * s:.3g} cm above the ground",
            "flat",
            {**STAND, "scenario.drop_height": 0.1 * s, "scenario.duration": 3.5},
        ),
        "push-forward": FaultScenario(
            f"{push:.3g} N forward on the body for 0.2 s, standing",
            "flat",
            {
                **STAND,
                "scenario.push_force": f"{push:.6g},0,0",
                "scenario.push_start": 2.0,
                "scenario.push_duration": 0.2,
                "scenario.duration": 6.0,
            },
        ),
        "push-sideways": FaultScenario(
            f"{push:.3g} N sideways on the body for 0.2 s, standing",
            "flat",
            {
                **STAND,
                "scenario.push_force": f"0,{push:.6g},0",
                "scenario.push_start": 2.0,
                "scenario.push_duration": 0.2,
                "scenario.duration": 6.0,
            },
        ),
        "curb-one-wheel": FaultScenario(
            f"a {100 * 0.03 * s:.3g} cm curb under the left wheel only",
            curb_under_one_wheel(0.03 * s, s),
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
            f"hip and knee motors derated to {torque:.3g} N m (overheated), the controller "
            "unaware, rugged ground",
            "rugged",
            {"actuators.leg_continuous_torque": torque},
        ),
    }


def scenario(name: str, robot: RobotModel | None = None) -> FaultScenario:
    """One scenario by name, or a clear error listing the names."""
    catalogue = fault_scenarios(robot)
    if name not in catalogue:
        raise ParameterError(f"unknown scenario {name!r}; allowed: {', '.join(sorted(catalogue))}")
    return catalogue[name]
