"""The mobility map: how a mobility study's runs ended, against the obstacle limits.

A cell is one run of ``studies/mobility*.toml``: a controller on a two-wheel
curb, a pothole or a ramp at one speed. Its *load* is the obstacle over the
robot's quasi-static limit (``wbr_dyn.model.obstacle_limits``): the curb's
height over the curb limit; for a pothole, the curb its far edge is
(:func:`~wbr_dyn.model.obstacle_limits.pothole_edge_height`: the depth, or
less for a hole the wheel spans, its width taken between the top corners of
its edges) over the same limit; the ramp's angle over
the ramp limit. The targets:

- **cross**: every cell at or below ``CROSS_LOAD`` completed (crossed its
  terrain), at every speed, for every controller;
- **no fall**: no curb cell at or below ``NO_FALL_LOAD`` fell.
"""

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from wbr_dyn.model.obstacle_limits import ObstacleLimits, pothole_edge_height
from wbr_dyn.terrain.kinds import StepTerrain

from .robustness_summary import label_fields, runs_by_key, terrain_family

# StepTerrain's defaults, for a label that leaves them out
TOP_LENGTH, EDGE_WIDTH = str(StepTerrain.top_length), str(StepTerrain.edge_width)
CROSS_LOAD = 0.9  # [-] of the limit: every cell at or below it must cross
NO_FALL_LOAD = 2.0  # [-] of the curb limit: no curb cell at or below it may fall
FAMILIES = ("curb", "pothole", "ramp")
CELL_FIELDS = (
    "controller",
    "family",
    "terrain",
    "speed",
    "severity",
    "width",
    "load",
    "status",
    "axle_x_end",
    "push_refusal",
)
STATUS_COLOURS = {
    "completed": "tab:green",
    "stopped-short": "gold",
    "stalled": "tab:orange",
    "fell": "tab:red",
    "diverged": "black",
    "interrupted": "grey",
}


@dataclass(frozen=True)
class MobilityCell:
    """One run of a mobility study (see the module doc)."""

    controller: str
    family: str  # curb, pothole, ramp
    terrain: str  # the study's label
    speed: float  # [m/s]
    severity: float  # [m] height or depth, [rad] angle
    width: float  # [m] a pothole's between its edges' top corners, NaN otherwise
    load: float  # [-] the obstacle over its limit
    status: str
    axle_x_end: float  # [m] where the run ended
    push_refusal: float  # the balance push's refusal code, 0 if none (NaN if not logged)


def mobility_cells(rows: list[dict], limits: ObstacleLimits) -> list[MobilityCell]:
    """The cells of a mobility study's table rows, loaded against ``limits``."""
    cells = []
    for run in runs_by_key(rows).values():
        family = terrain_family(run["terrain"])
        if family not in FAMILIES:
            continue
        _, fields = label_fields(run["terrain"])
        width = math.nan
        if family == "ramp":
            severity = float(fields["angle"])
            load = severity / limits.ramp()
        else:
            severity = abs(float(fields["step_height"]))
            edge = severity
            if family == "pothole":  # its width between the top corners of its edges
                width = float(fields.get("top_length", TOP_LENGTH)) + 2.0 * float(
                    fields.get("edge_width", EDGE_WIDTH)
                )
                edge = pothole_edge_height(severity, width, limits.wheel_radius)
            load = edge / limits.curb()
        values = run["values"]
        cells.append(
            MobilityCell(
                run["controller"],
                family,
                run["terrain"],
                float(run["speed"]),
                severity,
                width,
                load,
                run["status"] if run["outcome"] == "ok" else "failed",
                float(values.get(("axle_x_end", "value", ""), math.nan)),
                float(values.get(("push_refusal", "value", ""), math.nan)),
            )
        )
    return sorted(cells, key=lambda c: (c.family, c.controller, c.speed, c.load, c.terrain))


def target_failures(cells: list[MobilityCell]) -> tuple[list[MobilityCell], list[MobilityCell]]:
    """The cells that miss each target.

    Returns:
        (cells at or below ``CROSS_LOAD`` that did not complete, curb cells at or below
        ``NO_FALL_LOAD`` that fell).
    """
    short = [c for c in cells if c.load <= CROSS_LOAD and c.status != "completed"]
    fell = [
        c for c in cells if c.family == "curb" and c.load <= NO_FALL_LOAD and c.status == "fell"
    ]
    return short, fell


def _describe(cell: MobilityCell) -> str:
    where = f"{cell.controller} on {cell.terrain} at {cell.speed:g} m/s"
    if cell.status in ("stalled", "stopped-short") and math.isfinite(cell.axle_x_end):
        return f"{where} ({cell.status} at x = {cell.axle_x_end:.2f} m)"
    return f"{where} ({cell.status})"


def mobility_verdict(
    cells: list[MobilityCell], impact_stop_speed: float = math.inf, shown: int = 3
) -> str:
    """The two targets, with the counts per family and the first failures.

    The falls at speeds above ``impact_stop_speed`` [m/s] (``ObstacleLimits.impact_stop_speed``) are
    counted apart: there a curb that stops the wheels throws any controller.
    """
    short, fell = target_failures(cells)
    counts = []
    for family in FAMILIES:
        mine = [c for c in cells if c.family == family and c.load <= CROSS_LOAD]
        done = sum(c.status == "completed" for c in mine)
        counts.append(f"{family}s {done} of {len(mine)}")
    curbs = [c for c in cells if c.family == "curb" and c.load <= NO_FALL_LOAD]
    crossing = (
        f"At or below {CROSS_LOAD:.0%} of the quasi-static limit, the runs that crossed: "
        + ", ".join(counts)
        + " (target: all): "
        + ("met." if not short else "NOT met; " + "; ".join(map(_describe, short[:shown])))
        + (f"; and {len(short) - shown} more." if len(short) > shown else "." if short else "")
    )
    falls = (
        f"Of the {len(curbs)} curb runs up to {NO_FALL_LOAD:g}x the limit, {len(fell)} fell "
        "(target: none): "
        + ("met." if not fell else "NOT met; " + "; ".join(map(_describe, fell[:shown])) + ".")
    )
    fast = sum(c.speed > impact_stop_speed for c in fell)
    if fast:
        falls += (
            f" Of the falls, {fast} at speeds above {impact_stop_speed:.2f} m/s, the fastest "
            "impact with a curb that stops the wheels the robot survives standing."
        )
    return f"{crossing} {falls}"


def status_rows(cells: list[MobilityCell]) -> list[tuple[str, ...]]:
    """Per controller and family.

    Runs, completed, stalled, stopped short, fell; and the stalled runs the push refused.
    """
    rows = []
    for controller in dict.fromkeys(c.controller for c in cells):
        for family in FAMILIES:
            mine = [c for c in cells if c.controller == controller and c.family == family]
            if not mine:
                continue
            count = {s: sum(c.status == s for c in mine) for s in STATUS_COLOURS}
            refused = sum(c.status == "stalled" and c.push_refusal > 0.0 for c in mine)
            rows.append(
                (
                    controller,
                    family,
                    str(len(mine)),
                    str(count["completed"]),
                    str(count["stalled"]),
                    str(refused),
                    str(count["stopped-short"]),
                    str(count["fell"]),
                )
            )
    return rows


STATUS_HEADERS = (
    "controller",
    "family",
    "runs",
    "completed",
    "stalled",
    "of which refused",
    "stopped short",
    "fell",
)


def write_cells(path: Path, cells: list[MobilityCell]) -> Path:
    """``cells`` as CSV (``CELL_FIELDS``)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(CELL_FIELDS)
        for cell in cells:
            writer.writerow([getattr(cell, name) for name in CELL_FIELDS])
    return path


def read_cells(path: Path) -> list[MobilityCell]:
    """The cells :func:`write_cells` wrote."""
    with Path(path).open(newline="", encoding="utf-8") as stream:
        return [
            MobilityCell(
                row["controller"],
                row["family"],
                row["terrain"],
                float(row["speed"]),
                float(row["severity"]),
                float(row["width"]),
                float(row["load"]),
                row["status"],
                float(row["axle_x_end"]),
                float(row["push_refusal"]),
            )
            for row in csv.DictReader(stream)
        ]


def drawing_order(cells: list[MobilityCell]) -> list[MobilityCell]:
    """``cells`` in the order the map draws them: the worse status last, on top.

    Cells of one family can share a point (potholes of one depth and several widths at one
    load): a fall drawn under a crossing would not show. Stable within a status.
    """
    rank = {status: index for index, status in enumerate(STATUS_COLOURS)}
    return sorted(cells, key=lambda cell: rank.get(cell.status, len(rank)))


def map_figure(cells: list[MobilityCell], limits: ObstacleLimits, path: Path, title: str) -> Path:
    """A panel per family.

    Each run at its load (x) and speed (y, the controllers side by side), coloured by status (the
    worse on top: :func:`drawing_order`); the limit at load 1, the momentum bound dashed.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    controllers = list(dict.fromkeys(c.controller for c in cells))
    speeds = sorted({c.speed for c in cells})
    figure, axes = plt.subplots(1, len(FAMILIES), figsize=(15, 5), sharey=True)
    for axis, family in zip(axes, FAMILIES, strict=True):
        mine = drawing_order([c for c in cells if c.family == family])
        for cell in mine:
            offset = (controllers.index(cell.controller) - 0.5 * (len(controllers) - 1)) * 0.09
            y = speeds.index(cell.speed) + offset
            axis.scatter(cell.load, y, s=14, color=STATUS_COLOURS.get(cell.status, "magenta"))
        axis.axvline(1.0, color="k", lw=1.0)
        axis.axvline(CROSS_LOAD, color="k", lw=0.6, ls=":")
        if family != "ramp":
            bound = [limits.momentum_curb(v) / limits.curb() for v in speeds]
            axis.plot(bound, range(len(speeds)), "k--", lw=0.8, label="momentum bound")
            axis.legend(loc="lower right", fontsize=8)
        axis.set_title(family)
        axis.set_xlabel(
            "ramp angle / ramp limit" if family == "ramp" else "edge height / curb limit"
        )
    axes[0].set_yticks(range(len(speeds)), [f"{v:g} m/s" for v in speeds])
    for status, colour in STATUS_COLOURS.items():
        axes[-1].scatter([], [], color=colour, label=status, s=14)
    axes[-1].legend(loc="upper right", fontsize=8)
    figure.suptitle(f"{title}: controllers bottom to top {', '.join(controllers)}", fontsize=9)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
