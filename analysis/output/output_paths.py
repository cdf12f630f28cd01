"""Output paths checked before any work starts.

A command that would simulate for minutes and then fail to save refuses at once, in one line.

A file output's folder, or a folder output itself, must be creatable (its
nearest existing ancestor a writable folder) and must not be a file; a file
output must not be a folder, and if it exists it must be writable.
"""

import os
import tempfile
from pathlib import Path

import click


def output_problem(path: Path, folder: bool) -> str | None:
    """What keeps ``path`` from being written as a file, or None if nothing does.

    With ``folder``: from being filled as a folder.
    """
    path = Path(path)
    if path.exists():
        if folder and not path.is_dir():
            return "is a file, not a folder"
        if not folder and path.is_dir():
            return "is a folder, not a file"
        if not folder:
            return None if os.access(path, os.W_OK) else "is not writable"
    existing = (path if folder else path.parent).absolute()
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot be created: {existing} is a file"
    if not _writable(existing):
        return f"cannot be written: the folder {existing} is not writable"
    return None


def _writable(folder: Path) -> bool:
    """True if a file can be created in ``folder``.

    Tried, with a temporary file that is removed at once (permission bits do not tell for root, nor
    for read-only or special file systems).
    """
    try:
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def check_output(folder: bool = False):
    """A click callback refusing an output path that :func:`output_problem` finds unwritable.

    Before the command runs: a usage error, exit 2, one line.
    """

    def callback(ctx: click.Context, param: click.Parameter, value: Path | None) -> Path | None:
        if value is None:
            return None
        problem = output_problem(value, folder)
        if problem is not None:
            raise click.BadParameter(f"{value} {problem}", ctx=ctx, param=param)
        return value

    return callback
