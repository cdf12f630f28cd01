"""The linear-quadratic regulator's gain, from scipy's Riccati solver."""

import numpy as np
from scipy import linalg

from ..exceptions import ParameterError


def lqr_gain(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """K of u = -K x minimising the integral of x^T Q x + u^T R u for x' = A x + B u.

    K = R^-1 B^T P with P the stabilising solution of the continuous algebraic
    Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0.
    """
    try:
        solution = linalg.solve_continuous_are(a, b, q, r)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ParameterError(f"the Riccati equation has no stabilising solution: {exc}") from None
    return np.linalg.solve(r, b.T @ solution)
