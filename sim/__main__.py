"""``python -m sim``: the ``wbr`` script (:mod:`sim.console`)."""

from .console import main

main()
