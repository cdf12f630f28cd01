"""A stress-matrix study's cells.

Each controller on each terrain and speed, against the baseline on the same terrain, speed and seed.

A cell is a controller with one trial's parameters (a study's varied
parameters: a payload, a bias) on one terrain at one speed, over the
study's seeds; its baseline runs with the same parameters, or with none
when the study has no such baseline run (its objective's reference runs,
when the parameters are the studied controller's own gains).
Its figures: how many runs fell, the worst pitch [rad], the largest leg
travel [m], and the head's z and v_z RMSE against the primary reference
relative to the baseline's run on the same terrain, speed and seed (the
mean of the ratios over the seeds whose runs both completed; NaN when
none did), and the z RMSE's excess over the baseline's [m] (the mean of
the differences over the same seeds). A cell is *harmless* when its z
ratio is at most ``HARM_MARGIN`` and *better* when its v_z ratio is at most ``BETTER_RATIO``
(the robustness targets' do-no-harm rule).
"""

import math
from dataclasses import dataclass

import numpy as np

from ..measure.references import PRIMARY_REFERENCE
from .robustness_summary import SEVERITY, label_fields, runs_by_key, terrain_family

HARM_MARGIN = 1.10  # [-] z RMSE at most 10% above the baseline's
BETTER_RATIO = 0.75  # [-] v_z RMSE at least 25% below the baseline's
CELL_SUMMARY_HEADERS = (
    "controller",
    "family",
    "parameters",
    "cells",
    "fall rate",
    "worst pitch [rad]",
    "largest travel [mm]",
    "median z / baseline",
    "z within 10%",
    "median v_z / baseline",
    "v_z 25% better",
)


@dataclass(frozen=True)
class Cell:
    """One controller on one terrain at one speed, over the seeds (see the module doc)."""

    controller: str
    family: str
    parameters: str  # the trial's, "name=value, ..." ("" for the shipped ones)
    terrain: str
    severity: float  # [m] or [rad] along the family's axis (``SEVERITY``), unsigned
    speed: float  # [m/s]
    runs: int
    fell: int
    worst_pitch: float  # [rad]
    travel: float  # [m]
    z_ratio: float  # [-]
    v_z_ratio: float  # [-]
    z_excess: float = math.nan  # [m] z RMSE minus the baseline's
    stalled: int = 0  # runs whose wheels stopped short of the terrain's end
    completed: int = 0  # runs that crossed the terrain (sim.run_status)


def _pair(run: dict, base: dict | None, quantity: str) -> tuple[float, float]:
    """(own, baseline's) RMSE of ``quantity``; NaN unless both runs completed."""
    figure = (quantity, "RMSE", PRIMARY_REFERENCE)
    if base is None or not (run["completed"] and base["completed"]):
        return math.nan, math.nan
    return run["values"].get(figure, math.nan), base["values"].get(figure, math.nan)


def _ratio(own: float, reference: float) -> float:
    return own / reference if reference > 0.0 else math.nan


def study_cells(rows: list[dict], baseline: str = "baseline") -> list[Cell]:
    """Every cell of a study's table (see the module doc)."""
    runs = runs_by_key(rows)
    bases = {
        (run["parameters"], run["terrain"], run["speed"], run["seed"]): run
        for run in runs.values()
        if run["controller"] == baseline
    }
    grouped: dict[tuple[str, str, str, float], list[dict]] = {}
    for run in runs.values():
        cell = (run["controller"], run["parameters"], run["terrain"], run["speed"])
        grouped.setdefault(cell, []).append(run)
    cells = []
    for (controller, parameters, terrain, speed), members in grouped.items():
        kind, fields = label_fields(terrain)
        z, v_z, excess = [], [], []
        for run in members:
            base = bases.get((parameters, terrain, speed, run["seed"])) or bases.get(
                ("", terrain, speed, run["seed"])
            )
            own, reference = _pair(run, base, "z")
            z.append(_ratio(own, reference))
            excess.append(own - reference)
            v_z.append(_ratio(*_pair(run, base, "v_z")))
        pitches = [run["values"].get(("max_pitch", "value", ""), math.nan) for run in members]
        travels = [run["values"].get(("travel", "value", ""), math.nan) for run in members]
        cells.append(
            Cell(
                controller,
                terrain_family(terrain),
                parameters,
                terrain,
                abs(float(fields.get(SEVERITY.get(kind, ""), "nan"))),
                float(speed),
                len(members),
                sum(run["fell"] for run in members),
                _largest(pitches),
                _largest(travels),
                _mean(z),
                _mean(v_z),
                _mean(excess),
                sum(run["status"] == "stalled" for run in members),
                sum(bool(run["completed"]) for run in members),
            )
        )
    return sorted(
        cells,
        key=lambda c: (c.controller, c.family, c.parameters, c.severity, c.terrain, c.speed),
    )


def _mean(values: list[float]) -> float:
    finite = [value for value in values if math.isfinite(value)]
    return float(np.mean(finite)) if finite else math.nan


def _largest(values: list[float]) -> float:
    finite = [value for value in values if math.isfinite(value)]
    return max(finite) if finite else math.nan


def cell_summary_rows(cells: list[Cell]) -> list[tuple[str, ...]]:
    """Per controller, family and parameters (``CELL_SUMMARY_HEADERS``).

    The share of runs that fell, the worst pitch and travel, the median ratios, and the shares of
    cells harmless and better (of the cells whose ratios are defined).
    """
    grouped: dict[tuple[str, str, str], list[Cell]] = {}
    for cell in cells:
        grouped.setdefault((cell.controller, cell.family, cell.parameters), []).append(cell)
    table = []
    for (controller, family, parameters), members in grouped.items():
        runs = sum(cell.runs for cell in members)
        z = [cell.z_ratio for cell in members if math.isfinite(cell.z_ratio)]
        v_z = [cell.v_z_ratio for cell in members if math.isfinite(cell.v_z_ratio)]
        table.append(
            (
                controller,
                family,
                parameters or "(shipped)",
                str(len(members)),
                f"{sum(cell.fell for cell in members) / runs:.0%}",
                _text(_largest([cell.worst_pitch for cell in members]), "{:.3f}"),
                _text(1000.0 * _largest([cell.travel for cell in members]), "{:.0f}"),
                _text(float(np.median(z)) if z else math.nan, "{:.2f}"),
                _share([ratio <= HARM_MARGIN for ratio in z]),
                _text(float(np.median(v_z)) if v_z else math.nan, "{:.2f}"),
                _share([ratio <= BETTER_RATIO for ratio in v_z]),
            )
        )
    return table


def _text(value: float, form: str) -> str:
    return form.format(value) if math.isfinite(value) else "-"


def _share(flags: list[bool]) -> str:
    return f"{sum(flags) / len(flags):.0%}" if flags else "-"
