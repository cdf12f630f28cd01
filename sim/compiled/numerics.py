"""The compiler's settings, and the few functions of Python's math that numba lacks.

Every kernel is compiled with :data:`kernel`: numba's ``njit`` in nopython mode, its
machine code cached on disk beside the source (``cache=True``), so a second process
loads it instead of compiling. No fast-math: the kernels' float operations are IEEE's,
in the order the Python classes write them, so both paths agree to the last bit but
where libm and CPython differ (``math.hypot``, by at most an ulp).
"""

import math

import numpy as np
from numba import njit

kernel = njit(cache=True)


@kernel
def remainder(x: float, y: float) -> float:
    """IEEE 754 remainder of finite ``x`` by ``y`` != 0: x - n y, n the integer nearest x / y.

    Ties go to the even n. CPython's ``math.remainder`` by the same steps: exact, so both
    give the same float.
    """
    absolute_x, absolute_y = abs(x), abs(y)
    m = np.fmod(absolute_x, absolute_y)
    c = absolute_y - m
    if m < c:
        r = m
    elif m > c:
        r = -c
    else:  # half-way: the even multiple
        r = m - 2.0 * np.fmod(0.5 * (absolute_x - m), absolute_y)
    return math.copysign(1.0, x) * r


@kernel
def largest(a: float, b: float) -> float:
    """Python's ``max(a, b)``: ``a`` unless ``b > a`` (so NaN and -0.0 fall as in Python)."""
    return b if b > a else a


@kernel
def smallest(a: float, b: float) -> float:
    """Python's ``min(a, b)``: ``a`` unless ``b < a``."""
    return b if b < a else a


@kernel
def clip(value: float, low: float, high: float) -> float:
    """``min(max(value, low), high)`` with Python's semantics (NaN passes through max)."""
    return smallest(largest(value, low), high)
