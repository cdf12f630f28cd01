"""The generated blocks of the do-no-harm rule's limit (:mod:`analysis.research.harm_bound`)."""

import json
import math

from ..output.result_files import read_records
from ..output.tables import table
from ..research.harm_bound import HarmCell
from ..studies.robustness_cells import BETTER_RATIO, HARM_MARGIN
from .blocks import Sources, block

SOURCE = (
    "`docs/results/harm_bound/`, `wbr harm-bound` on `studies/robustness_logs.toml`'s "
    "baseline runs (`make results`)"
)
HEADERS = (
    "family",
    "cells",
    "rigid legs: v_z 25% better",
    "no-harm filter: z within 10%",
    "no-harm filter: v_z 25% better",
    "a filter per family: v_z 25% better",
    "held out in the family: z within 10%",
    "held out in the family: v_z 25% better",
    "cells no harmless filter makes 25% better",
)
SCHEDULE_HEADERS = (
    "scheduled by",
    "z capped at",
    "cells",
    "z within 10%",
    "v_z 25% better",
)


def _cells(sources: Sources) -> list[HarmCell]:
    return read_records(sources.path(sources.results / "harm_bound" / "cells.csv"), HarmCell)


def _summary(sources: Sources) -> dict:
    path = sources.path(sources.results / "harm_bound" / "bound.json")
    return json.loads(path.read_text(encoding="utf-8"))


def _share(cells: list[HarmCell], test) -> str:
    return f"{sum(map(test, cells)) / len(cells):.0%}"


def _held_share(cells: list[HarmCell], test) -> str:
    held = [c for c in cells if math.isfinite(c.held_out_z)]
    return _share(held, test) if held else "-"


def _sentence(sources: Sources) -> str:
    cells = _cells(sources)
    summary = _summary(sources)
    limited = [c for c in cells if c.limit_v_z > BETTER_RATIO]
    reached = sum(c.reached_v_z <= BETTER_RATIO for c in cells)
    return (
        f"With perfect actuation, the causal linear filter of the wheels' path "
        f"({summary['memory']:g} s of memory) that keeps z within 10% of the baseline's in "
        f"every one of the {len(cells)} envelope cells with the least mean squared v_z ratio, "
        "fitted on those cells themselves, makes v_z 25% better in "
        f"{_share(cells, lambda c: c.filter_v_z <= BETTER_RATIO)} of them "
        f"(target {summary['better_share_target']:.0%}); the rigid legs, perfectly servoed, in "
        f"{_share(cells, lambda c: c.rigid_v_z <= BETTER_RATIO)}. One cell at a time, a filter "
        f"harmless in every cell makes {reached} of them 25% better, and no such filter can "
        f"make {len(limited)}"
        + (f" ({', '.join(f'{c.terrain} at {c.speed:g} m/s' for c in limited)})" if limited else "")
        + ": the rule's two halves conflict across the cells, not within one. A controller "
        "that knew the terrain's family and had a filter for each (fitted the same way, "
        "harmless in every cell) would make v_z 25% better in "
        f"{_share(cells, lambda c: c.scheduled_v_z <= BETTER_RATIO)} with z within 10% in "
        f"{_share(cells, lambda c: c.scheduled_z <= HARM_MARGIN)}; fitted on the family's "
        "other cells, each family's filter keeps z within 10% in "
        f"{_held_share(cells, lambda c: c.held_out_z <= HARM_MARGIN)} of the cells it has not "
        f"seen and makes v_z 25% better in "
        f"{_held_share(cells, lambda c: c.held_out_v_z <= BETTER_RATIO)}. "
        + _schedules_sentence(summary)
    )


def _schedules_sentence(summary: dict) -> str:
    """What the schedules fitted without the cell keep of each half at their best."""
    schedules = summary["held_out"]
    harmless = max(schedules, key=lambda s: (s["harmless"], s["better"]))
    better = max(schedules, key=lambda s: (s["better"], s["harmless"]))
    return (
        f"Of the schedules fitted without the cell (by family, or by family and speed; z "
        f"capped at the rule's {HARM_MARGIN:g} or at the rigid legs' worst "
        f"{min(s['cap'] for s in schedules):.3f}), the most harmless keeps z within 10% in "
        f"{harmless['harmless']:.0%} (by {harmless['key']}, cap {harmless['cap']:.3f}) and the "
        f"most improving makes v_z 25% better in {better['better']:.0%} (by {better['key']}, "
        f"cap {better['cap']:.3f}, z within 10% in {better['harmless']:.0%})."
    )


@block("studies.harm_bound", SOURCE)
def _harm_bound(sources: Sources, _: str) -> str:
    cells = _cells(sources)
    summary = _summary(sources)
    rows = []
    for family in sorted({c.family for c in cells}):
        mine = [c for c in cells if c.family == family]
        rows.append(
            (
                family,
                str(len(mine)),
                _share(mine, lambda c: c.rigid_v_z <= BETTER_RATIO),
                _share(mine, lambda c: c.filter_z <= HARM_MARGIN),
                _share(mine, lambda c: c.filter_v_z <= BETTER_RATIO),
                _share(mine, lambda c: c.scheduled_v_z <= BETTER_RATIO),
                _held_share(mine, lambda c: c.held_out_z <= HARM_MARGIN),
                _held_share(mine, lambda c: c.held_out_v_z <= BETTER_RATIO),
                str(sum(c.limit_v_z > BETTER_RATIO for c in mine)),
            )
        )
    gap = (
        f"The no-harm filter's mean squared v_z ratio lies between "
        f"{summary['mean_v_z_squared_lower']:.5f} (its dual's value) and "
        f"{summary['mean_v_z_squared_upper']:.5f} (the filter shown, harmless in every cell)."
    )
    schedules = [
        (
            s["key"],
            f"{s['cap']:.3f}",
            str(s["cells"]),
            f"{s['harmless']:.0%}",
            f"{s['better']:.0%}",
        )
        for s in summary["held_out"]
    ]
    return (
        _sentence(sources)
        + " "
        + gap
        + "\n\n"
        + table(rows, HEADERS)
        + "\n\nEach schedule's filters fitted without the cell they are rated on:\n\n"
        + table(schedules, SCHEDULE_HEADERS)
    )


@block("readme.harm_bound", SOURCE)
def _readme_harm_bound(sources: Sources, _: str) -> str:
    return _sentence(sources)
