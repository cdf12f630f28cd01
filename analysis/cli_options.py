"""The options the ``wbr`` commands share, declared once, and the bad-input error.

Only click and the standard library are imported here, so that ``wbr --help``
and a command's ``--help`` do not wait for numpy, Pinocchio or the engines:
each command imports what it runs inside its body.
"""

import dataclasses
import functools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from wbr_dyn.paths import shipped_robots

from .output.output_paths import check_output

Decorator = Callable[[Callable[..., Any]], Callable[..., Any]]


class BadInputError(click.ClickException):
    """Bad input: exit status 2 and a one-line message, no traceback."""

    exit_code = 2


def robot_options(function: Callable[..., object]) -> Callable[..., object]:
    """``--robot NAME`` or ``--urdf FILE [--description FILE]``.

    Handed to the command as ``robot`` (a :class:`~wbr_dyn.model.robot_source.RobotSource`).
    """

    @functools.wraps(function)
    def command(
        *args: object,
        robot_name: str | None,
        urdf_path: Path | None,
        description_path: Path | None,
        **kwargs: object,
    ) -> object:
        from wbr_dyn.model.robot_source import RobotSource

        if robot_name is not None and urdf_path is not None:
            raise click.UsageError("give --robot or --urdf, not both")
        if robot_name is not None:
            source = RobotSource.named(robot_name)
            source = dataclasses.replace(
                source, description=str(description_path) if description_path else None
            )
        else:
            source = RobotSource(
                str(urdf_path) if urdf_path else None,
                str(description_path) if description_path else None,
            )
        return function(*args, robot=source, **kwargs)

    for option in (
        click.option(
            "--description",
            "description_path",
            type=click.Path(path_type=Path, dir_okay=False),
            default=None,
            help="The robot's roles (TOML; default: beside the URDF, else from its tree).",
        ),
        click.option(
            "--urdf",
            "urdf_path",
            type=click.Path(path_type=Path),
            default=None,
            help="A wheeled biped's URDF (default: the DIABLO that ships with wbr-dyn).",
        ),
        click.option(
            "--robot",
            "robot_name",
            default=None,
            help=f"A robot that ships with wbr-dyn ({', '.join(shipped_robots())}), "
            "or python:MODULE, an installed description package (python:upkie_description).",
        ),
    ):
        command = option(command)
    return command


def out_option(default: Path, help_text: str, folder: bool = False) -> Decorator:
    """An ``--out PATH`` option: a file, or a ``folder`` (an existing file is refused)."""
    kind = click.Path(path_type=Path, file_okay=not folder, dir_okay=folder)
    return click.option(
        "--out",
        type=kind,
        default=default,
        show_default=True,
        help=help_text,
        callback=check_output(folder),
    )


config_option = click.option(
    "--config",
    "config_path",
    type=click.Path(path_type=Path),
    default=None,
    help="TOML file of parameters (tables follow the dotted names of --set).",
)
set_option = click.option(
    "--set",
    "assignments",
    multiple=True,
    metavar="NAME=VALUE",
    help="Set a parameter, e.g. controller.stabilizer.admittance.stiffness=1500.",
)
workers_option = click.option(
    "--workers", type=click.IntRange(min=1), default=None, help="Parallel runs (default: cores)."
)
scheduler_option = click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="Run on a Dask cluster by its scheduler's address (default: a LocalCluster of "
    "--workers here).",
)
controllers_option = click.option(
    "--controllers",
    "controller_list",
    default=None,
    metavar="NAME,...",
    help="Controllers to run, comma-separated (default: every registered one; "
    "`wbr controllers` lists them).",
)
# A baseline study with its logs kept (studies/robustness_logs.toml).
study_argument = click.argument(
    "study_folder", metavar="STUDY", type=click.Path(path_type=Path, file_okay=False, exists=True)
)


def parameter_overrides(
    config_path: Path | None, assignments: tuple[str, ...]
) -> dict[str, object]:
    """The overrides of ``--config`` (a TOML file) and then ``--set`` (each NAME=VALUE)."""
    from wbr_dyn.overrides import load_config, parse_assignments

    overrides: dict[str, object] = load_config(config_path) if config_path else {}
    overrides.update(parse_assignments(list(assignments)))
    return overrides
