"""Tables of text cells: Markdown for the reports, plain text for the console."""

from tabulate import tabulate


def table(rows: list[tuple[str, ...]], headers: tuple[str, ...], style: str = "github") -> str:
    """``rows`` under ``headers``, cells as given (no number parsing); ``style``
    "github" (Markdown) or "simple" (console)."""
    return tabulate(rows, headers=headers, tablefmt=style, disable_numparse=True)
