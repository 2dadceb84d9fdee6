"""Argument checks shared by the constructors and the scenario reader: one wording for every message.

Each raises :class:`~auvtrack.errors.ConfigError` naming ``key``: the dotted
name of the setting in a scenario file (``"reference.radius"``), which is also
the name of the constructor's argument, so that a value refused in Python and
the same value refused in a file give the same line.
"""

from __future__ import annotations

import math
from typing import Any

from auvtrack.errors import ConfigError

__all__ = ["is_number", "number", "vector", "finite_floats", "check_magnitude", "MAX_MAGNITUDE", "MIN_MAGNITUDE"]

MAX_MAGNITUDE = 1e9  #: largest |number| in a scenario (m, s, 1/s, m/s, ...)
MIN_MAGNITUDE = 1e-15  #: smallest nonzero |number|: below it, products underflow and quotients overflow


def check_magnitude(key: str, v: float) -> float:
    """Refuse a number no scenario means: beyond 1e9 or, unless zero, below 1e-15 in magnitude.

    Such values (waypoints at 1e16 m, a speed of 1e-320 m/s, a direction of
    1e-200) overflow or underflow inside the computation; refusing them where
    every number is read is the one rule that keeps every later computation finite.
    """
    if abs(v) > MAX_MAGNITUDE or (v != 0 and abs(v) < MIN_MAGNITUDE):
        raise ConfigError(key, f"{v:g} is out of range (0, or 1e-15 <= |x| <= 1e9)")
    return v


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
    check_magnitude(key, v)
    if positive and v <= 0:
        raise ConfigError(key, f"must be > 0, got {v:g}")
    if minimum is not None and v < minimum:
        raise ConfigError(key, f"must be >= {minimum:g}, got {v:g}")
    return v


def vector(value: Any, n: int, key: str) -> tuple[float, ...]:
    """``value`` as ``n`` finite floats (any sequence, a NumPy array included), each of a sane magnitude."""
    return tuple(check_magnitude(f"{key}[{i}]", v) for i, v in enumerate(finite_floats(value, n, key)))


def finite_floats(value: Any, n: int, key: str) -> list[float]:
    """``value`` as a list of ``n`` finite floats (any sequence, a NumPy array included); no magnitude rule.

    For states handed to a model (``eta``, ``nu``, ``controls``), where tiny values are legitimate.
    """
    dtype = getattr(value, "dtype", None)
    if dtype is not None and dtype.kind in "iuf" and getattr(value, "shape", None) == (n,):
        items = [float(v) for v in value.tolist()]  # a NumPy vector: its numbers are numbers
    else:
        try:
            items = list(value)
        except TypeError:
            items = []
        if not all(is_number(v) or _is_numpy_number(v) for v in items):
            items = []
        items = [float(v) for v in items]
    if len(items) != n or not all(map(math.isfinite, items)):
        raise ConfigError(key, f"expected {n} finite numbers, got {value!r}")
    return items


def _is_numpy_number(v: Any) -> bool:
    return type(v).__module__ == "numpy" and hasattr(v, "dtype") and v.dtype.kind in "iuf" and v.ndim == 0
