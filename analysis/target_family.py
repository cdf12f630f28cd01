"""The target design's family against the causal bound, at its best.

The shipped design (:mod:`wbr_dyn.control.wiener_target`) is one point of a
family (:func:`~analysis.design_family.design_family`: the spectrum's
waviness, its grade, the velocity weight). Each design of the family is run
through the model of :mod:`.target_prediction` on every terrain of a
reproduction with the legs following their reference exactly and the wheels'
path velocity known exactly (``ideal_both``): what is left is the design's
own ratio to the causal bound, z_d / Z_bound and v_d / V_bound per terrain.
The family's best design is the one whose worst ratio over the terrains is
least: chosen on those very terrains, with perfect legs and estimate, it is
what a design of this family could reach there at most, in the model. Where
that worst ratio stays above the stabilizer's target, no choice of the
family's spectrum or weight meets the target, before the simulator's noise,
pitch and contact are counted.
"""

from typing import TYPE_CHECKING

from .causal_bound import DEFAULT_MEMORY
from .design_family import design_family
from .metrics import QUANTITIES
from .target_prediction import (
    PredictionInputs,
    PredictionRecord,
    ideal_variant,
    prediction_setting,
)

if TYPE_CHECKING:
    from .reproduction_results import Reproduction

FAMILY_VARIANT = "family: "  # PredictionRecord.variant's prefix, the design's label after it
IDEAL = "ideal_both"  # the model variant every design of the family is rated in


def family_records(name: str, inputs: PredictionInputs) -> list[PredictionRecord]:
    """Per design of the family around the ``wiener-target`` run's, its ``IDEAL`` model
    RMSE on terrain ``name``."""
    parameters, servo, travel = prediction_setting(inputs.target_log, inputs.robot)
    records = []
    for label, design in design_family(parameters.design).items():
        ideal, ideal_servo = ideal_variant(design, servo, IDEAL)
        records.append(
            PredictionRecord(name, FAMILY_VARIANT + label, *inputs.rmse(ideal, ideal_servo, travel))
        )
    return records


def family_ratios(reproduction: "Reproduction") -> dict[str, dict[str, tuple[float, float]]]:
    """Per design label, per terrain: its (z, v_z) RMSE over the causal bound (one
    filter for all terrains, ``DEFAULT_MEMORY``); terrains without a bound left out."""
    bounds = {key: b.joint_rmse for key, b in reproduction.bounds_at(DEFAULT_MEMORY).items()}
    found: dict[str, dict[str, tuple[float, float]]] = {}
    for record in reproduction.predictions:
        if not record.variant.startswith(FAMILY_VARIANT):
            continue
        if not all((record.name, q) in bounds for q in QUANTITIES):
            continue
        label = record.variant.removeprefix(FAMILY_VARIANT)
        found.setdefault(label, {})[record.name] = (
            record.z_rmse / bounds[record.name, "z"],
            record.v_z_rmse / bounds[record.name, "v_z"],
        )
    return found


def _worst(ratios: dict[str, tuple[float, float]]) -> float:
    """The largest ratio of a design over the terrains and both quantities."""
    return max(max(pair) for pair in ratios.values())


def family_rows(reproduction: "Reproduction", count: int = 5) -> list[tuple[str, ...]]:
    """The ``count`` designs of least worst ratio: label, worst, each terrain's z / v_z."""
    ranked = sorted(
        family_ratios(reproduction).items(),
        key=lambda item: _worst(item[1]),
    )
    return [
        (
            label,
            f"{_worst(ratios):.2f}",
            *(f"{z:.2f} / {v_z:.2f}" for z, v_z in ratios.values()),
        )
        for label, ratios in ranked[:count]
    ]


def family_headers(reproduction: "Reproduction") -> tuple[str, ...]:
    """The headers of :func:`family_rows`."""
    terrains = next(iter(family_ratios(reproduction).values()), {})
    return (
        "design (legs exact, path velocity exact)",
        "worst ratio",
        *(f"{terrain} z / v_z" for terrain in terrains),
    )


def family_verdict(reproduction: "Reproduction", target: float, where: str) -> str:
    """A sentence: the family's best worst ratio on the terrains against ``target``."""
    ratios = family_ratios(reproduction)
    if not ratios:
        return ""
    worst = {label: _worst(r) for label, r in ratios.items()}
    best = min(worst, key=worst.get)
    within = sum(value <= target for value in worst.values())
    terrains = "; ".join(f"{t} {z:.2f} / {v:.2f}" for t, (z, v) in ratios[best].items())
    return (
        f"Of the {len(ratios)} designs of the family, run in the model with the legs following "
        "exactly and the path velocity exact, and chosen on the "
        f"{where} themselves, {within} keep every z and v_z RMSE within {target:g} times the "
        f"bound; the best ({best}) reaches a worst ratio of {worst[best]:.2f} ({terrains})."
    )
