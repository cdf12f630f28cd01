"""What a study varies: each parameter a list, a range, or a distribution.

A parameter is named by its dotted ``--set`` name and given in the study
file as one of

- a list ``[a, b, c]``: these values (a grid takes each, a random draw
  picks one, Optuna treats them as categories);
- a range ``{ low = a, high = b, count = n }`` (``log = true`` for
  geometric spacing, ``integer = true`` for whole numbers): n points from a
  to b for a grid, a uniform (log-uniform) draw on [a, b] otherwise;
- a distribution ``{ low = a, high = b }`` (uniform, or log-uniform with
  ``log = true``) or ``{ mean = m, std = s }`` (normal, for Monte Carlo):
  random and optimize studies only, a grid needs finite values.
"""

import math
from dataclasses import dataclass

import numpy as np

from wbr_dyn.exceptions import ParameterError

from .limits import MAX_RUNS

_KEYS = {"low", "high", "count", "log", "integer", "mean", "std"}


@dataclass(frozen=True)
class ParameterSpec:
    """One varied parameter.

    ``choices``, or [low, high] (with ``count`` for a grid), or a normal distribution (mean, std).
    """

    name: str
    choices: tuple[object, ...] = ()
    low: float = math.nan
    high: float = math.nan
    count: int = 0  # grid points of a range; 0: a distribution
    log: bool = False
    integer: bool = False
    mean: float = math.nan
    std: float = math.nan

    @property
    def kind(self) -> str:
        """``choices``, ``range`` or ``normal``."""
        if self.choices:
            return "choices"
        return "normal" if math.isfinite(self.mean) else "range"

    def grid_values(self) -> tuple[object, ...]:
        """The values a grid takes (a range needs ``count``)."""
        if self.kind == "choices":
            return self.choices
        if self.kind == "normal" or self.count == 0:
            raise ParameterError(
                f"parameter {self.name!r}: a grid needs finite values (a list, or a range "
                "with count = n), not a distribution"
            )
        spaced = np.geomspace if self.log else np.linspace
        values = spaced(self.low, self.high, self.count)
        return tuple(round(float(v)) if self.integer else float(v) for v in values)

    def sample(self, rng: np.random.Generator) -> object:
        """One random draw."""
        if self.kind == "choices":
            return self.choices[int(rng.integers(len(self.choices)))]
        if self.kind == "normal":
            value = float(rng.normal(self.mean, self.std))
        elif self.log:
            value = float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))
        else:
            value = float(rng.uniform(self.low, self.high))
        return round(value) if self.integer else value

    def suggest(self, trial: object) -> object:
        """Optuna's suggestion for ``trial`` (an ``optuna.Trial``)."""
        if self.kind == "choices":
            return trial.suggest_categorical(self.name, list(self.choices))  # type: ignore[attr-defined]
        if self.kind == "normal":
            raise ParameterError(
                f"parameter {self.name!r}: optimize needs a list or a range, not a normal "
                "distribution"
            )
        if self.integer:
            return trial.suggest_int(self.name, int(self.low), int(self.high), log=self.log)  # type: ignore[attr-defined]
        return trial.suggest_float(self.name, self.low, self.high, log=self.log)  # type: ignore[attr-defined]


def parameter_spec(name: str, value: object, where: str) -> ParameterSpec:
    """A parameter's spec from its study-file value (see the module doc)."""
    if isinstance(value, list):
        if not value:
            raise ParameterError(f"{where}: parameter {name!r} has an empty list of values")
        return ParameterSpec(name, choices=tuple(value))
    if not isinstance(value, dict):
        raise ParameterError(
            f"{where}: parameter {name!r} must be a list, a range {{low, high, count}} or a "
            f"distribution {{low, high}} / {{mean, std}}, got {value!r}"
        )
    unknown = set(value) - _KEYS
    if unknown:
        raise ParameterError(
            f"{where}: parameter {name!r} has unknown keys {sorted(unknown)}; "
            f"allowed: {', '.join(sorted(_KEYS))}"
        )
    flags = {key: value.get(key, False) for key in ("log", "integer")}
    for key, flag in flags.items():
        if not isinstance(flag, bool):
            raise ParameterError(f"{where}: {name}.{key} must be true or false, got {flag!r}")
    if "mean" in value or "std" in value:
        mean, std = _number(value, "mean", name, where), _number(value, "std", name, where)
        if not std > 0.0:
            raise ParameterError(f"{where}: {name}.std must be > 0, got {std!r}")
        return ParameterSpec(name, mean=mean, std=std, integer=flags["integer"])
    low, high = _number(value, "low", name, where), _number(value, "high", name, where)
    if not low < high:
        raise ParameterError(f"{where}: {name} needs low < high, got [{low}, {high}]")
    if flags["log"] and low <= 0.0:
        raise ParameterError(f"{where}: {name} with log = true needs low > 0, got {low}")
    count = value.get("count", 0)
    if not isinstance(count, int) or isinstance(count, bool) or count < 0 or count == 1:
        raise ParameterError(f"{where}: {name}.count must be an integer >= 2, got {count!r}")
    if count > MAX_RUNS:
        raise ParameterError(
            f"{where}: {name}.count = {count} is more than a study's MAX_RUNS = {MAX_RUNS} runs"
        )
    return ParameterSpec(name, low=low, high=high, count=count, **flags)


def _number(value: dict, key: str, name: str, where: str) -> float:
    number = value.get(key)
    if isinstance(number, bool) or not isinstance(number, int | float) or not math.isfinite(number):
        raise ParameterError(f"{where}: {name}.{key} must be a finite number, got {number!r}")
    return float(number)
