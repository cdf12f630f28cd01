"""Every controller beside the baseline: a column each, the targets, the causal bound.

The controllers beyond the paper are held to targets of their own
(``TARGETS``), on each terrain, on the primary reference.
:mod:`analysis.bounds.causal_bound` says how much of them any causal linear
controller can reach. The tables take the result files' contents
(:mod:`.reproduction_results`).
"""

import math

from ..bounds.causal_bound import DEFAULT_MEMORY
from ..measure.metrics import METRICS, QUANTITIES, improvement
from ..measure.references import PRIMARY_REFERENCE
from ..output.tables import table
from .reproduction_results import MEMORIES, BoundRecord, ExperimentResult, Reproduction, RunRecord

# (quantity, against, threshold [%]): z and v_z RMSE against the baseline, z RMSE
# against the paper's admittance.
TARGETS = (("z", "baseline", 49.0), ("v_z", "baseline", 25.0), ("z", "admittance", 25.0))
PAPER_CONTROLLERS = ("baseline", "admittance")

TARGET_HEADERS = (
    "terrain",
    "controller",
    "status",
    *(f"{quantity} RMSE vs {against}" for quantity, against, _ in TARGETS),
    "targets",
)
EFFORT_HEADERS = ("run", "leg length [mm]", "travel [mm]", "peak knee [N m]", "RMS knee [N m]")
BOUND_HEADERS = (
    "terrain",
    "metric",
    "rigid head",
    "best causal filter, one for all",
    "best causal filter, one per terrain",
    "causal filter fitted on the other terrains",
)


def controllers_of(result: ExperimentResult) -> list[str]:
    """Controller names of a terrain's default runs (no sweep variants), in run order."""
    return [key.split("/")[1] for key in result.metrics if key.count("/") == 1]


def controller_rows(
    result: ExperimentResult, reference: str = PRIMARY_REFERENCE
) -> list[tuple[str, ...]]:
    """Metric rows, a column per controller: value (improvement over the baseline)."""
    names = controllers_of(result)
    baseline = result.metrics[f"{result.terrain}/baseline"][reference]
    rows = []
    for quantity, unit in QUANTITIES.items():
        for metric in METRICS:
            cells = []
            for name in names:
                value = result.metrics[f"{result.terrain}/{name}"][reference].value(
                    quantity, metric
                )
                gain = improvement(baseline.value(quantity, metric), value)
                cells.append(
                    f"{value:.4f}" if name == "baseline" else f"{value:.4f} ({gain:+.0f}%)"
                )
            rows.append((f"{quantity} {metric}", unit, *cells))
    return rows


def target_sentence() -> str:
    """The targets, from ``TARGETS``."""
    parts = [
        f"{quantity} RMSE at least {threshold:g}% below the {against}'s"
        for quantity, against, threshold in TARGETS
    ]
    return (
        "Targets of the controllers beyond the paper, on each terrain (primary reference): "
        + "; ".join(parts)
        + "."
    )


def target_rows(
    results: dict[str, ExperimentResult],
    runs: list[RunRecord],
    reference: str = PRIMARY_REFERENCE,
) -> list[tuple[str, ...]]:
    """Each controller beyond the paper against ``TARGETS``, per terrain.

    Args:
        results: the experiments, by terrain.
        runs: the runs' records, for where a run that did not cross ended.
        reference: the head reference the RMSEs are taken against.

    Returns:
        A row per terrain and controller: status, each target's gain, the verdict.
    """
    ends = {run.key: run.axle_x_end for run in runs}
    rows = []
    for terrain, result in results.items():
        for name in controllers_of(result):
            if name in PAPER_CONTROLLERS:
                continue
            ours = result.metrics[f"{terrain}/{name}"][reference]
            cells, met = [], True
            for quantity, against, threshold in TARGETS:
                theirs = result.metrics[f"{terrain}/{against}"][reference]
                gain = improvement(theirs.value(quantity, "RMSE"), ours.value(quantity, "RMSE"))
                met &= gain >= threshold
                cells.append(f"{gain:+.1f}% (>= {threshold:g}%)")
            status = result.statuses[f"{terrain}/{name}"]
            verdict = targets_verdict(result, name, met, ends)
            rows.append((terrain, name, status, *cells, verdict))
    return rows


def targets_verdict(
    result: ExperimentResult, name: str, met: bool, ends: dict[str, float] | None = None
) -> str:
    """The verdict: "met" only when the targets are met by runs that crossed the terrain.

    Args:
        result: the terrain's experiment.
        name: the controller held to the targets.
        met: whether its gains meet every target.
        ends: where each run's axle ended [m], by run key ("terrain/controller").

    Returns:
        "met", "NOT met", or "NOT met: " and the run, status and end of each that did not
        cross, of the run and those it is measured against ("baseline stalled at x = 0.94 m").
    """
    ends = ends or {}
    runs = (name, *dict.fromkeys(against for _, against, _ in TARGETS))
    short = []
    for run in runs:
        key = f"{result.terrain}/{run}"
        status = result.statuses[key]
        if status == "completed":
            continue
        end = ends.get(key, math.nan)
        short.append(
            f"{run} {status} at x = {end:.2f} m" if math.isfinite(end) else f"{run} {status}"
        )
    if short:
        return "NOT met: " + ", ".join(short)
    return "met" if met else "NOT met"


def effort_rows(runs: list[RunRecord]) -> list[tuple[str, ...]]:
    """What each measured run asks of the legs in the measured window: travel and knee torque."""
    return [
        (
            run.key,
            f"{1000 * run.leg_length_min:.0f} - {1000 * run.leg_length_max:.0f}",
            f"{1000 * run.travel:.0f}",
            f"{run.peak_knee_torque:.1f}",
            f"{run.rms_knee_torque:.1f}",
        )
        for run in runs
        if run.measured and not run.variant
    ]


def bound_rows(bounds: list[BoundRecord], memory: float = DEFAULT_MEMORY) -> list[tuple[str, ...]]:
    """Per terrain and quantity: the rigid head's RMSE and what the best causal filters reach."""
    return [
        (
            bound.name,
            f"{quantity} RMSE [{unit}]",
            f"{bound.baseline_rmse:.4f}",
            f"{bound.joint_rmse:.4f} ({bound.joint_improvement:+.0f}%)",
            f"{bound.own_rmse:.4f} ({bound.own_improvement:+.0f}%)",
            (
                f"{bound.held_out_rmse:.4f} ({bound.held_out_improvement:+.0f}%)"
                if math.isfinite(bound.held_out_rmse)
                else "-"
            ),
        )
        for quantity, unit in QUANTITIES.items()
        for bound in bounds
        if bound.quantity == quantity and bound.memory == memory
    ]


def memory_rows(bounds: list[BoundRecord]) -> tuple[list[tuple[str, ...]], tuple[str, ...]]:
    """(rows, headers): the one-for-all z bound [%] per terrain for each memory."""
    found = {(b.name, b.memory): b for b in bounds if b.quantity == "z"}
    terrains = list(dict.fromkeys(b.name for b in bounds))
    rows = [
        (
            name,
            *(
                f"{found[name, memory].joint_improvement:+.0f}%" if (name, memory) in found else "-"
                for memory in MEMORIES
            ),
        )
        for name in terrains
    ]
    return rows, ("terrain", *(f"{memory:g} s" for memory in MEMORIES))


BOUND_TEXT = (
    "The primary reference is a zero-phase low-pass: at every instant it already leans towards "
    "terrain the wheels have not reached. A controller without preview makes, at best, the "
    "head's height a causal filter of the wheels' path. The best such filter (least squares over "
    "the runs, {memory:g} s of memory, perfect actuation; "
    "`analysis/bounds/causal_bound.py`) bounds the RMSE any causal linear controller can "
    "reach here, whatever the robot's dynamics (fitted for "
    "z and for v_z separately). The last column, not a bound, applies the filter fitted on "
    "the other terrains to each: how one filter that has not seen the terrain does there:"
)


def suspension_section(reproduction: Reproduction) -> tuple[list[str], list[str]]:
    """The report's section on the controllers beyond the paper: (Markdown, console) lines.

    Empty when the runs hold only the baseline and the admittance.
    """
    results = reproduction.experiments
    beyond = {
        name
        for result in results.values()
        for name in controllers_of(result)
        if name not in PAPER_CONTROLLERS
    }
    if not beyond:
        return [], []
    lines = [
        "## Beyond the paper: every other controller",
        "",
        "The same sensors, balance controller and torque limits, no knowledge of the terrain. "
        "A column per controller, the improvement over the baseline in brackets.",
        "",
    ]
    console = []
    for terrain, result in results.items():
        headers = ("metric", "unit", *controllers_of(result))
        primary = controller_rows(result)
        lines += [
            f"### {terrain}",
            "",
            f"Primary reference (`{PRIMARY_REFERENCE}`):",
            "",
            table(primary, headers),
            "",
            "`world` reference:",
            "",
            table(controller_rows(result, "world"), headers),
            "",
            f"![{terrain}, every controller](figures/{terrain}_controllers.png)",
            "",
        ]
        console += [f"{terrain}, every controller:", table(primary, headers, "simple"), ""]
    targets = target_rows(results, reproduction.runs)
    lines += [
        "### Targets",
        "",
        target_sentence(),
        "",
        table(targets, TARGET_HEADERS),
        "",
        "What the runs ask of the legs (measured window):",
        "",
        table(effort_rows(reproduction.runs), EFFORT_HEADERS),
        "",
    ]
    console += ["Targets (primary reference):", table(targets, TARGET_HEADERS, "simple"), ""]
    bounds = bound_rows(reproduction.bounds)
    if not bounds:
        lines += [
            f"(No causal bound: a run's measured window is shorter than the {DEFAULT_MEMORY:g} s "
            "of memory the bound's filter uses.)",
            "",
        ]
        return lines, console
    memory, memory_headers = memory_rows(reproduction.bounds)
    lines += [
        "### What any causal controller can reach",
        "",
        BOUND_TEXT.format(memory=DEFAULT_MEMORY),
        "",
        table(bounds, BOUND_HEADERS),
        "",
        "The z bound for one gain set against the filter's memory (a longer memory lets it use "
        "periodic terrain's repetition):",
        "",
        table(memory, memory_headers),
        "",
        "Where the bound for one gain set is below a target, the target is out of reach on that "
        "terrain for every linear controller without terrain preview, and a controller's loss "
        "there is part physics, not only design. The filter fitted per terrain knows which "
        "terrain it is on: not a controller.",
        "",
    ]
    console += ["Causal bound:", table(bounds, BOUND_HEADERS, "simple"), ""]
    return lines, console
