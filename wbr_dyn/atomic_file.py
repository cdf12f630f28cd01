"""Files written whole or not at all, and what a killed writer left behind removed.

A file is written to a hidden temporary file beside it, then renamed over it
(``os.replace`` is atomic on one file system), so a reader never sees half a
file. A writer killed before the rename (SIGKILL, a power cut) leaves its
temporary file; it is named after the host and the process that wrote it,
``.NAME.HOST.PID.XXXX.partial``, so the next write to that folder removes the
ones whose process on this host is gone, and never another live writer's (a
study's workers write into one folder, perhaps from several machines).
"""

import os
import re
import socket
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

PARTIAL = ".partial"
# The permissions a new file gets from open(): 0o666 less the process's umask, read
# once (os.umask can only be read by setting it).
_UMASK = os.umask(0o022)
os.umask(_UMASK)
_MODE = 0o666 & ~_UMASK


def host_tag() -> str:
    """This machine's name, as it may appear in a file name."""
    return re.sub(r"[^A-Za-z0-9_-]", "-", socket.gethostname()) or "host"


def _alive(pid: int) -> bool:
    """True if a process ``pid`` runs on this machine."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's: alive
        return True
    return True


def remove_stale_partials(folder: Path) -> list[Path]:
    """Remove the temporary files in ``folder`` whose writer on this host is gone.

    Returns:
        The removed paths.
    """
    pattern = re.compile(rf"^\..+\.{re.escape(host_tag())}\.(\d+)\.[^.]+{re.escape(PARTIAL)}$")
    removed = []
    for candidate in Path(folder).glob(f".*{PARTIAL}"):
        match = pattern.match(candidate.name)
        if match is not None and not _alive(int(match.group(1))):
            candidate.unlink(missing_ok=True)
            removed.append(candidate)
    return removed


@contextmanager
def atomic_file(path: Path | str, binary: bool = False) -> Iterator[IO]:
    """A stream to write ``path`` through.

    On a clean exit the file appears whole, with the permissions ``open`` gives; on an exception or
    Ctrl-C there is none, and the path keeps what it held before.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_partials(path.parent)
    handle, temporary = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.name}.{host_tag()}.{os.getpid()}.", suffix=PARTIAL
    )
    try:
        os.fchmod(handle, _MODE)
        if binary:
            stream: IO = os.fdopen(handle, "wb")
        else:
            stream = os.fdopen(handle, "w", newline="", encoding="utf-8")
        with stream:
            yield stream
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
