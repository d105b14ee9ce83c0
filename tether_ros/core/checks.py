"""Validation helpers shared by the frozen model dataclasses."""

from __future__ import annotations

import math

from tether_ros.core.errors import ModelParameterError, ParameterError


def require_finite(name: str, value: float, error: type[ParameterError] = ModelParameterError) -> float:
    """Return ``value`` as float, or raise naming ``name`` if it is NaN or infinite."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise error(name, value, "must be a real number") from None
    if not math.isfinite(number):
        raise error(name, value, "must be finite")
    return number


def require_positive(name: str, value: float, error: type[ParameterError] = ModelParameterError) -> float:
    """Return ``value`` if finite and > 0, else raise naming ``name``."""
    number = require_finite(name, value, error)
    if number <= 0.0:
        raise error(name, value, "must be > 0")
    return number


def require_non_negative(name: str, value: float, error: type[ParameterError] = ModelParameterError) -> float:
    """Return ``value`` if finite and >= 0, else raise naming ``name``."""
    number = require_finite(name, value, error)
    if number < 0.0:
        raise error(name, value, "must be >= 0")
    return number
