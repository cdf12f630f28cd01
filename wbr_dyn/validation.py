"""Checks for parameters, shared by every frozen parameter dataclass."""

import math

from .exceptions import ParameterError


def require_finite(name: str, value: float) -> None:
    """Raise :class:`ParameterError` unless ``value`` is a finite number."""
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{name} must be a finite number, got {value!r}")


def require_positive(name: str, value: float) -> None:
    """Raise :class:`ParameterError` unless ``value`` is finite and > 0."""
    require_finite(name, value)
    if value <= 0.0:
        raise ParameterError(f"{name} must be > 0, got {value!r}")


def require_nonnegative(name: str, value: float) -> None:
    """Raise :class:`ParameterError` unless ``value`` is finite and >= 0."""
    require_finite(name, value)
    if value < 0.0:
        raise ParameterError(f"{name} must be >= 0, got {value!r}")


def require_interval(name: str, lower: float, upper: float) -> None:
    """Raise :class:`ParameterError` unless ``lower < upper``, both finite."""
    require_finite(f"{name} lower bound", lower)
    require_finite(f"{name} upper bound", upper)
    if not lower < upper:
        raise ParameterError(f"{name} needs lower < upper, got [{lower!r}, {upper!r}]")
