"""One envelope cell of the do-no-harm bound: its squared ratios as quadratics in the taps.

:mod:`analysis.research.harm_bound` builds them from a study's logs; it and
:mod:`analysis.research.harm_held_out` solve over them.
"""

from dataclasses import dataclass

from ..bounds.causal_bound import DEFAULT_RATE
from .quadratic_program import Quadratic


@dataclass(frozen=True)
class HarmSystem:
    """One envelope cell's squared ratios as quadratics in the taps."""

    terrain: str
    family: str
    speed: float  # [m/s]
    baseline_z: float  # [m] the simulated baseline's RMSE, the rule's denominators
    baseline_v_z: float  # [m/s]
    z: Quadratic
    v_z: Quadratic
    rate: float = DEFAULT_RATE  # [Hz] of the taps; their count over it is the memory
