"""Whether a scheduled no-harm filter carries to envelope cells it was not fitted on.

:mod:`.harm_bound` fits its filters on the cells it rates them on. A
stabilizer that schedules a filter by what it can tell of the terrain (its
family, its own speed) is fitted on some terrain and driven on other: here
each cell c gets the no-harm filter of its group (the cells sharing its
schedule key) fitted without c,

    h_c = argmin mean_{k in g(c), k != c} v_k(h)^2  subject to  z_k(h) <= cap  for those k,

and is rated on c alone. ``cap`` is the rule's ``HARM_MARGIN`` or tighter (a
safety margin for terrain not seen), down to the rigid legs' worst z ratio
over the cells (the least cap the rigid filter, the problem's feasible start,
still meets). What every schedule has in common with a real stabilizer:
perfect actuation, the key known exactly; it is the held-out limit of a
linear stabilizer scheduled that way, not a design.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..studies.robustness_cells import BETTER_RATIO, HARM_MARGIN
from .harm_system import HarmSystem
from .quadratic_program import constrained_minimum, mean_quadratic, ratio

# The schedule keys of held_out_schedules, by name.
KEYS: dict[str, Callable[[HarmSystem], object]] = {
    "family": lambda s: s.family,
    "family and speed": lambda s: (s.family, s.speed),
}


@dataclass(frozen=True)
class HeldOutSchedule:
    """One schedule's shares over the cells it has a held-out filter for."""

    key: str  # a name of KEYS
    cap: float  # [-] the z ratio the fit holds its cells to
    cells: int  # cells whose group has another cell
    harmless: float  # [-] share with z within HARM_MARGIN
    better: float  # [-] share with v_z at most BETTER_RATIO


def held_out_ratios(
    systems: list["HarmSystem"],
    key: Callable[[HarmSystem], object],
    cap: float,
    rigid: np.ndarray,
) -> list[tuple[float, float]]:
    """Per cell of ``systems``, its (z, v_z) ratios under its group's held-out no-harm filter.

    The filter is fitted on the group's other cells with z held to ``cap``; (NaN, NaN) for a
    cell alone in its group.
    """
    found = []
    for system in systems:
        others = [s for s in systems if key(s) == key(system) and s is not system]
        if not others:
            found.append((math.nan, math.nan))
            continue
        taps, _, _ = constrained_minimum(
            mean_quadratic([s.v_z for s in others]), [s.z for s in others], cap * cap, rigid
        )
        found.append((ratio(system.z, taps), ratio(system.v_z, taps)))
    return found


def schedule_shares(key: str, cap: float, ratios: list[tuple[float, float]]) -> HeldOutSchedule:
    """The shares of the cells with a held-out filter among ``ratios``."""
    held = [(z, v) for z, v in ratios if math.isfinite(z)]
    count = len(held)
    return HeldOutSchedule(
        key,
        cap,
        count,
        sum(z <= HARM_MARGIN for z, _ in held) / count if count else math.nan,
        sum(v <= BETTER_RATIO for _, v in held) / count if count else math.nan,
    )


def held_out_schedules(
    systems: list["HarmSystem"], rigid: np.ndarray, family: list[tuple[float, float]]
) -> list[HeldOutSchedule]:
    """Every key of ``KEYS`` at the rule's cap and at the rigid legs' worst z ratio.

    ``family`` is the family schedule's ratios at the rule's cap, already computed.
    """
    tight = max(ratio(s.z, rigid) for s in systems)
    schedules = []
    for name, key in KEYS.items():
        for cap in (HARM_MARGIN, tight):
            if name == "family" and cap == HARM_MARGIN:
                ratios = family
            else:
                ratios = held_out_ratios(systems, key, cap, rigid)
            schedules.append(schedule_shares(name, cap, ratios))
    return schedules
