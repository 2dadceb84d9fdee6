"""Piecewise cubics on floats: the per-evaluation arithmetic of the profile and Gauss-Markov fields.

A SciPy interpolant (:class:`~scipy.interpolate.PchipInterpolator`,
:class:`~scipy.interpolate.CubicSpline`) is built once; its breakpoints ``x`` (n,) and local
coefficients ``c`` (4, n - 1) (``c[0]`` multiplies ``dx^3``) are packed into one flat run of floats
(:func:`pack_cubic`) that :func:`cubic_at` evaluates with a binary search and Horner's rule, loops and
floats only: the single run calls it on a list, the compiled kernels on their packed array
(:mod:`auvtrack.ocean.packed`). Outside ``[x[0], x[-1]]`` the value is held at the end value and the
derivative is zero.

Packed layout, from ``a``: ``n``; then for n >= 2 the breakpoints ``x[0:n]``, the coefficients interval
by interval (``c0_i, c1_i, c2_i, c3_i``), and the value at ``x[-1]``; for a constant, ``n = 0`` and the
value. Its length is :func:`cubic_size`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["cubic_at", "cubic_size", "pack_cubic", "PiecewiseCubic"]


def cubic_size(f: Sequence[float], a: int) -> int:
    """Number of floats the piecewise cubic packed at ``f[a]`` takes."""
    n = int(f[a])
    return 2 if n == 0 else 2 + n + 4 * (n - 1)


def pack_cubic(piece) -> list[float]:
    """A constant (float) or ``(x (n,), c (4, n - 1), y_last)`` as the flat layout of this module."""
    if isinstance(piece, float):
        return [0.0, piece]
    x, c, y_last = piece
    x = np.asarray(x, dtype=float)
    c = np.asarray(c, dtype=float)
    return [float(len(x)), *x.tolist(), *c.T.ravel().tolist(), float(y_last)]


def cubic_at(f, a: int, t: float) -> tuple[float, float]:
    """Value and first derivative at ``t`` of the piecewise cubic packed at ``f[a]``, held beyond the ends.

    Parameters
    ----------
    f : sequence of float or ndarray
        The packed numbers (this module's layout from ``a``).
    a : int
        Where the cubic starts in ``f``.
    t : float
        Where to evaluate (the unit of its breakpoints: s or m).

    Returns
    -------
    (float, float)
        p(t) and dp/dt, ``p = c0 d^3 + c1 d^2 + c2 d + c3`` with ``d = t - x[i]`` on the interval
        ``x[i] <= t < x[i + 1]``; beyond the ends the end value and 0.
    """
    n = int(f[a])
    if n == 0:
        return f[a + 1], 0.0
    x0 = a + 1
    c0 = x0 + n
    if t <= f[x0]:
        return f[c0 + 3], 0.0
    if t >= f[x0 + n - 1]:
        return f[c0 + 4 * (n - 1)], 0.0
    lo = 0
    hi = n - 2
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if f[x0 + mid] <= t:
            lo = mid
        else:
            hi = mid - 1
    d = t - f[x0 + lo]
    c = c0 + 4 * lo
    value = ((f[c] * d + f[c + 1]) * d + f[c + 2]) * d + f[c + 3]
    slope = (3.0 * f[c] * d + 2.0 * f[c + 1]) * d + f[c + 2]
    return value, slope


class PiecewiseCubic:
    """Three piecewise cubics (one per component) of one variable, held beyond their ends.

    Parameters
    ----------
    pieces : sequence of 3 (x, c, y_last) or float
        Per component the breakpoints and coefficients of a SciPy ``PPoly`` and the value at the
        last breakpoint, or a float for a component that is constant.

    Attributes
    ----------
    packed : list of float
        The three cubics one after the other in :func:`cubic_at`'s layout (what a kernel packs).
    """

    def __init__(self, pieces) -> None:
        self.packed: list[float] = []
        self._starts: list[int] = []
        for p in pieces:
            self._starts.append(len(self.packed))
            self.packed += pack_cubic(p if not isinstance(p, (int, np.floating)) else float(p))

    def __call__(self, t: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """``((v0, v1, v2), (dv0, dv1, dv2))`` at ``t``."""
        f, (a0, a1, a2) = self.packed, self._starts
        v0, s0 = cubic_at(f, a0, t)
        v1, s1 = cubic_at(f, a1, t)
        v2, s2 = cubic_at(f, a2, t)
        return (v0, v1, v2), (s0, s1, s2)
