"""The compiler's settings, and the few functions of Python's math that numba lacks.

Every kernel is compiled with :func:`kernel`: numba's ``njit`` in nopython mode, its
machine code cached on disk (``cache=True``), so a second process loads it instead of
compiling. No fast-math: the kernels' float operations are IEEE's, in the order the
Python classes write them, so both paths agree to the last bit but where libm and
CPython differ (``math.hypot``, by at most an ulp).

The cache is kept per version of the kernels' sources: numba checks only a function's
own file, so a caller's cached code would keep an edited callee's old body (its
machine code has the callee's inside). Each version's cache is a folder named after a
hash of every module of this package, under ``NUMBA_CACHE_DIR`` when it is set, else
beside the sources in ``__pycache__/numba``.
"""

import hashlib
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar, cast

import numba
import numpy as np


def fingerprint(folder: Path) -> str:
    """A hash of every module in ``folder`` (names and sources): the kernels' version."""
    digest = hashlib.sha256()
    for path in sorted(folder.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


_HERE = Path(__file__).resolve().parent
CACHE = Path(os.environ.get("NUMBA_CACHE_DIR") or _HERE / "__pycache__" / "numba") / fingerprint(
    _HERE
)

F = TypeVar("F", bound=Callable)


def kernel(function: F) -> F:
    """``function`` compiled (nopython) and cached in :data:`CACHE`."""
    config = numba.config  # its settings are set at run time: the type checker sees none
    previous = config.CACHE_DIR  # type: ignore[attr-defined]  # read as the decorator runs
    config.CACHE_DIR = str(CACHE)  # type: ignore[attr-defined]
    try:
        return cast(F, numba.njit(cache=True)(function))
    finally:
        config.CACHE_DIR = previous  # type: ignore[attr-defined]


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


@kernel
def rotation_from_quaternion(x: float, y: float, z: float, w: float, out: np.ndarray) -> None:
    """``orientation.rotation_from_quaternion`` into ``out``: row-major R of (x, y, z, w)."""
    out[0] = 1.0 - 2.0 * (y * y + z * z)
    out[1] = 2.0 * (x * y - z * w)
    out[2] = 2.0 * (x * z + y * w)
    out[3] = 2.0 * (x * y + z * w)
    out[4] = 1.0 - 2.0 * (x * x + z * z)
    out[5] = 2.0 * (y * z - x * w)
    out[6] = 2.0 * (x * z - y * w)
    out[7] = 2.0 * (y * z + x * w)
    out[8] = 1.0 - 2.0 * (x * x + y * y)
