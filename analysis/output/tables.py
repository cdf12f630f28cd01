"""Tables of text cells: Markdown for the reports, plain text for the console."""

from collections.abc import Sequence

from tabulate import tabulate


def table(rows: Sequence[tuple[str, ...]], headers: tuple[str, ...], style: str = "github") -> str:
    """``rows`` under ``headers``, cells as given (no number parsing).

    ``style`` "github" (Markdown) or "simple" (console).
    """
    return tabulate(rows, headers=headers, tablefmt=style, disable_numparse=True)
