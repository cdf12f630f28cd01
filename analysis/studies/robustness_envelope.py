"""The robustness envelope.

Where no shipped controller may fall, and where the recommended suspension must do no harm.

A stress-matrix cell (:class:`~analysis.studies.robustness_cells.Cell`) is inside the
envelope when

- a curb (under both wheels or one), a pothole (by its depth) or a drop-off is
  at most ``EDGE_SLOW`` high at speeds up to ``SLOW_SPEED``, and at most
  ``EDGE_FAST`` above (the matrix's 0.8 m/s takes the 1 m/s limit);
- a ramp is at most ``RAMP_ANGLE`` steep, at any speed;
- it is rugged ground or a sine, any size;

whatever the trial's payload and IMU bias. Inside it: no fall, for every
controller; and the do-no-harm rule for the recommended suspension:
its z ratio to the baseline (:mod:`~analysis.studies.robustness_cells`) at most
``HARM_MARGIN`` in every cell whose ratio is defined, and its v_z ratio at
most ``BETTER_RATIO`` in at least ``BETTER_SHARE`` of them. A cell has no
ratio when no seed's runs of it and of the baseline both completed (a stall,
a fall); those are counted apart. Beside the rule, not part of it: how many
of the cells above ``HARM_MARGIN`` exceed the baseline's z RMSE by less than
``SMALL_EXCESS`` (a ratio to a sub-millimetre baseline error is large for
a small harm).
"""

import math

from .robustness_cells import BETTER_RATIO, HARM_MARGIN, Cell

EDGE_SLOW = 0.05  # [m] curbs, potholes and drop-offs up to SLOW_SPEED
EDGE_FAST = 0.03  # [m] above SLOW_SPEED
SLOW_SPEED = 0.5  # [m/s]
RAMP_ANGLE = math.radians(15.0)  # [rad]
BETTER_SHARE = 0.8  # [-] of the envelope's cells with a v_z ratio at most BETTER_RATIO
EDGE_FAMILIES = ("curb", "curb, one wheel", "pothole", "drop-off", "ledge")
EVERYWHERE = ("rugged", "sine")
_TOLERANCE = 1e-4  # [m], [rad]: study files give the limits rounded (15 deg as 0.2618)
ENVELOPE_HEADERS = (
    "controller",
    "envelope cells",
    "runs",
    "fell",
    "stalled",
    "cells it fell in",
    "first fall outside the envelope",
)
HARM_HEADERS = (
    "controller",
    "parameters",
    "envelope cells",
    "with a ratio",
    "z within 10%",
    "v_z 25% better",
    "worst z / baseline",
    "cells above 10%, by under 1 mm",
    "verdict",
)
SMALL_EXCESS = 0.001  # [m] an excess of the z RMSE shown apart (not part of the rule)


def in_envelope(cell: Cell) -> bool:
    """True if ``cell`` lies inside the envelope of the module doc."""
    if cell.family in EDGE_FAMILIES:
        limit = EDGE_SLOW if cell.speed <= SLOW_SPEED + _TOLERANCE else EDGE_FAST
        return cell.severity <= limit + _TOLERANCE
    if cell.family == "ramp":
        return cell.severity <= RAMP_ANGLE + _TOLERANCE
    return cell.family in EVERYWHERE


def _name(cell: Cell) -> str:
    where = f"{cell.terrain} at {cell.speed:g} m/s"
    return f"{where} ({cell.parameters})" if cell.parameters else where


def _mildest(cells: list[Cell]) -> Cell | None:
    return min(cells, key=lambda c: (c.severity, c.speed, c.terrain), default=None)


def envelope_rows(cells: list[Cell], shown: int = 3) -> list[tuple[str, ...]]:
    """Per controller (``ENVELOPE_HEADERS``).

    Its envelope cells and runs, how many runs fell and stalled inside, the mildest ``shown`` cells
    it fell in, and the mildest cell outside the envelope it fell in (where its envelope ends).
    """
    table = []
    for controller in dict.fromkeys(cell.controller for cell in cells):
        mine = [cell for cell in cells if cell.controller == controller]
        inside = [cell for cell in mine if in_envelope(cell)]
        fell_inside = sorted(
            (cell for cell in inside if cell.fell),
            key=lambda c: (c.severity, c.speed, c.terrain),
        )
        outside = _mildest([cell for cell in mine if cell.fell and not in_envelope(cell)])
        listed = "; ".join(_name(cell) for cell in fell_inside[:shown])
        if len(fell_inside) > shown:
            listed += f"; and {len(fell_inside) - shown} more"
        table.append(
            (
                controller,
                str(len(inside)),
                str(sum(cell.runs for cell in inside)),
                str(sum(cell.fell for cell in inside)),
                str(sum(cell.stalled for cell in inside)),
                listed or "-",
                _name(outside) if outside else "none",
            )
        )
    return table


def harm_rows(cells: list[Cell], controller: str) -> list[tuple[str, ...]]:
    """The do-no-harm rule for ``controller`` over the envelope, a row per trial's parameters.

    Columns: ``HARM_HEADERS``.
    """
    mine = [cell for cell in cells if cell.controller == controller]
    return [
        _harm_row(controller, parameters, [cell for cell in mine if cell.parameters == parameters])
        for parameters in dict.fromkeys(cell.parameters for cell in mine)
    ]


def harm_shares(cells: list[Cell]) -> tuple[list[Cell], list[Cell], float, float]:
    """The do-no-harm rule's figures of ``cells`` (one controller's, one trial's).

    Returns:
        (envelope cells, those with a ratio, share harmless, share better), NaN shares
        without a ratio.
    """
    inside = [cell for cell in cells if in_envelope(cell)]
    rated = [cell for cell in inside if math.isfinite(cell.z_ratio + cell.v_z_ratio)]
    if not rated:
        return inside, rated, math.nan, math.nan
    harmless = sum(cell.z_ratio <= HARM_MARGIN for cell in rated) / len(rated)
    better = sum(cell.v_z_ratio <= BETTER_RATIO for cell in rated) / len(rated)
    return inside, rated, harmless, better


def harm_met(harmless: float, better: float) -> bool:
    """The do-no-harm rule on its shares."""
    return harmless == 1.0 and better >= BETTER_SHARE


def _harm_row(controller: str, parameters: str, cells: list[Cell]) -> tuple[str, ...]:
    inside, rated, harmless, better = harm_shares(cells)
    shown = parameters or "(shipped)"
    if not rated:
        return (controller, shown, str(len(inside)), "0", "-", "-", "-", "-", "no ratio defined")
    worst = max(rated, key=lambda c: c.z_ratio)
    above = [cell for cell in rated if cell.z_ratio > HARM_MARGIN]
    small = sum(cell.z_excess < SMALL_EXCESS for cell in above)
    met = harm_met(harmless, better)
    return (
        controller,
        shown,
        str(len(inside)),
        str(len(rated)),
        f"{harmless:.0%} (target 100%)",
        f"{better:.0%} (target {BETTER_SHARE:.0%})",
        f"{worst.z_ratio:.2f}, {_name(worst)}",
        f"{small} of {len(above)}",
        "met" if met else "NOT met",
    )


def harmful_cells(cells: list[Cell], controller: str, shown: int = 10) -> list[tuple[str, ...]]:
    """The envelope's cells where ``controller`` has a z ratio above ``HARM_MARGIN``.

    With its shipped parameters, the worst first: (family, cell, z ratio, z excess [mm],
    v_z ratio).
    """
    harmful = [
        cell
        for cell in cells
        if cell.controller == controller
        and not cell.parameters
        and in_envelope(cell)
        and math.isfinite(cell.z_ratio)
        and cell.z_ratio > HARM_MARGIN
    ]
    harmful.sort(key=lambda c: -c.z_ratio)
    return [
        (
            cell.family,
            _name(cell),
            f"{cell.z_ratio:.2f}",
            f"{1000.0 * cell.z_excess:+.1f}",
            f"{cell.v_z_ratio:.2f}",
        )
        for cell in harmful[:shown]
    ]


def envelope_sentence(cells: list[Cell]) -> str:
    """One sentence.

    How many of the envelope's runs each controller completed (crossed the terrain), and which fell.
    """
    rows = envelope_rows(cells)
    runs = max((int(row[2]) for row in rows), default=0)
    envelope = (
        f"curbs, potholes and drop-offs up to {100 * EDGE_SLOW:g} cm at up to "
        f"{SLOW_SPEED:g} m/s and {100 * EDGE_FAST:g} cm above, ramps up to "
        f"{math.degrees(RAMP_ANGLE):g} deg, every rugged and sine cell"
    )
    completed = []
    for controller in dict.fromkeys(cell.controller for cell in cells):
        inside = [c for c in cells if c.controller == controller and in_envelope(c)]
        total = sum(c.runs for c in inside)
        done = sum(c.completed for c in inside)
        fell = sum(c.fell for c in inside)
        stalled = sum(c.stalled for c in inside)
        completed.append(f"{controller} {done} of {total} ({stalled} stalled, {fell} fell)")
    return (
        f"Inside the robustness envelope ({envelope}; {runs} runs per controller), the runs "
        f"that crossed their terrain (completed): {'; '.join(completed)}."
    )
