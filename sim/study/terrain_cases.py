"""A study's terrains: names, files and families, each expanded to labelled cases.

An entry of ``[terrains] train = [...]`` (or ``holdout``) is

- a name (``"flat"``, ``"slope"``, ``"rugged"``, ``"sine"``, ``"step"``): the
  built-in terrain, scaled to the robot's wheels like every run of it;
- a file (``"my_ground.toml"``, ``"profile.csv"``), relative to the study
  file's folder: taken as it is;
- a family, a table with ``kind`` and that kind's parameters, any of them a
  list: every combination, in metres as given (e.g. ``{ kind = "rugged",
  seed = [0, 1, 2] }``, ``{ kind = "step", step_height = [0.02, 0.04] }``),
  labelled by the parameters given (``step[side=left,step_height=0.02]``).

A case's ``spec`` is what it is made of (a file by its content's hash),
so that a run's key changes when its terrain does.
"""

import hashlib
import itertools
import math
from dataclasses import dataclass
from pathlib import Path

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.terrain.files import build_terrain, load_terrain, terrain_names
from wbr_dyn.terrain.kinds import Terrain

from .limits import MAX_RUNS


@dataclass(frozen=True)
class TerrainCase:
    """One terrain of a study: its label, what it is made of, and how to build it."""

    label: str
    source: str  # "name", "file" or "family"
    value: str  # the name, the file's absolute path, or the family's kind
    parameters: tuple[tuple[str, object], ...] = ()  # a family's
    content: str = ""  # a file's SHA-256

    @property
    def spec(self) -> dict[str, object]:
        """What the case is made of, for a run's key."""
        value = self.content if self.source == "file" else self.value
        return {"source": self.source, "value": value, "parameters": dict(self.parameters)}

    def resolve(self) -> "str | Terrain":
        """What the runner takes: a name, a file path, or a terrain."""
        if self.source == "family":
            return build_terrain(self.value, dict(self.parameters), self.label)
        return self.value


def terrain_cases(entries: object, folder: Path, where: str) -> tuple[TerrainCase, ...]:
    """Every case of a list of entries (see the module doc), each checked."""
    if not isinstance(entries, list):
        raise ParameterError(f"{where} must be a list of terrains, got {entries!r}")
    cases: list[TerrainCase] = []
    for entry in entries:
        cases.extend(_cases(entry, folder, where))
    labels = [case.label for case in cases]
    repeated = sorted({label for label in labels if labels.count(label) > 1})
    if repeated:
        raise ParameterError(f"{where} names a terrain twice: {', '.join(repeated)}")
    return tuple(cases)


def _cases(entry: object, folder: Path, where: str) -> list[TerrainCase]:
    if isinstance(entry, str):
        if entry in terrain_names():
            return [TerrainCase(entry, "name", entry)]
        path = (folder / entry).resolve()
        load_terrain(path)  # a bad file: a TerrainError naming it
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        return [TerrainCase(path.stem, "file", str(path), content=digest)]
    if not isinstance(entry, dict) or not isinstance(entry.get("kind"), str):
        raise ParameterError(
            f"{where}: a terrain is a name, a file, or a table with a kind, got {entry!r}"
        )
    kind = entry["kind"]
    fixed = {name: value for name, value in entry.items() if name != "kind"}
    varied = {name: value for name, value in fixed.items() if isinstance(value, list)}
    if any(not values for values in varied.values()):
        raise ParameterError(f"{where}: terrain {kind!r} has an empty list of values")
    combinations = math.prod(len(values) for values in varied.values())
    if combinations > MAX_RUNS:
        raise ParameterError(
            f"{where}: terrain {kind!r}'s lists make {combinations} terrains; a study may "
            f"have at most MAX_RUNS = {MAX_RUNS} runs (sim.study.limits): split it"
        )
    cases = []
    for combination in itertools.product(*varied.values()):
        parameters = {**fixed, **dict(zip(varied, combination, strict=True))}
        label = kind + (
            "[" + ",".join(f"{k}={_shown(v)}" for k, v in parameters.items()) + "]"
            if parameters
            else ""
        )
        build_terrain(kind, parameters, f"{where} ({label})")  # checked now, built on the worker
        cases.append(TerrainCase(label, "family", kind, tuple(sorted(parameters.items()))))
    return cases


def _shown(value: object) -> str:
    return (
        f"{value:g}"
        if isinstance(value, int | float) and not isinstance(value, bool)
        else str(value)
    )
