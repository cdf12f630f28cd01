"""Every controller beside the baseline: a column each, the targets, the causal bound.

The controllers beyond the paper are held to targets of their own, on each
paper terrain: z RMSE at least 49% and v_z RMSE at least 25% better than the
baseline, and z RMSE at least 25% below the paper's admittance, on the
primary reference. :mod:`analysis.causal_bound` says how much of the z
target any causal linear controller can reach on these terrains.
"""

from pathlib import Path

import numpy as np

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

from .causal_bound import DEFAULT_MEMORY, BoundSignals, CausalBound, causal_bounds
from .figures import plot_controllers
from .metrics import METRICS, QUANTITIES, improvement, measured_window
from .references import PRIMARY_REFERENCE, head_reference
from .tables import table

# (quantity, against, threshold [%]): z and v_z RMSE against the baseline, z RMSE
# against the paper's admittance.
TARGETS = (("z", "baseline", 49.0), ("v_z", "baseline", 25.0), ("z", "admittance", 25.0))


def controllers_of(metrics: dict[str, dict], terrain: str) -> list[str]:
    """Controller names of a terrain's default runs (no sweep variants), in run order."""
    return [key.split("/")[1] for key in metrics if key.count("/") == 1 and key.startswith(terrain)]


def controller_rows(result, reference: str = PRIMARY_REFERENCE) -> list[tuple[str, ...]]:
    """Metric rows, a column per controller: value (improvement over the baseline)."""
    names = controllers_of(result.metrics, result.terrain)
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


def target_rows(results: dict, reference: str = PRIMARY_REFERENCE) -> list[tuple[str, ...]]:
    """Each controller beyond the paper against the module's targets, per terrain."""
    rows = []
    for terrain, result in results.items():
        names = controllers_of(result.metrics, terrain)
        if "baseline" not in names or "admittance" not in names:
            continue
        for name in names:
            if name in ("baseline", "admittance"):
                continue
            ours = result.metrics[f"{terrain}/{name}"][reference]
            cells, met = [], True
            for quantity, against, threshold in TARGETS:
                theirs = result.metrics[f"{terrain}/{against}"][reference]
                gain = improvement(theirs.value(quantity, "RMSE"), ours.value(quantity, "RMSE"))
                met &= gain >= threshold
                cells.append(f"{gain:+.1f}% (>= {threshold:g}%)")
            status = result.statuses[f"{terrain}/{name}"]
            rows.append((terrain, name, status, *cells, "met" if met else "NOT met"))
    return rows


TARGET_HEADERS = (
    "terrain",
    "controller",
    "status",
    "z RMSE vs baseline",
    "v_z RMSE vs baseline",
    "z RMSE vs admittance",
    "targets",
)


def effort_rows(logs: dict[str, RunLog], terrains: dict[str, Terrain]) -> list[tuple[str, ...]]:
    """What each run asks of the legs in the measured window: travel and knee torque."""
    rows = []
    for key, log in logs.items():
        if key.count("/") != 1:
            continue
        mask = measured_window(log, terrains[key.split("/")[0]])
        length = log["leg_length"][mask]
        knees = np.abs(log["joint_torques"][mask][:, [1, 4]])
        rows.append(
            (
                key,
                f"{1000 * length.min():.0f} - {1000 * length.max():.0f}",
                f"{1000 * np.ptp(length.mean(axis=1)):.0f}",
                f"{knees.max():.1f}",
                f"{np.sqrt(np.mean(knees**2)):.1f}",
            )
        )
    return rows


EFFORT_HEADERS = ("run", "leg length [mm]", "travel [mm]", "peak knee [N m]", "RMS knee [N m]")


def baseline_bounds(
    logs: dict[str, RunLog],
    terrains: dict[str, Terrain],
    radius: float,
    quantity: str = "z",
    memory: float = DEFAULT_MEMORY,
) -> list[CausalBound]:
    """The causal bound on the primary reference, from each terrain's baseline run.

    ``quantity`` "z" bounds the head's height, "v_z" its vertical velocity
    (the same filters act on the derivatives; the fit weighs their errors).
    """
    runs = []
    for terrain_name, terrain in terrains.items():
        log = logs.get(f"{terrain_name}/baseline")
        if log is None:
            continue
        signals = []
        for name in ("terrain", PRIMARY_REFERENCE):
            reference = head_reference(log, terrain, radius, name)
            signals.append(reference.height if quantity == "z" else reference.velocity)
        window = measured_window(log, terrain)
        runs.append(BoundSignals(terrain_name, log.time, *signals, window))
    return causal_bounds(runs, memory=memory) if runs else []


def bound_rows(bounds: dict[str, list[CausalBound]]) -> list[tuple[str, ...]]:
    """Per terrain and quantity: the rigid head's RMSE and what the best causal filters reach."""
    rows = []
    for quantity, unit in QUANTITIES.items():
        for bound in bounds.get(quantity, []):
            rows.append(
                (
                    bound.name,
                    f"{quantity} RMSE [{unit}]",
                    f"{bound.baseline_rmse:.4f}",
                    f"{bound.joint_rmse:.4f} ({bound.joint_improvement:+.0f}%)",
                    f"{bound.own_rmse:.4f} ({bound.own_improvement:+.0f}%)",
                )
            )
    return rows


MEMORIES = (0.5, 1.0, 2.0, 4.0)  # [s] the bound's sensitivity to the filter's memory


def memory_rows(
    logs: dict[str, RunLog], terrains: dict[str, Terrain], radius: float
) -> list[tuple[str, ...]]:
    """The one-for-all z bound [%] per terrain for each memory of ``MEMORIES``."""
    columns = [_bounds_or_none(logs, terrains, radius, "z", memory) for memory in MEMORIES]
    names = [name for name in terrains if f"{name}/baseline" in logs]
    return [
        (
            name,
            *(
                "-" if column is None else f"{column[row].joint_improvement:+.0f}%"
                for column in columns
            ),
        )
        for row, name in enumerate(names)
    ]


def _bounds_or_none(
    logs: dict[str, RunLog],
    terrains: dict[str, Terrain],
    radius: float,
    quantity: str,
    memory: float = DEFAULT_MEMORY,
) -> list[CausalBound] | None:
    """The bounds, or None where a run's window is shorter than the filter's memory."""
    try:
        return baseline_bounds(logs, terrains, radius, quantity, memory)
    except ParameterError:
        return None


BOUND_HEADERS = (
    "terrain",
    "metric",
    "rigid head",
    "best causal filter, one for all",
    "best causal filter, one per terrain",
)


def suspension_section(
    results: dict,
    logs: dict[str, RunLog],
    terrains: dict[str, Terrain],
    radius: float,
    figures: Path,
) -> tuple[list[str], list[str]]:
    """The report's section on the controllers beyond the paper: (Markdown, console) lines.

    Empty when the runs hold only the baseline and the admittance.
    """
    beyond = {
        name
        for result in results.values()
        for name in controllers_of(result.metrics, result.terrain)
        if name not in ("baseline", "admittance")
    }
    if not beyond:
        return [], []
    lines = [
        "## Beyond the paper: active suspensions",
        "",
        "`skyhook`, `lqr-suspension` and `hybrid-suspension` (see `wbr_dyn/control/suspension.py`) replace the "
        "height channel; the same sensors, balance controller and torque limits, no knowledge of the "
        "terrain. `hybrid-suspension`'s gains were chosen on the ideal model against these three terrains "
        "(`SkyhookParameters.hybrid`): fitted to them. A column per controller, the improvement over the "
        "baseline in brackets.",
        "",
    ]
    console = []
    for terrain, result in results.items():
        names = controllers_of(result.metrics, terrain)
        headers = ("metric", "unit", *names)
        figure = plot_controllers(
            {name: logs[f"{terrain}/{name}"] for name in names},
            terrains[terrain],
            radius,
            figures / f"{terrain}_controllers.png",
            f"{terrain}: every controller",
        )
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
            f"![{terrain}, every controller](figures/{figure.name})",
            "",
        ]
        console += [f"{terrain}, every controller:", table(primary, headers, "simple"), ""]
    targets = target_rows(results)
    lines += [
        "### Targets",
        "",
        table(targets, TARGET_HEADERS),
        "",
        "What the runs ask of the legs (measured window):",
        "",
        table(effort_rows(logs, terrains), EFFORT_HEADERS),
        "",
    ]
    console += ["Targets (primary reference):", table(targets, TARGET_HEADERS, "simple"), ""]
    found = {quantity: _bounds_or_none(logs, terrains, radius, quantity) for quantity in QUANTITIES}
    bounds = {quantity: result for quantity, result in found.items() if result}
    if "z" not in bounds:
        lines += [
            f"(No causal bound: a run's measured window is shorter than the {DEFAULT_MEMORY:g} s "
            "of memory the bound's filter uses.)",
            "",
        ]
    else:
        lines += [
            "### What any causal controller can reach",
            "",
            "The primary reference is a zero-phase low-pass: at every instant it already leans towards "
            "terrain the wheels have not reached. A controller without preview makes, at best, the head's "
            "height a causal filter of the wheels' path. The best such filter (least squares over the runs, "
            f"{DEFAULT_MEMORY:g} s of memory, perfect actuation; `analysis/causal_bound.py`) bounds the RMSE "
            "any causal linear controller can reach here, whatever the robot's dynamics (fitted for z and "
            "for v_z separately):",
            "",
            table(bound_rows(bounds), BOUND_HEADERS),
            "",
            "The z bound for one gain set against the filter's memory (a longer memory lets it use the "
            "sine's periodicity):",
            "",
            table(
                memory_rows(logs, terrains, radius),
                ("terrain", *(f"{memory:g} s" for memory in MEMORIES)),
            ),
            "",
            "Where the bound for one gain set is below a target (49% for z, 25% for v_z), the target is out "
            "of reach on that terrain for every linear controller without terrain preview, and a controller's loss on z there is part physics, "
            "not only design. The filter fitted per terrain knows which terrain it is on: not a controller.",
            "",
        ]
        console += [
            "Causal bound (z RMSE):",
            table(bound_rows(bounds), BOUND_HEADERS, "simple"),
            "",
        ]
    return lines, console
