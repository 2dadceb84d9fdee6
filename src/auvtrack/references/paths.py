"""Paths of E (inertial NED, m) with exact derivatives: spiral, expressions, helix, circle, loop, lemniscate, line."""

from __future__ import annotations

import math
from dataclasses import dataclass

from auvtrack.references.base import Path, _xp
from auvtrack.references.catalog import PATHS, Key, register
from auvtrack.rules import number, vector

__all__ = ["Spiral", "ExpressionPath", "helix", "circle", "loop", "lemniscate", "line", "spiral_at"]


def spiral_at(s, co, t, r, w, cx, cy, cz, c):
    """The spiral's position, velocity and acceleration (m, m/s, m/s^2; three 3-tuples) at time ``t`` (s).

    ``s, co``: sin and cos of ``w t`` (the caller's: :mod:`math`, NumPy, or a compiled kernel's own);
    ``r`` radius (m), ``w`` angular rate (rad/s), ``(cx, cy, cz)`` the centre at t = 0 (m), ``c`` the climb
    rate (m/s, NED). Plain arithmetic: floats or arrays alike, and compiled unchanged by the sweep kernels.
    """
    zero = 0.0 * t
    return ((cx + r * s, cy - r * co, cz + c * t), (r * w * co, r * w * s, c + zero),
            (-r * w * w * s, r * w * w * co, zero))


@register(PATHS, "spiral", "radius", "omega", Key("center", "vector"), "climb_rate")
@dataclass(frozen=True)
class Spiral(Path):
    """The lecture's spiral (page 11): a helix about a vertical axis.

    ``x = cx + r sin(w t)``, ``y = cy - r cos(w t)``, ``z = cz + c t``.

    Parameters
    ----------
    radius : float
        r, m.
    omega : float
        Angular rate w (the lecture's ``wmin``), rad/s.
    center : sequence of 3 float
        pc, the centre at t = 0 (inertial, m).
    climb_rate : float
        dz/dt, m/s (NED: positive is downwards). The lecture uses 0.25 w.
    """

    radius: float = 2.0
    omega: float = 0.1
    center: tuple[float, float, float] = (0.0, 0.0, -3.0)
    climb_rate: float = 0.025

    def __post_init__(self):
        object.__setattr__(self, "radius", number(self.radius, "reference.radius", positive=True))
        object.__setattr__(self, "omega", number(self.omega, "reference.omega"))
        object.__setattr__(self, "center", vector(self.center, 3, "reference.center"))
        object.__setattr__(self, "climb_rate", number(self.climb_rate, "reference.climb_rate"))

    def __call__(self, t):
        m = _xp(t)
        r, w, (cx, cy, cz), c = self.radius, self.omega, self.center, self.climb_rate
        return spiral_at(m.sin(w * t), m.cos(w * t), t, r, w, cx, cy, cz, c)

    def _jerk(self, t):
        m = _xp(t)
        r, w = self.radius, self.omega
        return (-r * w**3 * m.cos(w * t), -r * w**3 * m.sin(w * t), 0.0 * t)


@register(PATHS, "expression", *(Key(k, "expression") for k in "xyz"), wants_keys=True)
class ExpressionPath(Path):
    """A path given by three expressions of t (SymPy), derivatives exact and compiled once.

    Parameters
    ----------
    x, y, z : sympy.Expr
        Position of E, inertial NED, m, as expressions of :data:`auvtrack.references.expressions.T`.
    keys : sequence of 3 str
        Setting names for messages.
    """

    def __init__(self, x, y, z, keys=("reference.x", "reference.y", "reference.z")):
        self.exprs = (x, y, z)
        self.keys = tuple(keys)
        self._compiled = _Compiled(self.exprs, self.keys, 2)

    def __call__(self, t):
        v = self._compiled.get(2)(t)
        return v[0:3], v[3:6], v[6:9]

    def _jerk(self, t):
        v = self._compiled.get(3)(t)
        return v[9:12]

    def check(self, times) -> None:
        """Refuse a path that is not finite at some of ``times``."""
        self._compiled.get(2).check_finite(times, self.keys)


class _Compiled:
    """Expressions compiled on first use, per derivative order; pickles as the expressions alone.

    A lambdified function cannot be pickled; SymPy expressions can. So a
    scenario sent to a worker process carries the expressions and compiles
    them again there, once.
    """

    def __init__(self, exprs, keys, order: int):
        self.exprs, self.keys = tuple(exprs), tuple(keys)
        self._cache: dict = {}
        self.get(order)  # compile now: a bad expression is refused where it is written

    def get(self, order: int):
        f = self._cache.get(order)
        if f is None:
            from auvtrack.references.expressions import CompiledVector

            f = self._cache[order] = CompiledVector(self.exprs, order, self.keys)
        return f

    def __getstate__(self):
        return {"exprs": self.exprs, "keys": self.keys, "_cache": {}}


@register(PATHS, "helix", "radius", "pitch", "omega", Key("center", "vector"), "phase")
def helix(radius: float, pitch: float, omega: float, center=(0.0, 0.0, 0.0), phase: float = 0.0) -> ExpressionPath:
    """Helix about a vertical axis: radius (m), pitch (m of depth per turn, + downwards), rate omega (rad/s)."""
    import sympy as sp

    from auvtrack.references.expressions import T

    radius, pitch, omega = (number(radius, "reference.radius", positive=True), number(pitch, "reference.pitch"),
                            number(omega, "reference.omega"))
    center, phase = vector(center, 3, "reference.center"), number(phase, "reference.phase")
    a = omega * T + phase
    cx, cy, cz = center
    return ExpressionPath(cx + radius * sp.cos(a), cy + radius * sp.sin(a), cz + pitch * omega / (2 * sp.pi) * T)


@register(PATHS, "circle", "radius", "omega", Key("center", "vector"), "phase")
def circle(radius: float, omega: float, center=(0.0, 0.0, 0.0), phase: float = 0.0) -> ExpressionPath:
    """Horizontal circle at the depth of ``center``."""
    return helix(radius, 0.0, omega, center, phase)


@register(PATHS, "loop", "radius", "speed", Key("center", "vector"), "heading")
def loop(radius: float, speed: float, center=(0.0, 0.0, 0.0), heading: float = 0.0) -> ExpressionPath:
    """A vertical circle (a loop) about ``center`` (m) in the vertical plane of ``heading`` (rad; 0: the x-z plane).

    It starts at the lowest point (``center`` + radius down) moving along the heading at ``speed``
    (m/s), pitches up through +90 deg, passes inverted over the top, and down through -90 deg:
    ``s = R sin(a)``, ``z = z_c + R cos(a)``, ``a = (speed / R) t``, with s along the heading. Exact
    derivatives (SymPy's, to the jerk). Flown looking along the tangent with ``lateral`` (body y towards
    the plane's normal), its attitude is smooth only as a rotation: ``simulation.attitude = "quaternion"``.
    """
    import sympy as sp

    from auvtrack.references.expressions import T

    radius, speed = number(radius, "reference.radius", positive=True), number(speed, "reference.speed", positive=True)
    center, heading = vector(center, 3, "reference.center"), number(heading, "reference.heading")
    a = speed / radius * T
    s = radius * sp.sin(a)
    cx, cy, cz = center
    return ExpressionPath(cx + math.cos(heading) * s, cy + math.sin(heading) * s, cz + radius * sp.cos(a))


@register(PATHS, "lemniscate", "size", "omega", Key("center", "vector"), "phase")
def lemniscate(size: float, omega: float, center=(0.0, 0.0, 0.0), phase: float = 0.0) -> ExpressionPath:
    """Lemniscate of Bernoulli (a horizontal figure eight): half-length ``size`` (m), one loop pair per 2 pi/omega."""
    import sympy as sp

    from auvtrack.references.expressions import T

    size, omega = number(size, "reference.size", positive=True), number(omega, "reference.omega")
    center, phase = vector(center, 3, "reference.center"), number(phase, "reference.phase")
    s = omega * T + phase
    d = 1 + sp.sin(s) ** 2
    cx, cy, cz = center
    return ExpressionPath(cx + size * sp.cos(s) / d, cy + size * sp.sin(s) * sp.cos(s) / d, cz + 0 * T)


@register(PATHS, "line", Key("start", "vector"), Key("velocity", "vector"))
def line(start, velocity) -> ExpressionPath:
    """Straight line from ``start`` (m) at constant ``velocity`` (m/s), inertial."""
    from auvtrack.references.expressions import T

    start, velocity = vector(start, 3, "reference.start"), vector(velocity, 3, "reference.velocity")
    return ExpressionPath(*(p + v * T for p, v in zip(start, velocity)))
