"""What a study minimises: one metric of each run, relative to a reference run, aggregated.

A run's value is its ``quantity``'s ``metric`` against ``reference``
(:mod:`analysis.measure.run_rows`), divided by the same figure of the
``relative_to`` controller's run on the same terrain, speed and seed (run
with the study's fixed parameters only), or taken as it is when
``relative_to`` is empty. With several quantities (``quantity = ["z",
"v_z"]``) the run's value is the mean of their values: for a relative
objective, the mean of the ratios, so that each quantity weighs the same.
A trial's objective aggregates its runs' values (``mean``, ``median`` or
``max``); lower is better. A run that did not complete (it fell, stopped
short, or failed) makes its trial's objective infinite: a gain that drops
the robot on one terrain is no gain.
"""

import math
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import cast

import numpy as np

from analysis.measure.metrics import METRICS, QUANTITIES
from analysis.measure.references import PRIMARY_REFERENCE, REFERENCES
from analysis.measure.run_rows import RUN_FIGURES
from wbr_dyn.exceptions import ParameterError

AGGREGATES: dict[str, Callable[[list[float]], float]] = {
    "mean": np.mean,
    "median": np.median,
    "max": np.max,
}


@dataclass(frozen=True)
class Objective:
    """The figure a study minimises (see the module doc)."""

    quantity: str | tuple[str, ...] = "z"  # z, v_z, both, or a run figure (max_pitch, ...)
    metric: str = "RMSE"  # MAE, RMSE, P2P ("value" for a run figure)
    reference: str = PRIMARY_REFERENCE  # lowpass, world, terrain ("" for a run figure)
    relative_to: str = "baseline"  # a controller; "": the metric as it is
    aggregate: str = "mean"

    def __post_init__(self) -> None:
        if not isinstance(self.quantity, str):
            quantities = tuple(self.quantity)
            if not quantities or len(set(quantities)) != len(quantities):
                raise ParameterError(
                    f"objective.quantity {list(quantities)} must list distinct quantities"
                )
            for quantity in quantities:
                _choose("quantity", quantity, QUANTITIES)
            object.__setattr__(
                self, "quantity", quantities if len(quantities) > 1 else quantities[0]
            )
        if self.quantity in RUN_FIGURES:
            if self.metric != "value" or self.reference:
                raise ParameterError(
                    f"objective {self.quantity!r} is a run figure: metric = 'value' and no "
                    f"reference, got metric {self.metric!r}, reference {self.reference!r}"
                )
        else:
            if isinstance(self.quantity, str):
                _choose("quantity", self.quantity, (*QUANTITIES, *RUN_FIGURES))
            _choose("metric", self.metric, METRICS)
            _choose("reference", self.reference, REFERENCES)
        _choose("aggregate", self.aggregate, tuple(AGGREGATES))

    @property
    def quantities(self) -> tuple[str, ...]:
        """The quantities the objective weighs."""
        return (self.quantity,) if isinstance(self.quantity, str) else self.quantity

    @property
    def label(self) -> str:
        """E.g. ``mean z RMSE (lowpass) / baseline``, ``mean z+v_z RMSE ...``."""
        reference = f" ({self.reference})" if self.reference else ""
        relative = f" / {self.relative_to}" if self.relative_to else ""
        quantity = "+".join(self.quantities)
        return f"{self.aggregate} {quantity} {self.metric}{reference}{relative}"

    def figure(self, result: dict, quantity: str | None = None) -> float:
        """The run's metric of ``quantity`` (default: the first), NaN when it has none."""
        wanted = (quantity or self.quantities[0], self.metric, self.reference)
        for row in result.get("rows", []):
            if (row["quantity"], row["metric"], row["reference"]) == wanted:
                return float(row["value"])
        return math.nan

    def run_value(self, result: dict, reference: dict | None) -> float:
        """The run's value; infinite for a run that did not complete."""
        if result.get("outcome") != "ok" or result.get("status") != "completed":
            return math.inf
        if self.relative_to and (reference is None or reference.get("outcome") != "ok"):
            return math.inf
        values = []
        for quantity in self.quantities:
            value = self.figure(result, quantity)
            if self.relative_to:
                base = self.figure(reference, quantity)  # type: ignore[arg-type]
                value = value / base if base > 0.0 else math.nan
            values.append(value)
        value = float(np.mean(values))
        return value if math.isfinite(value) else math.inf

    def combine(self, values: list[float]) -> float:
        """The trial's objective from its runs' values."""
        if not values or any(not math.isfinite(value) for value in values):
            return math.inf
        return float(AGGREGATES[self.aggregate](values))


def objective_from(table: dict[str, object], where: str) -> Objective:
    """The ``[objective]`` table of a study file (every key optional)."""
    names = {"quantity", "metric", "reference", "relative_to", "aggregate"}
    unknown = set(table) - names
    if unknown:
        raise ParameterError(
            f"{where}: [objective] has unknown keys {sorted(unknown)}; "
            f"allowed: {', '.join(sorted(names))}"
        )
    if isinstance(table.get("quantity"), list):
        table = {**table, "quantity": tuple(cast(list, table["quantity"]))}
    elif table.get("quantity") in RUN_FIGURES:
        table = {"metric": "value", "reference": "", **table}
    try:
        return Objective(**table)  # type: ignore[arg-type]
    except ParameterError as exc:
        raise ParameterError(f"{where}: {exc}") from None


def _choose(name: str, value: object, allowed: Collection[str]) -> None:
    if value not in allowed:
        raise ParameterError(
            f"objective.{name} {value!r} is unknown; allowed: {', '.join(allowed)}"
        )
