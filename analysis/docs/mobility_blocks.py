"""The generated blocks of ``docs/mobility.md``.

The obstacle limits (``wbr limits``) and the mobility maps (``wbr mobility`` on
``studies/mobility*.toml``).
"""

import json
import math

from ..output.tables import table
from ..studies.mobility_map import STATUS_HEADERS, mobility_verdict, read_cells, status_rows
from .blocks import Sources, block

LIMITS_SOURCE = (
    "`docs/results/limits.json` and `docs/results/upkie/limits.json`, `wbr limits` (`make results`)"
)
MAP_SOURCE = (
    "`docs/results/mobility/<study>/`, `wbr study studies/<study>.toml` then "
    "`wbr mobility` (`make studies`)"
)
LIMIT_HEADERS = (
    "robot",
    "curb: friction / torque / lean [cm]",
    "curb limit [cm]",
    "set by",
    "torque there [N m]",
    "lean there [rad]",
    "ramp limit [deg]",
    "curb with momentum at 0.1 / 0.2 / 0.5 / 1 m/s, upper bound [cm]",
    "impact survived [m/s]",
)


def _limits_row(record: dict) -> tuple[str, ...]:
    by = record["curb_by_condition_m"]
    momentum = record["momentum_curb_m"]
    return (
        record["robot"],
        " / ".join(f"{100.0 * by[name]:.2f}" for name in ("friction", "torque", "lean")),
        f"{100.0 * record['curb_m']:.2f}",
        record["binding"],
        f"{record['curb_torque_Nm']:.1f} of {record['inputs']['wheel_torque_Nm']:g}",
        f"{record['curb_lean_rad']:.2f}",
        f"{math.degrees(record['ramp_rad']):.1f}",
        " / ".join(f"{100.0 * momentum[v]:.2f}" for v in ("0.1", "0.2", "0.5", "1")),
        f"{record['impact_stop_speed_m_s']:.2f}",
    )


@block("mobility.limits", LIMITS_SOURCE)
def _limits(sources: Sources, _: str) -> str:
    records = [
        json.loads(sources.path(sources.results / name).read_text(encoding="utf-8"))
        for name in ("limits.json", "upkie/limits.json")
    ]
    return table([_limits_row(r) for r in records], LIMIT_HEADERS)


def _cells(sources: Sources, study: str):
    return read_cells(sources.path(sources.results / "mobility" / study / "cells.csv"))


@block("mobility.verdict", MAP_SOURCE)
def _verdict(sources: Sources, study: str) -> str:
    record = json.loads(
        sources.path(sources.results / "mobility" / study / "limits.json").read_text("utf-8")
    )
    return mobility_verdict(_cells(sources, study), record["impact_stop_speed_m_s"])


@block("mobility.statuses", MAP_SOURCE)
def _statuses(sources: Sources, study: str) -> str:
    return table(status_rows(_cells(sources, study)), STATUS_HEADERS)
