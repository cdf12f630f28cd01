"""``wbr estimate LOG``: the paper's estimator on a log's sensors, against full dynamics."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import click

from ..cli_options import robot_options
from ..output.output_paths import check_output

if TYPE_CHECKING:
    from wbr_dyn.model.robot_source import RobotSource


@click.command("estimate")
@click.argument("log_path", metavar="LOG.npz", type=click.Path(path_type=Path))
@robot_options
@click.option(
    "--stride",
    type=click.IntRange(min=1),
    default=1,
    show_default=True,
    help="Use every N-th record (20: a 1 kHz log read at DIABLO's SDK rate, 50 Hz).",
)
@click.option("--k1", type=float, default=None, help="k1 of eq. (6); the robot's analytic one.")
@click.option("--k2", type=float, default=None, help="k2 of eq. (6); the robot's analytic one.")
@click.option(
    "--start",
    type=click.FloatRange(min=0.0),
    default=0.5,
    show_default=True,
    help="[s] compare from here on (the contacts settle before).",
)
@click.option(
    "--out",
    type=click.Path(path_type=Path, dir_okay=False),
    default=None,
    help="Also write the figures to this JSON file.",
    callback=check_output(),
)
def estimate_command(
    log_path: Path,
    robot: RobotSource,
    stride: int,
    k1: float | None,
    k2: float | None,
    start: float,
    out: Path | None,
) -> None:
    """Run the paper's estimator and both contact detectors on a log's sensors.

    A measured log (``wbr import``) or a simulated run, at its rate: the ground's normal
    force each wheel's estimate implies, against full rigid-body dynamics on the
    motion the same sensors measure (and the engine's contact force for a simulated
    run), and how often each detector finds the wheel on the ground. Exits 2 on bad
    input.
    """
    from wbr_dyn.exceptions import ParameterError
    from wbr_dyn.run_log import RunLog

    from ..output.tables import table
    from .offline_estimation import errors, offline_estimate

    if (k1 is None) != (k2 is None):
        raise ParameterError("give both --k1 and --k2, or neither (the analytic coupling)")
    log = RunLog.load(log_path)
    gains = None if k1 is None or k2 is None else (k1, k2)
    result = errors(offline_estimate(log, robot.load(), stride, gains), start)
    click.echo(f"{result['records']} records at {result['rate']:.1f} Hz from {start:g} s")
    rows = []
    for index, side in enumerate(("left", "right")):
        row = [
            side,
            f"{result['reference_mean'][index]:.1f}",
            f"{result['estimate_vs_reference']['rms'][index]:.2f}",
        ]
        if "estimate_vs_truth" in result:
            row += [
                f"{result['estimate_vs_truth']['rms'][index]:.2f}",
                f"{result['reference_vs_truth']['rms'][index]:.2f}",
            ]
        row += [
            f"{result['table_i_on_ground_share'][index]:.1%}",
            f"{result['force_detector_on_ground_share'][index]:.1%}",
        ]
        rows.append(row)
    headers = ["wheel", "reference N [N]", "estimate - reference RMS [N]"]
    if "estimate_vs_truth" in result:
        headers += ["estimate - engine RMS [N]", "reference - engine RMS [N]"]
    headers += ["Table I on ground", "force detector on ground"]
    click.echo(table(rows, headers, "simple"))
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
        click.echo(f"wrote {out}")
