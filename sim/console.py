"""The ``wbr`` console script, and the one convention for Ctrl-C across its commands.

Ctrl-C at any moment, the imports included, ends a command with exit status
130 (the shell's for SIGINT) and one line on stderr saying what was kept,
never a traceback. Every file a command writes is written whole or not at
all (``wbr_dyn.atomic_file``), so what is on disk after Ctrl-C is complete:
a study keeps its finished runs, and ``wbr run`` saves the part it ran
(status ``interrupted``). A save in progress is finished first
(:func:`sim.interrupts.deferred_interrupt`). Only the standard library is
imported here, so that the handler is in place before the toolkit's imports.
"""

import os
import sys

from .interrupts import INTERRUPTED, KEPT


def main() -> None:
    """Run the ``wbr`` group (``sim.cli``) with the exit statuses of its docs.

    0, 1 for a check that failed, 2 for bad input, 130 for Ctrl-C.
    """
    try:
        import click

        from .cli import main as group

        try:
            result = group.main(standalone_mode=False)
        except click.ClickException as error:
            error.show()
            sys.exit(error.exit_code)
        except click.Abort:  # click's name for Ctrl-C inside a command
            raise KeyboardInterrupt from None
        sys.exit(result if isinstance(result, int) and not isinstance(result, bool) else 0)
    except KeyboardInterrupt:
        sys.stderr.write(f"wbr: interrupted (Ctrl-C); {KEPT}\n")
        _exit_now(INTERRUPTED)


def _exit_now(code: int) -> None:
    """Exit with ``code`` at once, the blocks the interrupt unwound having run.

    The interpreter's own shutdown is skipped: after a KeyboardInterrupt it may end the
    process by SIGINT instead (status -2, measured once in a dozen interrupts
    during the imports).
    """
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    main()
