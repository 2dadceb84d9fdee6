"""The water as one run of floats, and the statement that evaluates it: what the compiled kernels read.

A current the scenario readers build (a constant, MSS's changing current, a Gauss-Markov process, a
depth profile, waves, or a sum of them; :mod:`auvtrack.scenario.sections`) is packed by
:func:`pack_current` into floats; :func:`water_at` gives its velocity, local rate and Jacobian at (t, p)
by calling each part's own statement, compiled (:func:`auvtrack.ocean._ppoly.cubic_at`,
:func:`auvtrack.ocean.changes.approach` and :func:`auvtrack.ocean.changes.current_of`,
:func:`auvtrack.ocean.waves.waves_at`): the equations the single run evaluates, summed part by part in
the order :class:`~auvtrack.ocean.field.Sum` sums them.

Layout from ``a``: the number of parts, then per part its kind (:data:`UNIFORM`, :data:`IN_DEPTH`,
:data:`IN_TIME`, :data:`CHANGES`, :data:`WAVES`), the number of its floats and the floats:

* uniform: (vx, vy, vz), m/s;
* in depth (a profile) or in time (a Gauss-Markov record): three piecewise cubics of z (m) or t (s);
* changes: :attr:`auvtrack.ocean.changes.ChangingCurrent.packed` (9);
* waves: :attr:`auvtrack.ocean.waves.SeaState.packed`.

A current that cannot be packed (an expression of t, compiled by SymPy) raises :class:`NotPacked`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auvtrack.ocean import _ppoly, changes, waves
from auvtrack.simulation.compiled import called, statement

__all__ = ["pack_current", "water_at", "has_waves", "NotPacked", "UNIFORM", "IN_DEPTH", "IN_TIME", "CHANGES",
           "WAVES"]

UNIFORM, IN_DEPTH, IN_TIME, CHANGES, WAVES = 0, 1, 2, 3, 4

_cubic_at = statement(_ppoly.cubic_at)
_cubic_size = statement(_ppoly.cubic_size)
_approach = statement(changes.approach)
_current_of = statement(changes.current_of)
_waves_at = called(waves.waves_at)


class NotPacked(ValueError):
    """A current without packed numbers (an expression of t): the compiled kernels do not cover it."""


def _parts(field: Any) -> list[list[float]]:
    from auvtrack.ocean.changes import ChangingCurrent
    from auvtrack.ocean.field import Sum, Uniform
    from auvtrack.ocean.gauss_markov import GaussMarkovCurrent
    from auvtrack.ocean.profile import DepthProfile
    from auvtrack.ocean.waves import SeaState

    if isinstance(field, Sum):
        return [p for part in field.parts for p in _parts(part)]
    if isinstance(field, Uniform):
        kind, data = UNIFORM, [float(v) for v in field.velocity(0.0, (0.0, 0.0, 0.0))]
    elif isinstance(field, DepthProfile):
        kind, data = IN_DEPTH, list(field.cubic.packed)
    elif isinstance(field, GaussMarkovCurrent):
        kind, data = IN_TIME, list(field.cubic.packed)
    elif isinstance(field, ChangingCurrent):
        kind, data = CHANGES, field.packed
    elif isinstance(field, SeaState):
        kind, data = WAVES, field.packed.tolist()
    else:
        raise NotPacked(f"a current of kind {type(field).__name__}")
    return [[float(kind), float(len(data)), *data]]


def pack_current(current: Any) -> np.ndarray:
    """The plants' or the law's current (``scenario.current``, or what the law knows of it) as floats.

    Parameters
    ----------
    current : Current
        A :class:`~auvtrack.ocean.currents.ConstantCurrent`, a field uniform in space as a current of t
        (:class:`~auvtrack.ocean.in_time.InTime`) or one met at the vehicle
        (:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`).

    Returns
    -------
    ndarray, shape (m,)
        This module's layout.

    Raises
    ------
    NotPacked
        For an expression of t.
    """
    from auvtrack.ocean.currents import ConstantCurrent

    if isinstance(current, ConstantCurrent):
        parts = [[float(UNIFORM), 3.0, *map(float, current.velocity)]]
    elif hasattr(current, "field"):  # InTime, WaterAtVehicle
        parts = _parts(current.field)
    else:
        raise NotPacked(f"a current of kind {type(current).__name__}")
    return np.array([float(len(parts))] + [v for p in parts for v in p])


def has_waves(f: np.ndarray, a: int = 0) -> bool:
    """Whether the water packed at ``f[a]`` has waves (a surface the vehicle must stay below)."""
    b = a + 1
    for _ in range(int(f[a])):
        if int(f[b]) == WAVES:
            return True
        b += 2 + int(f[b + 1])
    return False


@called
def water_at(f, a: int, t: float, x: float, y: float, z: float) -> tuple:
    """Velocity (m/s), local rate (m/s^2) and Jacobian (1/s, row by row) of the water packed at ``f[a]``.

    Parameters
    ----------
    f : ndarray
        Packed numbers (this module's layout from ``a``).
    a : int
        Where the water starts in ``f``.
    t : float
        Time, s.
    x, y, z : float
        Position of O, m, NED.

    Returns
    -------
    tuple of 15 float
        ``(vx, vy, vz, dvx/dt, dvy/dt, dvz/dt, J00, J01, J02, J10, ..., J22)``, inertial NED, the parts
        summed in their order.
    """
    e = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    b = a + 1
    for _ in range(int(f[a])):
        kind = int(f[b])
        d = b + 2
        if kind == UNIFORM:
            p = (f[d], f[d + 1], f[d + 2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        elif kind == IN_DEPTH or kind == IN_TIME:
            s = z if kind == IN_DEPTH else t
            d1 = d + _cubic_size(f, d)
            d2 = d1 + _cubic_size(f, d1)
            v0, s0 = _cubic_at(f, d, s)
            v1, s1 = _cubic_at(f, d1, s)
            v2, s2 = _cubic_at(f, d2, s)
            if kind == IN_DEPTH:
                p = (v0, v1, v2, 0.0, 0.0, 0.0, 0.0, 0.0, s0, 0.0, 0.0, s1, 0.0, 0.0, s2)
            else:
                p = (v0, v1, v2, s0, s1, s2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        elif kind == CHANGES:  # changes.changing_at
            v, dv = _approach(t, f[d], f[d + 1], f[d + 2], f[d + 3])
            bb, db = _approach(t, f[d + 4], f[d + 5], f[d + 6], f[d + 7])
            c = _current_of(v, dv, bb, db, f[d + 8])
            p = (c[0], c[1], c[2], c[3], c[4], c[5], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        else:
            p = _waves_at(f, d, t, x, y, z)
        if int(f[a]) == 1:
            return p
        e = (e[0] + p[0], e[1] + p[1], e[2] + p[2], e[3] + p[3], e[4] + p[4], e[5] + p[5], e[6] + p[6],
             e[7] + p[7], e[8] + p[8], e[9] + p[9], e[10] + p[10], e[11] + p[11], e[12] + p[12], e[13] + p[13],
             e[14] + p[14])
        b = d + int(f[b + 1])
    return e
