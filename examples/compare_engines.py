"""The same run in PyBullet and in MuJoCo, side by side: the head's height error
against the primary reference, and where each engine's robot ended.

    python examples/compare_engines.py [--terrain rugged] [--controller admittance]

Two engines that agree on a figure make it a property of the robot and its
controller rather than of one engine's contact model (docs/engines.md).
"""

import argparse

from analysis.measure.metrics import head_metrics
from sim.runner import run
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.terrain.files import terrain_from_record


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--terrain", default="rugged", help="slope, rugged, sine or a file")
    parser.add_argument("--controller", default="admittance")
    args = parser.parse_args(argv)
    robot = load_robot_model()
    for engine in ("pybullet", "mujoco"):
        log = run(args.terrain, args.controller, {"world.simulator": engine}, robot)
        terrain = terrain_from_record(log.metadata["terrain"])  # as run, scaled to the robot
        metrics = head_metrics(log, terrain, robot.parameters.wheel_radius)
        axle = 0.5 * (log["wheel_position"][-1, 0] + log["wheel_position"][-1, 3])
        print(
            f"{engine:9} {log.status:13} axle at {axle:5.2f} m; head z RMSE "
            f"{1000 * metrics.z['RMSE']:.2f} mm, v_z RMSE {1000 * metrics.v_z['RMSE']:.1f} mm/s "
            f"(against the {metrics.reference} reference)"
        )


if __name__ == "__main__":
    main()
