"""The ``wbr`` command line: one group, bad input answered in one line."""

import click

from analysis.cli import validate, wsdip
from wbr_dyn.exceptions import WbrDynError


class BadInputError(click.ClickException):
    """Bad input: exit status 2 and a one-line message, no traceback."""

    exit_code = 2


class WbrGroup(click.Group):
    """A click group that turns library errors on bad input into exit status 2."""

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except WbrDynError as exc:
            raise BadInputError(str(exc)) from None


@click.group(cls=WbrGroup)
@click.version_option(package_name="wbr-dyn")
def main() -> None:
    """wbr-dyn: head stabilization for wheeled bipedal robots."""


main.add_command(validate)
main.add_command(wsdip)
