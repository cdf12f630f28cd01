"""Fields of a log's records by dotted path: ``observation.servo.left_hip.position``.

A record is a nested dictionary (an mpacklog cycle, a table's row) or a message object
(a bag's deserialized message, whose fields are attributes); a path's parts are keys or
attributes, and a part may end in ``[i]`` to take a list's i-th item
(``observation.imu.orientation[0]``).
"""

import math
import re

from wbr_dyn.exceptions import RunLogError

_PART = re.compile(r"^([^\[\]]+)((?:\[\d+\])*)$")
_INDEX = re.compile(r"\[(\d+)\]")


def parse_path(path: str) -> tuple[tuple[str, tuple[int, ...]], ...]:
    """A path's parts: (name, indices) each."""
    parts = []
    for part in path.split("."):
        match = _PART.match(part)
        if match is None:
            raise RunLogError(f"field path {path!r} has a bad part {part!r}; write a.b[0].c")
        parts.append((match.group(1), tuple(int(i) for i in _INDEX.findall(match.group(2)))))
    return tuple(parts)


def field_value(record: object, parts: tuple[tuple[str, tuple[int, ...]], ...]) -> float:
    """The float at ``parts`` (:func:`parse_path`) of ``record``; NaN where it is missing."""
    value = record
    for name, indices in parts:
        value = value.get(name) if isinstance(value, dict) else getattr(value, name, None)
        for index in indices:
            try:
                value = value[index]  # type: ignore[index]
            except (IndexError, KeyError, TypeError):
                return math.nan
        if value is None:
            return math.nan
    if isinstance(value, bool):
        return float(value)
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return math.nan
