"""Commands of ``wbr`` that need no simulator."""

from pathlib import Path

import click

from wbr_dyn.leg_validation import LegValidationTolerances, validate_planar_leg
from wbr_dyn.robot_model import load_robot_model
from wbr_dyn.static_stance import compare_static_estimates

from .validation_report import model_summary, static_force_table, validation_table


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

    Kinematics on random configurations (eqs. 1-4), then the force estimate of
    eqs. 5-9 against the contact force of the full model standing still on
    flat ground. Exits 0 when every error is within tolerance, 1 otherwise,
    2 on bad input.
    """
    robot = load_robot_model(urdf_path)
    tolerances = LegValidationTolerances()
    results = validate_planar_leg(robot, samples=samples, seed=seed, tolerances=tolerances)
    click.echo(model_summary(robot))
    click.echo()
    click.echo(f"Kinematics: {samples} random configurations per leg, seed {seed}")
    click.echo(validation_table(results, tolerances))
    stances = compare_static_estimates(robot)
    click.echo()
    click.echo(
        "Contact force, left wheel, robot balanced on flat ground (full model: Pinocchio).\n"
        "The planar leg sees the contact force minus the wheel's weight ('through leg');\n"
        "k1 = k2 take the analytic wheel coupling, 'k=0' leaves it out."
    )
    click.echo(static_force_table(stances))
    passed = all(result.passed(tolerances) for result in results) and all(
        row.passed for row in stances
    )
    click.echo()
    click.echo("all checks passed" if passed else "some checks FAILED")
    if not passed:
        raise SystemExit(1)
