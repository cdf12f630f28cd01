"""Ctrl-C's exit status, and a block that holds it until it is done (a save).

The ``wbr`` script's convention (:mod:`sim.console`): Ctrl-C ends a command with
:data:`INTERRUPTED` and one line saying what was kept (:data:`KEPT`).
"""

import signal
from collections.abc import Iterator
from contextlib import contextmanager

INTERRUPTED = 130  # [-] exit status after Ctrl-C (the shell's for SIGINT)
KEPT = "every file written so far is complete, and none is half-written"


@contextmanager
def deferred_interrupt() -> Iterator[None]:
    """Hold Ctrl-C until the block is done (a save finishes), then raise it."""
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda number, frame: received.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt
