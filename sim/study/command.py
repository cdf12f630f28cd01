"""``wbr study STUDY.toml``: run a study (see :mod:`sim.study.study_file`)."""

from pathlib import Path
from typing import cast

import click

from analysis.cli_options import scheduler_option, workers_option
from analysis.output.output_paths import check_output


@click.command("study")
@click.argument("study_file", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=None,
    callback=check_output(folder=True),
    help="The study's folder (default: results/studies/<name>); a second invocation "
    "skips the runs it finds done there (a Dask cluster's workers must see it at the "
    "same path).",
)
@scheduler_option
@workers_option
def study_command(
    study_file: Path, out: Path | None, scheduler: str | None, workers: int | None
) -> None:
    """Run a study: sweeps, random draws or Optuna tuning over terrains, seeds, parameters.

    With --workers 1 it runs serially in this process.
    """
    from .study_file import load_study
    from .study_runner import run_study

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
