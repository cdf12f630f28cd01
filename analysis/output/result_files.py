"""Small result tables on disk: CSV with every float at full precision, written atomically.

The commands write them beside their reports, the docs read them back; a
float survives the round trip exactly (``repr`` of a Python float), so a
table rendered from the file equals one rendered from memory.
"""

import csv
import dataclasses
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import IO, TypeVar

import numpy as np

from wbr_dyn.atomic_file import atomic_file

Record = TypeVar("Record")


def cell(value: object) -> str:
    """A CSV cell: floats (numpy's too) at full precision, everything else as text."""
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value)


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[object]]) -> Path:
    """``rows`` under ``header`` to ``path``, atomically."""

    def write(handle: IO[str]) -> None:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([cell(value) for value in row] for row in rows)

    return write_atomically(path, write)


def write_records(path: Path, records: Iterable[object], kind: type) -> Path:
    """Frozen dataclass ``records`` of ``kind`` as CSV, a column per field."""
    names = [item.name for item in dataclasses.fields(kind)]
    return write_csv(path, names, ([getattr(r, name) for name in names] for r in records))


def read_records(path: Path, kind: type[Record]) -> list[Record]:
    """What :func:`write_records` wrote, each cell back to its field's type.

    ``str``, ``float``, ``int`` or ``bool``. A field with a default may be missing from the
    file (written before the field was recorded): it reads as its default.
    """
    parsers = {str: str, float: float, int: int, bool: lambda text: text == "True"}
    fields = dataclasses.fields(kind)
    rows = read_csv(path)
    present = set(rows[0]) if rows else set()
    required = [f for f in fields if f.default is dataclasses.MISSING or f.name in present]
    try:
        return [
            kind(**{item.name: parsers[item.type](row[item.name]) for item in required})
            for row in rows
        ]
    except KeyError as exc:
        raise ValueError(f"{path} lacks column {exc} of {kind.__name__}") from None


def read_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV file written by :func:`write_csv`, by column name."""
    with Path(path).open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def write_atomically(path: Path, write: Callable[[IO[str]], object]) -> Path:
    """Call ``write`` on a temporary file beside ``path``, then rename it to ``path``.

    Through ``wbr_dyn.atomic_file``.
    """
    path = Path(path)
    with atomic_file(path) as stream:
        write(stream)
    return path
