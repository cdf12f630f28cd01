"""The target design's family ranked against the causal bound (:mod:`.target_family`).

Each design's worst ratio to the bound over a reproduction's terrains, the
best designs' rows and a sentence for the docs.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..bounds.causal_bound import DEFAULT_MEMORY
from ..measure.metrics import QUANTITIES
from .target_family import FAMILY_VARIANT

if TYPE_CHECKING:
    from ..reproduction.reproduction_results import Reproduction


def family_ratios(reproduction: Reproduction) -> dict[str, dict[str, tuple[float, float]]]:
    """Per design label, per terrain.

    Its (z, v_z) RMSE over the causal bound (one filter for all terrains, ``DEFAULT_MEMORY``);
    terrains without a bound left out.
    """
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


def family_rows(reproduction: Reproduction, count: int = 5) -> list[tuple[str, ...]]:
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


def family_headers(reproduction: Reproduction) -> tuple[str, ...]:
    """The headers of :func:`family_rows`."""
    terrains = next(iter(family_ratios(reproduction).values()), {})
    return (
        "design (legs exact, path velocity exact)",
        "worst ratio",
        *(f"{terrain} z / v_z" for terrain in terrains),
    )


def family_verdict(reproduction: Reproduction, target: float, where: str) -> str:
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
