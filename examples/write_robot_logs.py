"""Write the logs of ``examples/logs/`` in the real robots' formats, from MuJoCo runs.

Each log is a run's sensors as the robot would record them (``analysis.logs``): DIABLO
standing 1 s then driving off on flat ground, written as its ROS 2 SDK does (a rosbag2
in MCAP, ``diablo/sensor/Imu`` and ``diablo/sensor/Motors`` at 50 Hz, the motors'
currents for torque constants of 1 N m/A, the shipped mapping's stated value) and as a
table (CSV, 100 Hz); Upkie standing, as its spine logs (mpacklog, 1 kHz, 0.25 s). Import
them with ``wbr import examples/logs/diablo_sdk_50hz --out diablo.npz`` (``--mapping
upkie --urdf ...`` and ``--mapping table`` for the others). Upkie's model comes from
``upkie_description`` (the ``dev`` extra). Run: ``python examples/write_robot_logs.py``.
"""

import argparse
import shutil
from pathlib import Path

from analysis.logs.log_mapping import ROLES
from analysis.logs.log_writers import write_diablo_bag, write_table, write_upkie_log
from analysis.logs.simulated_records import run_records
from sim.runner import run
from wbr_dyn.model.robot_source import RobotSource

OUT = Path(__file__).with_name("logs")
SETTINGS = {"world.simulator": "mujoco", "world.compiled": True}


def main(argv: list[str] | None = None) -> None:
    """Run DIABLO and Upkie and write their logs (into :data:`OUT` unless ``--out``)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=OUT, help="output folder")
    out = parser.parse_args(argv).out
    out.mkdir(parents=True, exist_ok=True)
    diablo = RobotSource().load()
    drive = run("flat", "baseline", {**SETTINGS, "scenario.duration": 3.0}, diablo)
    bag = out / "diablo_sdk_50hz"
    shutil.rmtree(bag, ignore_errors=True)
    write_diablo_bag(run_records(drive, diablo, stride=20), bag, dict.fromkeys(ROLES, 1.0))
    write_table(run_records(drive, diablo, stride=10), out / "diablo_table_100hz.csv")
    upkie = RobotSource.named("python:upkie_description").load()
    stand = run("flat", "baseline", {**SETTINGS, "scenario.duration": 0.25}, upkie)
    spine = out / "upkie_spine_1khz.mpack"
    spine.unlink(missing_ok=True)
    write_upkie_log(run_records(stand, upkie), spine)
    for path in sorted(out.iterdir()):
        print(path)


if __name__ == "__main__":
    main()
