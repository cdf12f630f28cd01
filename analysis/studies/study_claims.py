"""A study's trials against the paper's claims, in every reference frame.

The paper claims the head's z MAE and RMSE at least 49% and its z P2P at
least 35% better than the baseline's, on every terrain (``CLAIMS``). For a
trial, each of its runs is set against the baseline's run on the same
terrain, speed and seed (the objective's reference runs, which a study
relative to the baseline has), in the ``world`` frame (the paper's most
likely) and against the primary reference: improvement = 100 (1 - run / baseline) [%],
averaged over the seeds and speeds of a terrain. A terrain meets the claim
when every claimed metric reaches its threshold; a run that did not
complete meets nothing.
"""

import math

import numpy as np

from ..measure.references import PRIMARY_REFERENCE
from ..reproduction.paper_tables import CLAIMS
from .study_report import best_trials

DEFAULT_LABEL = "default"  # the trial of the shipped parameters (sim.study.trials.DEFAULT)
CLAIM_REFERENCES = ("world", PRIMARY_REFERENCE)  # the paper's likely frame, the primary
HEADERS = ("set", "trial", "terrain", "reference", *(f"{q} {m}" for q, m in CLAIMS), "claim")


def _values(rows: list[dict]) -> dict[str, dict[tuple[str, str, str], float]]:
    """Per run key, its (quantity, metric, reference) values; only completed runs."""
    found: dict[str, dict[tuple[str, str, str], float]] = {}
    for row in rows:
        if row["outcome"] == "ok" and row["status"] == "completed":
            figure = (row["quantity"], row["metric"], row["reference"])
            found.setdefault(row["key"], {})[figure] = row["value"]
    return found


def trial_improvements(
    trial: dict, rows: list[dict]
) -> dict[str, dict[str, dict[tuple[str, str], float]]]:
    """Per terrain and reference, each claimed metric's improvement [%] (NaN.

    A run or its baseline did not complete).
    """
    values = _values(rows)
    terrain_of = {row["key"]: row["terrain"] for row in rows}
    gathered: dict[str, dict[str, dict[tuple[str, str], list[float]]]] = {}
    for run in trial["runs"]:
        terrain = terrain_of.get(run["key"], "?")
        own, base = values.get(run["key"]), values.get(run["reference"] or "")
        for reference in CLAIM_REFERENCES:
            for quantity, metric in CLAIMS:
                figure = (quantity, metric, reference)
                if own is None or base is None or not base.get(figure):
                    change = math.nan
                else:
                    change = 100.0 * (1.0 - own[figure] / base[figure])
                slot = gathered.setdefault(terrain, {}).setdefault(reference, {})
                slot.setdefault((quantity, metric), []).append(change)
    return {
        terrain: {
            reference: {claim: float(np.mean(changes)) for claim, changes in claims.items()}
            for reference, claims in by_reference.items()
        }
        for terrain, by_reference in gathered.items()
    }


def meets_claims(improvements: dict[tuple[str, str], float]) -> bool:
    """Every claimed metric at or above its threshold (NaN: not met)."""
    return all(improvements[claim] >= threshold for claim, threshold in CLAIMS.items())


def claim_rows(trials: list[dict], rows: list[dict], controller: str) -> list[tuple[str, ...]]:
    """The controller's default and best, on train and holdout.

    Per terrain and reference, the improvement over the baseline in each claimed metric, and whether
    it meets them.
    """
    best = best_trials(trials)[controller]
    chosen = {DEFAULT_LABEL, best["label"], f"best ({best['label']})"}
    table = []
    for trial in trials:
        if trial["controller"] != controller or trial["label"] not in chosen:
            continue
        label = "default" if trial["label"] == DEFAULT_LABEL else f"best ({best['label']})"
        for terrain, by_reference in trial_improvements(trial, rows).items():
            for reference, improvements in by_reference.items():
                table.append(
                    (
                        trial["set"],
                        label,
                        terrain,
                        reference,
                        *(f"{improvements[claim]:+.1f}%" for claim in CLAIMS),
                        "met" if meets_claims(improvements) else "not met",
                    )
                )
    return table
