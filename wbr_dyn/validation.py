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


def require_interval(lower_name: str, lower: float, upper_name: str, upper: float) -> None:
    """Raise :class:`ParameterError` unless ``lower < upper``, both finite.

    Args:
        lower_name: The lower bound's parameter name, for the message.
        lower: The lower bound.
        upper_name: The upper bound's parameter name.
        upper: The upper bound.
    """
    require_finite(lower_name, lower)
    require_finite(upper_name, upper)
    if not lower < upper:
        raise ParameterError(f"{lower_name} must be below {upper_name}, got [{lower!r}, {upper!r}]")
