"""``wbr study STUDY.toml``: run a study (see :mod:`sim.study.study_file`)."""

from pathlib import Path
from typing import cast

import click

from analysis.output_paths import check_output

from .study_file import load_study
from .study_runner import run_study


@click.command("study")
@click.argument("study_file", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=None,
    callback=check_output(folder=True),
    help="The study's folder (default: results/studies/<name>); a second invocation "
    "skips the runs it finds done there.",
)
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="A Dask scheduler, e.g. tcp://10.0.0.5:8786 (default: a LocalCluster here). "
    "Its workers must see --out at the same path.",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="LocalCluster workers (default: cores); 1 runs serially in this process.",
)
def study_command(
    study_file: Path, out: Path | None, scheduler: str | None, workers: int | None
) -> None:
    """Run a study: sweeps, random draws or Optuna tuning over terrains, seeds, parameters."""
    study = load_study(study_file)
    folder = out or Path("results") / "studies" / study.name
    report, meta = run_study(study, folder, scheduler, workers)
    click.echo(
        f"{meta['runs']} runs: {meta['ran']} run, {meta['cached']} found done, "
        f"{meta['failed']} failed; {meta['wall_time']:.1f} s"
    )
    corrupt = cast(list[str], meta.get("corrupt", []))
    if corrupt:
        click.echo(
            f"{len(corrupt)} found done had a log that was not the one written, and ran "
            f"again (study.json lists them): {corrupt[0]}"
        )
    click.echo(f"table: {folder / 'table.parquet'} (and table.csv)")
    click.echo(f"report: {report}")
