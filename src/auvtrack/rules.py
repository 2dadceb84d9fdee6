"""Argument checks shared by the constructors and the scenario reader: one wording for every message.

Each raises :class:`~auvtrack.errors.ConfigError` naming ``key``: the dotted
name of the setting in a scenario file (``"reference.radius"``), which is also
the name of the constructor's argument, so that a value refused in Python and
the same value refused in a file give the same line.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError

__all__ = ["is_number", "number", "vector", "finite_floats", "check_magnitude", "check_dissipative",
           "check_dissipative_quadratic", "MAX_MAGNITUDE", "MIN_MAGNITUDE"]

_DOF = ("u", "v", "w", "p", "q", "r")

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


def _direction(nu) -> str:
    return "[" + ", ".join(f"{v:.3g}" for v in np.asarray(nu, dtype=float).tolist()) + "] (u v w p q r)"


def check_dissipative(matrix: Any, key: str) -> None:
    """Refuse a linear damping matrix that injects energy: ``(D + D^T) / 2`` must be positive semi-definite.

    The damping's power is ``-nu^T D nu = -nu^T ((D + D^T) / 2) nu``: a negative eigenvalue of the
    symmetric part is a velocity along which the water pushes the vehicle on. A non-negative diagonal
    does not rule it out (``[[1, 5], [5, 1]]`` has eigenvalue -4 along (1, -1) / sqrt 2).

    Parameters
    ----------
    matrix : array_like, shape (n, n)
        Finite.
    key : str
        Its name in messages (``"linear_damping"``).
    """
    d = np.asarray(matrix, dtype=float)
    sym = 0.5 * (d + d.T)
    values, vectors = np.linalg.eigh(sym)
    scale = float(np.abs(values).max()) if values.size else 0.0
    if values.size and values[0] < -1e-12 * scale:
        raise ConfigError(key, f"injects energy: its symmetric part (D + D^T)/2 must be positive semi-definite, "
                          f"but its smallest eigenvalue is {values[0]:.4g}, along nu = {_direction(vectors[:, 0])}")


@functools.lru_cache(maxsize=4)
def _unit_directions(n: int) -> Any:
    """Directions on the unit sphere of R^n: the axes, every pair of axes at 1 deg steps, and 4,000 more."""
    angles = np.radians(np.arange(360.0))
    rows = [np.eye(n)]
    for i in range(n):
        for j in range(i + 1, n):
            pair = np.zeros((angles.size, n))
            pair[:, i], pair[:, j] = np.cos(angles), np.sin(angles)
            rows.append(pair)
    extra = np.random.default_rng(0).standard_normal((4000, n))
    rows.append(extra / np.linalg.norm(extra, axis=1, keepdims=True))
    out = np.vstack(rows)
    out.flags.writeable = False
    return out


def check_dissipative_quadratic(matrix: Any, key: str) -> None:
    """Refuse a quadratic damping ``D_quad`` whose force ``D_quad (|nu| nu)`` injects energy along some ``nu``.

    Its power ``-nu^T D_quad (|nu| nu)`` is of degree 3 in ``nu``, so no eigenvalue decides it; it is
    checked on directions of the unit sphere (:func:`_unit_directions`: every pair of axes finely, and
    many others), which catches every matrix that injects energy in a plane of two axes.
    """
    d = np.asarray(matrix, dtype=float)
    nu = _unit_directions(d.shape[0])
    power = np.einsum("ki,ij,kj->k", nu, d, np.abs(nu) * nu)
    k = int(np.argmin(power))
    if power[k] < -1e-12 * max(float(np.abs(d).max()), 1e-300):
        raise ConfigError(key, f"injects energy: nu^T D_quad (|nu| nu) = {power[k]:.4g} < 0 along the unit "
                          f"nu = {_direction(nu[k])} (the damping must take energy out along every velocity)")
