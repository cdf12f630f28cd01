"""Commands of ``wbr`` that need no simulator."""

from pathlib import Path

import click

from wbr_dyn.leg_validation import LegValidationTolerances, validate_planar_leg
from wbr_dyn.robot_model import load_robot_model

from .validation_report import model_summary, validation_table


@click.command()
@click.option(
    "--urdf",
    "urdf_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Robot description (default: the DIABLO URDF shipped with wbr-dyn).",
)
@click.option(
    "--samples",
    type=click.IntRange(min=1),
    default=1000,
    show_default=True,
    help="Random configurations per leg.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed.")
def validate(urdf_path: Path | None, samples: int, seed: int) -> None:
    """Check the 2-DoF planar leg model against the full Pinocchio model.

    Exits 0 when every error is within tolerance, 1 otherwise, 2 on bad input.
    """
    robot = load_robot_model(urdf_path)
    tolerances = LegValidationTolerances()
    results = validate_planar_leg(robot, samples=samples, seed=seed, tolerances=tolerances)
    click.echo(model_summary(robot))
    click.echo()
    click.echo(f"{samples} random configurations per leg, seed {seed}")
    click.echo(validation_table(results, tolerances))
    passed = all(result.passed(tolerances) for result in results)
    click.echo()
    click.echo("all checks passed" if passed else "some checks FAILED")
    if not passed:
        raise SystemExit(1)
