"""Setting nested parameters by dotted name: ``stabilizer.admittance.stiffness=800``.

Parameters are trees of frozen dataclasses; an override rebuilds the path to
the field with :func:`dataclasses.replace`, so every dataclass on the way
validates its new value. A value given as text (from the command line) is
parsed to the type of the field's current value; one from a TOML file keeps
its type, checked against the field's.
"""

import dataclasses
import difflib
import math
import tomllib
from pathlib import Path
from typing import Any, TypeVar, cast

from .exceptions import ParameterError

Tree = TypeVar("Tree")  # a tree of frozen dataclasses


def field_names(tree: object, prefix: str = "") -> list[str]:
    """Every settable dotted name in ``tree``."""
    names = []
    for item in dataclasses.fields(tree):  # type: ignore[arg-type]
        value = getattr(tree, item.name)
        if dataclasses.is_dataclass(value):
            names.extend(field_names(value, f"{prefix}{item.name}."))
        else:
            names.append(f"{prefix}{item.name}")
    return names


def _expected(current: object) -> str:
    """What a value for a field now holding ``current`` must be, in words."""
    if isinstance(current, bool):
        return "true or false"
    if isinstance(current, int):
        return "an integer"
    if isinstance(current, float):
        return "a finite number"
    if isinstance(current, tuple):
        return "comma-separated values"
    return f"a {type(current).__name__}"


def _parse(name: str, text: object, current: object) -> object:
    if not isinstance(text, str):
        if isinstance(current, bool) != isinstance(text, bool):
            raise ParameterError(f"{name} must be {_expected(current)}, got {text!r}")
        if isinstance(current, float) and isinstance(text, int | float):
            if not math.isfinite(text):
                raise ParameterError(f"{name} must be a finite number, got {text!r}")
            return float(text)
        if isinstance(current, tuple) and isinstance(text, list):
            return (
                tuple(_parse(name, item, current[0]) for item in text) if current else tuple(text)
            )
        if type(text) is not type(current) and current is not None:
            raise ParameterError(f"{name} must be {_expected(current)}, got {text!r}")
        return text
    try:
        if isinstance(current, bool):
            lowered = text.strip().lower()
            if lowered not in ("true", "false", "1", "0", "yes", "no"):
                raise ValueError(text)
            return lowered in ("true", "1", "yes")
        if isinstance(current, int):
            return int(text)
        if isinstance(current, float):
            value = float(text)
            if not math.isfinite(value):
                raise ValueError(text)
            return value
        if isinstance(current, tuple):
            parts = [part for part in text.split(",") if part.strip()]
            return tuple(_parse(name, part, current[0] if current else 0.0) for part in parts)
    except ValueError:
        raise ParameterError(f"{name}={text!r}: expected {_expected(current)}") from None
    return text


def apply_overrides(tree: Tree, overrides: dict[str, object]) -> Tree:
    """A copy of ``tree`` with the dotted names in ``overrides`` set."""
    for name, value in overrides.items():
        tree = cast(Tree, _set(tree, name.split("."), value, name))
    return tree


def _set(tree: object, path: list[str], value: object, full_name: str) -> object:
    if not dataclasses.is_dataclass(tree):
        raise ParameterError(f"unknown parameter {full_name!r}")
    names = {item.name for item in dataclasses.fields(tree)}
    head = path[0]
    if head not in names:
        raise ParameterError(
            f"unknown parameter {full_name!r}; {_suggestions(tree, path, full_name)}"
        )
    current = getattr(tree, head)
    if len(path) == 1:
        if dataclasses.is_dataclass(current):
            raise ParameterError(f"{full_name!r} is a group of parameters; set one of its fields")
        new = _parse(full_name, value, current)
    else:
        new = _set(current, path[1:], value, full_name)
    try:
        return dataclasses.replace(cast(Any, tree), **{head: new})
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{full_name}={value!r}: {exc}") from None


def _suggestions(tree: object, path: list[str], full_name: str) -> str:
    """The close matches of an unknown dotted name among ``tree``'s.

    With none, the names at the level where it went wrong (a short line, never the
    whole tree).
    """
    rest = ".".join(path)
    prefix = full_name[: len(full_name) - len(rest)]
    close = difflib.get_close_matches(rest, field_names(tree), n=5, cutoff=0.6)
    if close:
        return "did you mean " + ", ".join(prefix + name for name in close)
    level = sorted(item.name for item in dataclasses.fields(tree))  # type: ignore[arg-type]
    return f"{prefix[:-1] or 'the top level'} has: " + ", ".join(level)


def parse_assignments(assignments: list[str]) -> dict[str, str]:
    """``["a.b=1", ...]`` -> ``{"a.b": "1"}``."""
    result = {}
    for item in assignments:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ParameterError(f"--set needs name=value, got {item!r}")
        result[name.strip()] = value.strip()
    return result


def load_config(path: Path | str) -> dict[str, object]:
    """A TOML file's tables flattened to dotted names."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"config file not found: {path}")
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"malformed TOML in config file {path}: {exc}") from None
    flat: dict[str, object] = {}

    def walk(node: dict[str, object], prefix: str) -> None:
        for key, value in node.items():
            if isinstance(value, dict):
                walk(value, f"{prefix}{key}.")
            else:
                flat[f"{prefix}{key}"] = value

    walk(table, "")
    return flat
