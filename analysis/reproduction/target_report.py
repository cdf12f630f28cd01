"""The target stabilizer in the report: against the causal bound, its own model, the world.

Three tables from the result files (:mod:`.reproduction_results`):

- every controller's RMSE over the causal bound (one filter for all
  terrains, ``DEFAULT_MEMORY``), per terrain, z and v_z: the issue's
  ``BOUND_TARGET`` for the stabilizer designed against it;
- the target stabilizer's own model beside the simulator, with the model's
  variants that remove one part at a time (:mod:`.target_prediction`);
- the ``hold`` intent on the ``world`` reference against the paper's claims.
"""

import math

from ..bounds.causal_bound import DEFAULT_MEMORY
from ..bounds.target_prediction import CONTROLLER, VARIANTS
from ..measure.metrics import QUANTITIES, improvement
from ..measure.references import PRIMARY_REFERENCE
from ..output.tables import table
from .controller_comparison import controllers_of
from .reproduction_results import ExperimentResult, Reproduction

BOUND_TARGET = 1.15  # [-] the stabilizer's RMSE over the bound, on each paper terrain
HOLDOUT_TARGET = 1.3  # [-] the same on terrain it was not designed on
HOLD_CONTROLLER = "wiener-hold"
# The paper's claims on the world reference: z MAE, RMSE and P2P better by [%].
WORLD_CLAIMS = (("MAE", 49.0), ("RMSE", 49.0), ("P2P", 35.0))
VARIANT_HEADERS = {
    "design": "model",
    "ideal_servo": "model, legs follow exactly",
    "ideal_estimator": "model, path velocity exact",
    "ideal_both": "model, both",
}
PREDICTION_HEADERS = (
    "terrain",
    "metric",
    "bound, one for all",
    "bound, per terrain",
    "filter fitted on the other terrains",
    *VARIANT_HEADERS.values(),
    "simulated",
    "simulated / bound",
)
WORLD_HEADERS = (
    "terrain",
    "status",
    *(f"z {metric} vs baseline (claim {claim:g}%)" for metric, claim in WORLD_CLAIMS),
    "v_z RMSE vs baseline",
    "leg length [mm]",
    "claims",
)


def _bounds(reproduction: Reproduction) -> dict[tuple[str, str], tuple[float, float, float]]:
    """(terrain, quantity) -> (one for all, per terrain, held out) RMSE of the causal bound."""
    return {
        key: (b.joint_rmse, b.own_rmse, b.held_out_rmse)
        for key, b in reproduction.bounds_at(DEFAULT_MEMORY).items()
    }


def _rmse(result: ExperimentResult, controller: str, quantity: str, reference: str) -> float:
    return result.metrics[f"{result.terrain}/{controller}"][reference].value(quantity, "RMSE")


def ratio_rows(reproduction: Reproduction) -> tuple[list[tuple[str, ...]], tuple[str, ...]]:
    """(rows, headers): per terrain and quantity, each controller's RMSE over the bound."""
    bounds = _bounds(reproduction)
    rows, names = [], []
    for terrain, result in reproduction.experiments.items():
        names = controllers_of(result)
        for quantity in QUANTITIES:
            if (terrain, quantity) not in bounds:
                continue
            joint = bounds[terrain, quantity][0]
            rows.append(
                (
                    terrain,
                    f"{quantity} RMSE",
                    *(
                        f"{_rmse(result, name, quantity, PRIMARY_REFERENCE) / joint:.2f}"
                        for name in names
                    ),
                )
            )
    return rows, ("terrain", "metric", *names)


def prediction_rows(reproduction: Reproduction) -> list[tuple[str, ...]]:
    """Per terrain and quantity: the bound, the model's variants, the simulator's RMSE."""
    bounds = _bounds(reproduction)
    found = {(p.name, p.variant): p for p in reproduction.predictions}
    rows = []
    for terrain, result in reproduction.experiments.items():
        if (terrain, "design") not in found or CONTROLLER not in controllers_of(result):
            continue
        for quantity, unit in QUANTITIES.items():
            if (terrain, quantity) not in bounds:
                continue
            joint, own, held_out = bounds[terrain, quantity]
            simulated = _rmse(result, CONTROLLER, quantity, PRIMARY_REFERENCE)
            models = (getattr(found[terrain, v], f"{quantity}_rmse") for v in VARIANTS)
            rows.append(
                (
                    terrain,
                    f"{quantity} RMSE [{unit}]",
                    f"{joint:.4f}",
                    f"{own:.4f}",
                    f"{held_out:.4f} ({held_out / joint:.2f})" if math.isfinite(held_out) else "-",
                    *(f"{value:.4f} ({value / joint:.2f})" for value in models),
                    f"{simulated:.4f}",
                    f"{simulated / joint:.2f}",
                )
            )
    return rows


def world_rows(reproduction: Reproduction) -> list[tuple[str, ...]]:
    """Per terrain: the hold intent's world-reference improvements and the claims' verdict."""
    rows = []
    lengths = {run.key: (run.leg_length_min, run.leg_length_max) for run in reproduction.runs}
    for terrain, result in reproduction.experiments.items():
        if HOLD_CONTROLLER not in controllers_of(result):
            continue
        base = result.metrics[f"{terrain}/baseline"]["world"]
        hold = result.metrics[f"{terrain}/{HOLD_CONTROLLER}"]["world"]
        gains = [improvement(base.value("z", m), hold.value("z", m)) for m, _ in WORLD_CLAIMS]
        met = all(gain >= claim for gain, (_, claim) in zip(gains, WORLD_CLAIMS, strict=True))
        shortest, longest = lengths[f"{terrain}/{HOLD_CONTROLLER}"]
        rows.append(
            (
                terrain,
                result.statuses[f"{terrain}/{HOLD_CONTROLLER}"],
                *(f"{gain:+.0f}%" for gain in gains),
                f"{improvement(base.value('v_z', 'RMSE'), hold.value('v_z', 'RMSE')):+.0f}%",
                f"{1000 * shortest:.0f}-{1000 * longest:.0f}",
                "met" if met else "not met",
            )
        )
    return rows


def target_section(reproduction: Reproduction) -> tuple[list[str], list[str]]:
    """The report's section on the target stabilizer.

    (Markdown, console) lines; empty without its runs.
    """
    predictions = prediction_rows(reproduction)
    world = world_rows(reproduction)
    if not predictions and not world:
        return [], []
    ratios, ratio_headers = ratio_rows(reproduction)
    lines = [
        "## The target stabilizer against the limit",
        "",
        f"Every controller's RMSE over the causal bound (primary reference, one filter for all "
        f"terrains, {DEFAULT_MEMORY:g} s of memory); the target for `{CONTROLLER}` is "
        f"{BOUND_TARGET:g} or less:",
        "",
        table(ratios, ratio_headers),
        "",
    ]
    console = ["RMSE over the causal bound:", table(ratios, ratio_headers, "simple"), ""]
    if predictions:
        lines += [
            f"`{CONTROLLER}`'s own model (no simulator) on the baseline run's wheel path, its "
            "ratio to the bound in brackets; the variants remove the leg servo's lag and the "
            "estimator's washouts; what is left with both removed is the design spectrum's "
            "limit on this terrain. The filter fitted on the other terrains (least squares, "
            "applied to this one; not a bound) is one design that has not seen it:",
            "",
            table(predictions, PREDICTION_HEADERS),
            "",
        ]
        console += ["Target stabilizer, model:", table(predictions, PREDICTION_HEADERS, "simple")]
    if world:
        lines += [
            f"`{HOLD_CONTROLLER}` on the `world` reference (the head's settled start height), "
            "against the paper's claims:",
            "",
            table(world, WORLD_HEADERS),
            "",
        ]
        console += ["", "Hold intent, world reference:", table(world, WORLD_HEADERS, "simple")]
    return lines, [*console, ""]


def verdict(
    reproduction: Reproduction,
    target: float = BOUND_TARGET,
    where: str = "paper terrains",
    hold: bool = True,
) -> str:
    """Sentences.

    The target stabilizer's ratios to the bound per terrain against ``target``, and (``hold``) on
    how many terrains the hold intent meets the world claims.
    """
    bounds = _bounds(reproduction)
    found: dict[str, list[float]] = {}
    for terrain, result in reproduction.experiments.items():
        if CONTROLLER in controllers_of(result):
            found[terrain] = [
                _rmse(result, CONTROLLER, q, PRIMARY_REFERENCE) / bounds[terrain, q][0]
                for q in QUANTITIES
                if (terrain, q) in bounds
            ]
    ratios = "; ".join(
        f"{terrain} {' / '.join(f'{r:.2f}' for r in pair)}" for terrain, pair in found.items()
    )
    within = [terrain for terrain, pair in found.items() if all(r <= target for r in pair)]
    text = (
        f"`{CONTROLLER}`'s z / v_z RMSE over the causal bound on the {where} (target "
        f"{target:g} or less): {ratios}: met on {len(within)} of {len(found)}."
    )
    held_out = {
        terrain: [bounds[terrain, q][2] / bounds[terrain, q][0] for q in QUANTITIES]
        for terrain in found
        if all(math.isfinite(bounds.get((terrain, q), (0.0, 0.0, math.nan))[2]) for q in QUANTITIES)
    }
    if held_out:
        text += (
            " The least-squares causal filter fitted on the other terrains (one design that "
            "has not seen the terrain, not a bound) reaches "
            + "; ".join(
                f"{terrain} {' / '.join(f'{r:.2f}' for r in pair)}"
                for terrain, pair in held_out.items()
            )
            + " times the bound on each."
        )
    world = world_rows(reproduction) if hold else []
    if world:
        met = sum(row[-1] == "met" for row in world)
        text += (
            f" `{HOLD_CONTROLLER}` meets the paper's claims on the world reference on {met} of "
            f"{len(world)} {where}."
        )
    return text
