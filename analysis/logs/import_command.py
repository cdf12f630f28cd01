"""``wbr import LOG``: a real robot's log as a run log, and what its stamps held."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import click

from ..cli_options import robot_options
from ..output.output_paths import check_output

if TYPE_CHECKING:
    from wbr_dyn.model.robot_source import RobotSource


@click.command("import")
@click.argument("log_path", metavar="LOG", type=click.Path(path_type=Path))
@click.option(
    "--mapping",
    default="diablo-sdk",
    show_default=True,
    metavar="NAME|FILE.toml",
    help="Where the log's readings are: a shipped mapping (diablo-sdk: DIABLO's ROS 2 SDK "
    "bag; upkie: Upkie's mpacklog; table: the CSV or Parquet schema) or your own TOML file.",
)
@robot_options
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    required=True,
    help="The run log to write (.npz).",
    callback=check_output(),
)
def import_command(log_path: Path, mapping: str, robot: RobotSource, out: Path) -> None:
    """Import a real robot's log as a run log: a ROS 2 bag, an mpacklog, a table.

    The log's readings (a ROS 2 bag, an mpacklog, a CSV or Parquet table) become the
    robot model's joints, signs and units and the IMU's channels, at the log's own rate
    and stamps, as a run log of status ``measured`` (no simulator truth). Records out of
    order are sorted, repeated stamps dropped (the newest kept), gaps kept and
    reported. Exits 2 on bad input.
    """
    from .log_mapping import load_mapping
    from .measured_log import import_log

    loaded = load_mapping(mapping)
    log = import_log(log_path, loaded, robot.load())
    measured = log.metadata["measured"]
    assert isinstance(measured, dict)
    for stream, report in measured["stamps"].items():
        click.echo(
            f"{stream}: {report['kept']} records at {report['rate']:.1f} Hz "
            f"(jitter {report['jitter']:.1%}), {report['out_of_order']} out of order, "
            f"{report['duplicates']} repeated stamps dropped, {len(report['gaps'])} gaps"
        )
        for start, length in report["gaps"]:
            click.echo(f"  gap of {length * 1e3:.0f} ms at {start:.3f} s")
    torques = measured["torques"]
    if torques["torque_constants"] == "stated" and any(
        isinstance(source, dict) for source in torques["joints"].values()
    ):
        click.echo(
            "torques from motor currents with the mapping's stated torque constants "
            f"({loaded.name}), not identified ones"
        )
    click.echo(
        f"accelerometer: median |a| {measured['specific_force_median_norm']:.2f} m/s^2 "
        "(about 9.81 for a robot that stands)"
    )
    click.echo(f"log: {log.save(out)}")
