"""What a study minimises: one metric of each run, relative to a reference run, aggregated.

A run's value is its ``quantity``'s ``metric`` against ``reference``
(:mod:`analysis.run_rows`), divided by the same figure of the
``relative_to`` controller's run on the same terrain, speed and seed (run
with the study's fixed parameters only), or taken as it is when
``relative_to`` is empty. A trial's objective aggregates its runs' values
(``mean``, ``median`` or ``max``); lower is better. A run that did not
complete (it fell, stopped short, or failed) makes its trial's objective
infinite: a gain that drops the robot on one terrain is no gain.
"""

import math
from dataclasses import dataclass

import numpy as np

from analysis.metrics import METRICS, QUANTITIES
from analysis.references import PRIMARY_REFERENCE, REFERENCES
from analysis.run_rows import RUN_FIGURES
from wbr_dyn.exceptions import ParameterError

AGGREGATES = {"mean": np.mean, "median": np.median, "max": np.max}


@dataclass(frozen=True)
class Objective:
    """The figure a study minimises (see the module doc)."""

    quantity: str = "z"  # z, v_z, or a run figure (max_pitch, travel, peak_knee_torque)
    metric: str = "RMSE"  # MAE, RMSE, P2P ("value" for a run figure)
    reference: str = PRIMARY_REFERENCE  # lowpass, world, terrain ("" for a run figure)
    relative_to: str = "baseline"  # a controller; "": the metric as it is
    aggregate: str = "mean"

    def __post_init__(self) -> None:
        if self.quantity in RUN_FIGURES:
            if self.metric != "value" or self.reference:
                raise ParameterError(
                    f"objective {self.quantity!r} is a run figure: metric = 'value' and no "
                    f"reference, got metric {self.metric!r}, reference {self.reference!r}"
                )
        else:
            _choose("quantity", self.quantity, (*QUANTITIES, *RUN_FIGURES))
            _choose("metric", self.metric, METRICS)
            _choose("reference", self.reference, REFERENCES)
        _choose("aggregate", self.aggregate, tuple(AGGREGATES))

    @property
    def label(self) -> str:
        """E.g. ``mean z RMSE (lowpass) / baseline``."""
        reference = f" ({self.reference})" if self.reference else ""
        relative = f" / {self.relative_to}" if self.relative_to else ""
        return f"{self.aggregate} {self.quantity} {self.metric}{reference}{relative}"

    def figure(self, result: dict) -> float:
        """The run's metric, NaN when it has none."""
        for row in result.get("rows", []):
            if (row["quantity"], row["metric"], row["reference"]) == (
                self.quantity,
                self.metric,
                self.reference,
            ):
                return float(row["value"])
        return math.nan

    def run_value(self, result: dict, reference: dict | None) -> float:
        """The run's value; infinite for a run that did not complete."""
        if result.get("outcome") != "ok" or result.get("status") != "completed":
            return math.inf
        value = self.figure(result)
        if self.relative_to:
            if reference is None or reference.get("outcome") != "ok":
                return math.inf
            base = self.figure(reference)
            value = value / base if base > 0.0 else math.nan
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
    if table.get("quantity") in RUN_FIGURES:
        table = {"metric": "value", "reference": "", **table}
    try:
        return Objective(**table)  # type: ignore[arg-type]
    except ParameterError as exc:
        raise ParameterError(f"{where}: {exc}") from None


def _choose(name: str, value: object, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ParameterError(
            f"objective.{name} {value!r} is unknown; allowed: {', '.join(allowed)}"
        )
