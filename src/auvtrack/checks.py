"""Argument checks shared by the constructors and the scenario reader: one wording for every message.

Each raises :class:`~auvtrack.errors.ConfigError` naming ``key``: the dotted
name of the setting in a scenario file (``"reference.radius"``), which is also
the name of the constructor's argument, so that a value refused in Python and
the same value refused in a file give the same line.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import ConfigError

__all__ = ["is_number", "number", "vector"]


def is_number(value: Any) -> bool:
    """An int or a float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def number(value: Any, key: str, *, positive: bool = False, minimum: float | None = None) -> float:
    """``value`` as a finite float, optionally > 0 or >= ``minimum``."""
    if not is_number(value):
        raise ConfigError(key, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, f"must be finite, got {v}")
    if positive and v <= 0:
        raise ConfigError(key, f"must be > 0, got {v:g}")
    if minimum is not None and v < minimum:
        raise ConfigError(key, f"must be >= {minimum:g}, got {v:g}")
    return v


def vector(value: Any, n: int, key: str) -> tuple[float, ...]:
    """``value`` as ``n`` finite floats (any sequence, a NumPy array included)."""
    try:
        items = list(value)
    except TypeError:
        items = None
    if items is None or len(items) != n or not all(is_number(v) or _is_numpy_number(v) for v in items) or not all(
            math.isfinite(float(v)) for v in items):
        raise ConfigError(key, f"expected {n} finite numbers, got {value!r}")
    return tuple(float(v) for v in items)


def _is_numpy_number(v: Any) -> bool:
    return type(v).__module__ == "numpy" and hasattr(v, "dtype") and v.dtype.kind in "iuf" and v.ndim == 0
