"""Convex quadratic programs in a filter's taps, solved through their duals.

A squared RMSE ratio of a linear filter's output against a reference is a
convex quadratic q(h) = h^T G h - 2 b^T h + c in its taps h. The do-no-harm
rule's limits (:mod:`.harm_bound`, :mod:`.harm_held_out`) minimise one such
quadratic subject to caps on others.
"""

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize

from wbr_dyn.exceptions import ParameterError

_FEASIBLE_STEPS = 60  # bisection steps of the move towards the feasible point
_GAP = 1e-3  # [-] a gap between the primal and the dual value, relative, left unpolished
_GAP_FLOOR = 1e-9  # [-] the gap's scale where the value is near zero


@dataclass(frozen=True)
class Quadratic:
    """q(h) = h^T G h - 2 b^T h + c, a squared ratio of one cell."""

    gram: np.ndarray
    linear: np.ndarray
    constant: float

    def __call__(self, taps: np.ndarray) -> float:
        """q(h) at ``taps``."""
        return float(taps @ self.gram @ taps - 2.0 * self.linear @ taps + self.constant)


def constrained_minimum(
    objective: Quadratic, constraints: list[Quadratic], cap: float, feasible: np.ndarray
) -> tuple[np.ndarray, float, float]:
    """(taps, value, lower bound): min objective(h) subject to q_k(h) <= cap for every k.

    The dual function L(mu) = min_h objective + sum mu_k (q_k - cap), mu >= 0,
    is concave and bounds the minimum from below; it is maximised by L-BFGS-B
    (its gradient is q_k - cap at the inner minimiser). The inner minimiser is
    moved towards ``feasible`` (a point inside every constraint) by bisection
    until every constraint holds, which bounds the minimum from above. Where
    that leaves a gap to the dual's value (an objective that does not fix
    every tap, its constraints slack at the optimum), SLSQP polishes the
    point and the better feasible one is kept.
    """

    def worst(point: np.ndarray) -> float:
        return max(q(point) for q in constraints)

    if worst(feasible) > cap:
        raise ParameterError(
            f"the feasible point given violates a constraint ({worst(feasible)!r} > {cap!r})"
        )
    grams = np.array([q.gram for q in constraints])
    linears = np.array([q.linear for q in constraints])
    constants = np.array([q.constant for q in constraints]) - cap

    def inner(mu: np.ndarray) -> tuple[np.ndarray, float]:
        gram = objective.gram + np.tensordot(mu, grams, 1)
        linear = objective.linear + mu @ linears
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", linalg.LinAlgWarning)
                taps = linalg.solve(gram, linear, assume_a="pos")
        except (linalg.LinAlgError, linalg.LinAlgWarning):  # the least-norm minimiser
            taps = linalg.lstsq(gram, linear)[0]
        return taps, float(objective.constant + mu @ constants - linear @ taps)

    def negative(mu: np.ndarray) -> tuple[float, np.ndarray]:
        taps, value = inner(mu)
        slack = np.einsum("i,kij,j->k", taps, grams, taps) - 2.0 * linears @ taps + constants
        return -value, -slack

    start = np.full(len(constraints), 1e-3)
    found = optimize.minimize(
        negative,
        start,
        jac=True,
        method="L-BFGS-B",
        bounds=[(0.0, None)] * len(constraints),
        options={"maxiter": 2000, "ftol": 1e-14, "gtol": 1e-10},
    )
    taps, lower = inner(found.x)
    taps = _towards(taps, feasible, worst, cap)
    if objective(taps) - lower > _GAP * max(abs(lower), _GAP_FLOOR):
        polished = _polished(objective, constraints, cap, taps)
        polished = _towards(polished, feasible, worst, cap)
        if objective(polished) < objective(taps):
            taps = polished
    return taps, objective(taps), lower


def _towards(
    taps: np.ndarray, feasible: np.ndarray, worst: Callable[[np.ndarray], float], cap: float
) -> np.ndarray:
    """``taps`` if every constraint holds there, else the nearest such point towards ``feasible``.

    Found by bisection.
    """
    if worst(taps) <= cap:
        return taps
    low, high = 0.0, 1.0  # share of the way towards the feasible point
    for _ in range(_FEASIBLE_STEPS):
        middle = 0.5 * (low + high)
        if worst((1.0 - middle) * taps + middle * feasible) > cap:
            low = middle
        else:
            high = middle
    return (1.0 - high) * taps + high * feasible


def _polished(
    objective: Quadratic, constraints: list[Quadratic], cap: float, start: np.ndarray
) -> np.ndarray:
    """SLSQP's minimum from ``start``, for where the dual leaves a gap.

    A singular objective whose constraints are all slack at the optimum, whose dual maximum sits at
    mu -> 0 where the inner minimiser is not unique.
    """
    found = optimize.minimize(
        objective,
        start,
        jac=lambda taps: _gradient(objective, taps),
        method="SLSQP",
        constraints=[
            {
                "type": "ineq",
                "fun": lambda taps, q=q: cap - q(taps),
                "jac": lambda taps, q=q: -_gradient(q, taps),
            }
            for q in constraints
        ],
        options={"maxiter": 500, "ftol": 1e-14},
    )
    return found.x


def _gradient(quadratic: Quadratic, taps: np.ndarray) -> np.ndarray:
    return 2.0 * (quadratic.gram @ taps - quadratic.linear)


def mean_quadratic(quadratics: list[Quadratic]) -> Quadratic:
    """The mean of ``quadratics``, term by term."""
    count = len(quadratics)
    return Quadratic(
        sum(q.gram for q in quadratics) / count,
        sum(q.linear for q in quadratics) / count,
        sum(q.constant for q in quadratics) / count,
    )


def ratio(quadratic: Quadratic, taps: np.ndarray) -> float:
    """sqrt(q(h)), a squared ratio's root (round-off below zero read as zero)."""
    return math.sqrt(max(quadratic(taps), 0.0))
