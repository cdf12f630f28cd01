"""A trial: one controller with one set of parameter values, on one terrain set.

Its runs are every terrain case x speed x seed, each with its reference
run (the objective's ``relative_to`` controller, the study's fixed
parameters only) on the same terrain, speed and seed. Reference runs are
shared by every trial that needs them: the run pool runs each key once.
"""

import math
from dataclasses import dataclass, field

from .objective import Objective
from .run_pool import RunPool
from .run_spec import RunSpec
from .study_file import Study
from .terrain_cases import TerrainCase

DEFAULT = "default"  # the label of the trial with the controller's shipped parameters


@dataclass
class Trial:
    """A trial's definition, its runs' keys, and once complete, its objective."""

    number: int
    label: str  # "default", "grid 3", "random 7", "optuna 12", "best"
    controller: str
    parameters: dict[str, object]
    terrain_set: str  # "train" or "holdout"
    runs: list[tuple[str, str | None]] = field(default_factory=list)  # (run key, reference key)
    objective: float = math.nan
    values: dict[str, float] = field(default_factory=dict)  # run key -> its value

    def request(self, study: Study, pool: RunPool) -> None:
        """Ask the pool for every run of the trial."""
        cases = study.train if self.terrain_set == "train" else study.holdout
        for spec in trial_specs(study, self.controller, self.parameters, cases):
            reference = None
            if study.objective.relative_to:
                reference = pool.request(reference_spec(study, spec))
            self.runs.append((pool.request(spec), reference))

    def ready(self, pool: RunPool) -> bool:
        """True once every run of the trial, and its reference run, has a result."""
        return all(
            key in pool.results and (ref is None or ref in pool.results) for key, ref in self.runs
        )

    def finish(self, objective: Objective, pool: RunPool) -> float:
        """The trial's objective from its runs' results."""
        for key, ref in self.runs:
            reference = pool.results[ref] if ref is not None else None
            self.values[key] = objective.run_value(pool.results[key], reference)
        self.objective = objective.combine(list(self.values.values()))
        return self.objective

    def record(self) -> dict[str, object]:
        """The trial as plain data (``trials.json`` through :func:`json_trial`)."""
        return {
            "number": self.number,
            "label": self.label,
            "controller": self.controller,
            "parameters": self.parameters,
            "set": self.terrain_set,
            "objective": self.objective,
            "runs": [
                {"key": key, "reference": ref, "value": self.values.get(key, math.nan)}
                for key, ref in self.runs
            ],
        }


# Why a trial's objective or a run's value is not a number, in trials.json (standard
# JSON has no infinity): by the objective's conventions (objective.py).
NOT_A_NUMBER = {"infinite": "a run did not complete", "undefined": "its reference is zero"}


def json_trial(record: dict) -> dict:
    """A trial's :meth:`Trial.record` for ``trials.json``, its numbers by :func:`json_value`."""
    objective = record["objective"]
    return {
        **{k: v for k, v in record.items() if k not in ("objective", "runs")},
        **json_value("objective", objective),
        "runs": [
            {k: v for k, v in run.items() if k != "value"} | json_value("value", run["value"])
            for run in record["runs"]
        ],
    }


def json_value(name: str, value: float) -> dict[str, object]:
    """``{name.

    Value}``, or, for a value that is not finite, ``{name: None, name + "_status": why}``
    (:data:`NOT_A_NUMBER`); ``analysis.studies.study_report`` reads it back.
    """
    if math.isfinite(value):
        return {name: value}
    kind = "undefined" if math.isnan(value) else "infinite"
    return {name: None, f"{name}_status": f"{kind}: {NOT_A_NUMBER[kind]}"}


def trial_specs(
    study: Study, controller: str, parameters: dict[str, object], cases: tuple[TerrainCase, ...]
) -> list[RunSpec]:
    """Every run of one trial (see the module doc)."""
    return [
        RunSpec(
            case,
            controller,
            tuple(sorted(parameters.items())),
            study.fixed,
            seed,
            speed,
            study.robot,
        )
        for case in cases
        for speed in study.speeds
        for seed in study.seeds
    ]


def reference_spec(study: Study, spec: RunSpec) -> RunSpec:
    """The objective's reference run beside ``spec``."""
    return RunSpec(
        spec.terrain,
        study.objective.relative_to,
        (),
        study.fixed,
        spec.seed,
        spec.speed,
        study.robot,
    )
