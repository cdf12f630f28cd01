"""Convex quadratically constrained quadratic programs in a filter's taps, through Clarabel.

A squared RMSE ratio of a linear filter's output against a reference is a
convex quadratic q(h) = h^T G h - 2 b^T h + c in its taps h. The do-no-harm
rule's limits (:mod:`.harm_bound`, :mod:`.harm_held_out`) minimise one such
quadratic subject to caps on others, q_k(h) <= cap.

Each cap is a second-order cone. With G_k = R_k^T R_k (its eigenvalues'
square roots times its eigenvectors, those above ``RANK_TOLERANCE`` of the
largest) and d_k = R_k^-T b_k (b_k lies in the range of G_k, as a Gram
matrix's cross term does),

    q_k(h) = |R_k h - d_k|^2 - |d_k|^2 + c_k <= cap
    <=>  (sqrt(cap - c_k + |d_k|^2), R_k h - d_k) in the second-order cone.

Clarabel (an interior-point conic solver) solves the problem with a working
set of the caps: from none, each solve adds the ``JOINING`` caps its
solution breaks most, until it breaks none. The minimum
over a subset of the caps is a lower bound of the full problem's, so the
last solve's dual objective bounds the minimum from below; its point, moved
towards a point that keeps every cap (by bisection) where round-off leaves
it just outside one, bounds it from above.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import clarabel
import numpy as np
from scipy import sparse

from wbr_dyn.exceptions import ParameterError, WbrDynError

RANK_TOLERANCE = 1e-12  # [-] a Gram matrix's eigenvalues below this share of its largest are 0
VIOLATION = 1e-9  # [-] a cap broken by more than this share of it joins the working set
JOINING = 2  # the most broken caps that join the working set at each solve
_FEASIBLE_STEPS = 60  # bisection steps of the move towards the feasible point
_SOLVED = ("Solved",)


class SolverError(WbrDynError):
    """Clarabel did not solve a quadratic program to its tolerances."""


@dataclass(frozen=True)
class Quadratic:
    """q(h) = h^T G h - 2 b^T h + c, a squared ratio of one cell."""

    gram: np.ndarray
    linear: np.ndarray
    constant: float

    def __call__(self, taps: np.ndarray) -> float:
        """q(h) at ``taps``."""
        return float(taps @ self.gram @ taps - 2.0 * self.linear @ taps + self.constant)


@dataclass(frozen=True)
class _Cone:
    """One cap as a second-order cone: (radius, R h - d)."""

    factor: np.ndarray  # R, (rank, taps)
    centre: np.ndarray  # d, (rank,)
    radius: float  # sqrt(cap - c + |d|^2)


def _cone(quadratic: Quadratic, cap: float) -> _Cone:
    values, vectors = np.linalg.eigh(quadratic.gram)
    keep = values > RANK_TOLERANCE * max(float(values[-1]), 0.0)
    roots = np.sqrt(values[keep])
    factor = roots[:, None] * vectors[:, keep].T
    centre = (vectors[:, keep].T @ quadratic.linear) / roots
    squared = cap - quadratic.constant + float(centre @ centre)
    return _Cone(factor, centre, math.sqrt(max(squared, 0.0)))


def _solve(objective: Quadratic, cones: list[_Cone]) -> tuple[np.ndarray, float]:
    """(taps, dual objective) of min objective subject to ``cones``, by Clarabel.

    Raises:
        SolverError: Clarabel's status is not solved.
    """
    size = len(objective.linear)
    hessian = sparse.csc_matrix(np.triu(2.0 * objective.gram))
    gradient = -2.0 * objective.linear
    rows = [np.zeros((1, size)) for _ in cones]
    blocks = [block for cone, row in zip(cones, rows, strict=True) for block in (row, cone.factor)]
    constraint = sparse.csc_matrix(np.vstack(blocks) if blocks else np.zeros((0, size)))
    offsets = np.concatenate([np.r_[cone.radius, cone.centre] for cone in cones] or [np.zeros(0)])
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(
        hessian,
        gradient,
        constraint,
        offsets,
        [clarabel.SecondOrderConeT(1 + len(cone.centre)) for cone in cones],
        settings,
    )
    solution = solver.solve()
    if str(solution.status) not in _SOLVED:
        raise SolverError(
            f"Clarabel did not solve the quadratic program ({len(cones)} caps, {size} taps): "
            f"status {solution.status}"
        )
    return np.array(solution.x), float(solution.obj_val_dual) + objective.constant


def constrained_minimum(
    objective: Quadratic, constraints: list[Quadratic], cap: float, feasible: np.ndarray
) -> tuple[np.ndarray, float, float]:
    """(taps, value, lower bound): min objective(h) subject to q_k(h) <= cap for every k.

    Args:
        objective: the quadratic to minimise.
        constraints: the quadratics capped at ``cap``.
        cap: the cap on each.
        feasible: a point inside every cap.

    Returns:
        The taps (inside every cap), the objective there, and a lower bound of the minimum
        (the module doc).

    Raises:
        ParameterError: ``feasible`` breaks a cap.
        SolverError: Clarabel did not solve a step.
    """

    def worst(point: np.ndarray) -> float:
        return max(q(point) for q in constraints)

    if worst(feasible) > cap:
        raise ParameterError(
            f"the feasible point given violates a constraint ({worst(feasible)!r} > {cap!r})"
        )
    tolerance = VIOLATION * max(abs(cap), 1.0)
    cones: dict[int, _Cone] = {}  # the working set, factorised as each cap joins it
    taps, lower = _solve(objective, [])
    while True:
        excess = {k: q(taps) - cap for k, q in enumerate(constraints) if k not in cones}
        broken = sorted((k for k in excess if excess[k] > tolerance), key=excess.__getitem__)
        if not broken:
            break
        # the worst few: a cap that the others' solution keeps need never be factorised
        cones.update((k, _cone(constraints[k], cap)) for k in broken[-JOINING:])
        taps, lower = _solve(objective, list(cones.values()))
    taps = _towards(taps, feasible, worst, cap)
    return taps, objective(taps), lower


def _towards(
    taps: np.ndarray, feasible: np.ndarray, worst: Callable[[np.ndarray], float], cap: float
) -> np.ndarray:
    """``taps`` if every cap holds there, else the nearest such point towards ``feasible``."""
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
