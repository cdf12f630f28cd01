"""Terrains from names and files: TOML parameters, CSV profiles, CSV grids.

- A name: ``flat``, ``slope``, ``rugged``, ``sine``, ``step``, ``ledge``
  (defaults; :mod:`.kinds` documents each kind's parameters).
- A ``.toml`` file naming a kind and its parameters::

      kind = "sine"
      amplitude = 0.05   # [m]
      wavelength = 0.8   # [m]

      kind = "step"      # a pothole 2 cm deep, 10 cm long, under the left wheel
      step_height = -0.02
      top_length = 0.1
      side = "left"

  or a sampled profile or grid beside it::

      kind = "profile"          # CSV with columns x, z [m]
      file = "my_profile.csv"

      kind = "grid"             # CSV matrix: row i at y0 + i dy, column j at x0 + j dx
      file = "heights.csv"
      spacing = [0.02, 0.02]    # [m]
      origin = [0.0, -0.5]      # [m]

- A ``.csv`` file: a profile with columns x, z [m] (a header line is skipped).

Every bad file gets a :class:`~wbr_dyn.exceptions.TerrainError` naming the
file and the field.
"""

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import Any, cast

import numpy as np

from ..exceptions import ParameterError, TerrainError
from .kinds import MAX_SAMPLES, TERRAIN_KINDS, GridTerrain, SampledTerrain, Terrain


def terrain_names() -> list[str]:
    """The built-in terrain kinds."""
    return sorted(TERRAIN_KINDS)


def build_terrain(
    kind: str, parameters: dict[str, object] | None = None, source: str = ""
) -> Terrain:
    """A built-in terrain of ``kind`` with ``parameters`` overriding its defaults."""
    where = f" in {source}" if source else ""
    if kind not in TERRAIN_KINDS:
        raise TerrainError(
            f"unknown terrain kind {kind!r}{where}; allowed: {', '.join(terrain_names())}"
        )
    cls = TERRAIN_KINDS[kind]
    fields = {field.name: field for field in dataclasses.fields(cls)}
    values: dict[str, Any] = {}
    for name, value in (parameters or {}).items():
        if name not in fields:
            raise TerrainError(
                f"terrain {kind!r}{where} has no parameter {name!r}; "
                f"allowed: {', '.join(sorted(fields))}"
            )
        values[name] = _coerce(name, value, fields[name].default, where)
    try:
        return cls(**values)
    except ParameterError as exc:
        raise TerrainError(f"terrain {kind!r}{where}: {exc}") from None


def _coerce(name: str, value: object, default: object, where: str) -> object:
    """Check a parameter's type against its default's."""
    if isinstance(default, str):
        if not isinstance(value, str):
            raise TerrainError(f"terrain parameter {name!r}{where} must be a string, got {value!r}")
        return value
    if isinstance(default, bool) or isinstance(value, bool):
        raise TerrainError(f"terrain parameter {name!r}{where} must be a number, got {value!r}")
    if isinstance(default, int):
        if not isinstance(value, int):
            raise TerrainError(
                f"terrain parameter {name!r}{where} must be an integer, got {value!r}"
            )
        return value
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        raise TerrainError(
            f"terrain parameter {name!r}{where} must be a finite number, got {value!r}"
        )
    return float(value)


def load_terrain(spec: str | Path) -> Terrain:
    """A terrain from a built-in name or a ``.toml`` / ``.csv`` file."""
    text = str(spec)
    if text in TERRAIN_KINDS:
        return build_terrain(text)
    path = Path(text)
    if path.suffix.lower() not in (".toml", ".csv"):
        raise TerrainError(
            f"unknown terrain {text!r}; allowed: {', '.join(terrain_names())}, "
            "or a .toml or .csv file"
        )
    if not path.is_file():
        raise TerrainError(f"terrain file not found: {path}")
    if path.suffix.lower() == ".csv":
        return _profile_from_csv(path)
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise TerrainError(f"malformed TOML in terrain file {path}: {exc}") from None
    kind = table.pop("kind", None)
    if not isinstance(kind, str):
        raise TerrainError(f"terrain file {path} needs a field 'kind' (a string), got {kind!r}")
    if kind == "profile":
        return _profile_from_csv(_data_file(path, table))
    if kind == "grid":
        return _grid(path, table)
    return build_terrain(kind, table, source=str(path))


def _data_file(path: Path, table: dict[str, object]) -> Path:
    name = table.get("file")
    if not isinstance(name, str):
        raise TerrainError(f"terrain file {path} needs a field 'file' (a path), got {name!r}")
    data = (path.parent / name).resolve()
    if not data.is_file():
        raise TerrainError(f"terrain file {path}: field 'file' names {data}, which does not exist")
    return data


def _read_csv(path: Path) -> np.ndarray:
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise TerrainError(
            f"terrain file {path} has {size / 2**20:.0f} MiB; a terrain file may have at most "
            f"{MAX_FILE_BYTES / 2**20:.0f} MiB (wbr_dyn.terrain.files.MAX_FILE_BYTES), "
            f"{MAX_SAMPLES} samples: resample it coarser"
        )
    try:
        with path.open(encoding="utf-8") as handle:
            lines = [line for line in handle if line.strip() and not line.lstrip().startswith("#")]
        if lines and not _is_numeric(lines[0]):
            lines = lines[1:]  # a header
        if not lines:
            raise TerrainError(f"terrain file {path} holds no data rows (x, z values)")
        return np.atleast_2d(np.loadtxt(lines, delimiter=",", ndmin=2))
    except (ValueError, UnicodeDecodeError) as exc:
        raise TerrainError(f"malformed CSV in terrain file {path}: {exc}") from None


# [B] the largest terrain file read: a CSV of MAX_SAMPLES rows of two numbers, with room
MAX_FILE_BYTES = 64 * 2**20


def _is_numeric(line: str) -> bool:
    try:
        [float(cell) for cell in line.split(",")]
    except ValueError:
        return False
    return True


def _profile_from_csv(path: Path) -> SampledTerrain:
    data = _read_csv(path)
    if data.shape[1] != 2:
        raise TerrainError(f"terrain profile {path} needs two columns x, z; got {data.shape[1]}")
    try:
        return SampledTerrain(x=tuple(data[:, 0]), z=tuple(data[:, 1]), name=path.stem)
    except ParameterError as exc:
        raise TerrainError(f"terrain profile {path}: {exc}") from None


def _grid(path: Path, table: dict[str, object]) -> GridTerrain:
    data = _read_csv(_data_file(path, table))
    pairs = {}
    for field in ("spacing", "origin"):
        value = table.get(field, [0.0, 0.0] if field == "origin" else None)
        if (
            not isinstance(value, list)
            or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        ):
            raise TerrainError(
                f"terrain file {path}: field {field!r} must be a list of two numbers, got {value!r}"
            )
        pairs[field] = (float(value[0]), float(value[1]))
    try:
        return GridTerrain(
            heights=tuple(map(tuple, data)),
            spacing=pairs["spacing"],
            origin=pairs["origin"],
            name=path.stem,
        )
    except ParameterError as exc:
        raise TerrainError(f"terrain grid {path}: {exc}") from None


def terrain_from_record(record: dict[str, object]) -> Terrain:
    """Rebuild a terrain from the ``{"kind": ..., **fields}`` record of a run log."""
    kinds = {**TERRAIN_KINDS, "sampled": SampledTerrain, "grid": GridTerrain}
    kind = record.get("kind")
    if kind not in kinds:
        raise TerrainError(f"run log names an unknown terrain kind {kind!r}")
    cls = kinds[kind]
    names = {field.name for field in dataclasses.fields(cls)}
    values: dict[str, Any] = {}
    for name, value in record.items():
        if name in names:
            values[name] = tuple(map(tuple, cast(Any, value))) if name == "heights" else value
            if isinstance(value, list) and name != "heights":
                values[name] = tuple(value)
    try:
        return cls(**values)
    except (ParameterError, TypeError) as exc:
        raise TerrainError(f"run log terrain {kind!r} cannot be rebuilt: {exc}") from None
