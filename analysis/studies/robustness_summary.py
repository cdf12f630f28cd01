"""What a stress-matrix study's runs ended as: per controller and terrain family.

A terrain's family comes from its label in the study's table
(``kind[name=value,...]``, :mod:`sim.study.terrain_cases`): a ``step`` is a
curb (under one wheel with ``side``), a pothole when its height is negative;
a ``ledge`` a drop-off when negative; a ``slope`` a ramp; other kinds keep
their name. Per controller and family: how many runs completed, fell,
stopped short (still driving when their time was up) or stalled (the wheels
stopped short of the terrain's end; the runner's statuses), the worst
pitch, and the first cell each controller fell in: the mildest along the family's severity axis
(``SEVERITY``: the curb's or pothole's height, the ramp's angle, the bumps'
height, the sine's amplitude), then the slowest. And the cells where any run
stalled, with each controller's share of stalled runs there.
"""

import math
import re

FAMILY_HEADERS = (
    "controller",
    "family",
    "runs",
    "completed",
    "fell",
    "stopped short",
    "stalled",
    "failed",
    "worst pitch [rad]",
    "first fall",
)
# each kind's severity axis: its feature's size
SEVERITY = {
    "step": "step_height",
    "ledge": "ledge_height",
    "slope": "angle",
    "rugged": "bump_height",
    "sine": "amplitude",
}
_LABEL = re.compile(r"^(?P<kind>[a-z_]+)(\[(?P<fields>.*)\])?$")


def label_fields(label: str) -> tuple[str, dict[str, str]]:
    """(kind, {name: value}) of a study's terrain label."""
    match = _LABEL.match(label)
    if match is None:
        return label, {}
    fields = match.group("fields") or ""
    pairs = [field.split("=", 1) for field in fields.split(",") if "=" in field]
    return match.group("kind"), {name: value for name, value in pairs}


def terrain_family(label: str) -> str:
    """The family of a terrain label (see the module doc)."""
    kind, fields = label_fields(label)
    one_wheel = fields.get("side", "both") != "both"
    if kind == "step":
        if float(fields.get("step_height", "1")) < 0.0:
            return "pothole"
        return "curb, one wheel" if one_wheel else "curb"
    if kind == "ledge":
        down = float(fields.get("ledge_height", "-1")) < 0.0
        name = "drop-off" if down else "ledge up"
        return f"{name}, one wheel" if one_wheel else name
    if kind == "slope":
        return "ramp"
    return kind


def runs_by_key(rows: list[dict]) -> dict[str, dict]:
    """Per run key of a study's table.

    Where it ran (controller, terrain, speed, seed, the trial's ``parameters``), how it ended
    (``status``, ``outcome``, ``completed``, ``fell``) and its ``values`` by (quantity, metric,
    reference).
    """
    runs: dict[str, dict] = {}
    for row in rows:
        run = runs.setdefault(
            row["key"],
            {
                "controller": row["controller"],
                "terrain": row["terrain"],
                "speed": row["speed"],
                "seed": row["seed"],
                "parameters": _parameters(row),
                "status": row["status"],
                "outcome": row["outcome"],
                "completed": row["outcome"] == "ok" and row["status"] == "completed",
                "fell": row["status"] == "fell",
                "values": {},
            },
        )
        run["values"][(row["quantity"], row["metric"], row["reference"])] = row["value"]
    return runs


def _parameters(row: dict) -> str:
    """The trial's parameters of a table row (its dotted columns that are set)."""
    return ", ".join(
        f"{name.rsplit('.', 1)[-1]}={value}"
        for name, value in sorted(row.items())
        if "." in name and value is not None and value == value
    )


def family_rows(rows: list[dict]) -> list[tuple[str, ...]]:
    """Per controller and family: the runs' outcomes (``FAMILY_HEADERS``)."""
    grouped: dict[tuple[str, str], list[dict]] = {}
    for run in runs_by_key(rows).values():
        family = terrain_family(run["terrain"])
        grouped.setdefault((run["controller"], family), []).append(run)
    table = []
    for (controller, family), runs in grouped.items():
        fell = [run for run in runs if run["status"] == "fell"]
        pitches = [run["values"].get(("max_pitch", "value", ""), math.nan) for run in runs]
        pitches = [pitch for pitch in pitches if math.isfinite(pitch)]
        first = min(fell, key=_severity_and_speed, default=None)
        table.append(
            (
                controller,
                family,
                str(len(runs)),
                str(sum(run["status"] == "completed" for run in runs)),
                str(len(fell)),
                str(sum(run["status"] == "stopped-short" for run in runs)),
                str(sum(run["status"] == "stalled" for run in runs)),
                str(sum(run["outcome"] == "failed" for run in runs)),
                f"{max(pitches):.3f}" if pitches else "-",
                f"{first['terrain']} at {first['speed']:g} m/s" if first else "-",
            )
        )
    return table


def _severity_and_speed(run: dict) -> tuple[float, float]:
    """The size of a run's terrain along its family's severity axis, then its speed.

    ``SEVERITY`` gives the axis: the mildest cell a controller fell in comes first.
    """
    kind, fields = label_fields(run["terrain"])
    size = abs(float(fields.get(SEVERITY.get(kind, ""), "0")))
    return (size, run["speed"])


def stall_rows(rows: list[dict]) -> tuple[tuple[str, ...], list[tuple[str, ...]]]:
    """The cells (a terrain at a speed) where any run stalled: (headers, rows).

    Per cell, its family, then for each controller (the table's order) how many
    of its runs there stalled, of how many; the mildest cell first along the
    family's severity axis (``SEVERITY``), then the slowest.
    """
    runs = list(runs_by_key(rows).values())
    controllers = list(dict.fromkeys(run["controller"] for run in runs))
    cells: dict[tuple[str, float], list[dict]] = {}
    for run in runs:
        cells.setdefault((run["terrain"], run["speed"]), []).append(run)
    stalled = [cell for cell, mine in cells.items() if any(r["status"] == "stalled" for r in mine)]
    stalled.sort(key=lambda cell: (terrain_family(cell[0]), *_severity_and_speed(cells[cell][0])))
    table = []
    for terrain, speed in stalled:
        counts = []
        for controller in controllers:
            mine = [r for r in cells[(terrain, speed)] if r["controller"] == controller]
            share = f"{sum(r['status'] == 'stalled' for r in mine)} of {len(mine)}"
            counts.append(share if mine else "-")
        table.append((terrain_family(terrain), f"{terrain} at {speed:g} m/s", *counts))
    return ("family", "cell", *controllers), table
