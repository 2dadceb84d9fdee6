"""A path through waypoints: a C2 cubic spline at a given speed, its corners optionally rounded."""

from __future__ import annotations

import math

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.references.base import Path, Vec3
from auvtrack.references.catalog import PATHS, Key, register
from auvtrack.rules import number, vector
from auvtrack.simulation.compiled import statement

__all__ = ["Waypoints", "rounded_corners", "spline_jet", "jet_at", "packed_size"]


def packed_size(pieces: int) -> int:
    """Length of a packed spline of ``pieces`` cubic pieces (:attr:`Waypoints.packed`): knots, coefficients, end."""
    return pieces + 1 + 12 * pieces + 6


def spline_jet(S, o, n, t):
    """Position, velocity, acceleration and jerk (m, m/s, m/s^2, m/s^3; 12 floats) of the packed spline at t (s).

    ``S[o:]`` holds the n + 1 knot times, the coefficients ``[piece][axis][power 3..0]`` (12 n), the end
    position and velocity (6) (:attr:`Waypoints.packed`). On the piece of ``t`` (the last knot at or before
    it, as ``bisect_right``): Horner's scheme and its derivatives; after the last knot, the straight run with
    the end velocity. Plain floats: :meth:`Waypoints.jet` calls it compiled, and so do the sweep kernels.
    """
    end = o + n + 1 + 12 * n
    if t > S[o + n]:
        s = t - S[o + n]
        return (S[end] + s * S[end + 3], S[end + 1] + s * S[end + 4], S[end + 2] + s * S[end + 5],
                S[end + 3], S[end + 4], S[end + 5], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    lo, hi = 0, n + 1
    while lo < hi:  # bisect_right over the knots
        mid = (lo + hi) // 2
        if t < S[o + mid]:
            hi = mid
        else:
            lo = mid + 1
    i = min(max(lo - 1, 0), n - 1)
    h = t - S[o + i]
    c = o + n + 1 + 12 * i
    p0, d0, a0, j0 = _cubic(S[c], S[c + 1], S[c + 2], S[c + 3], h)
    p1, d1, a1, j1 = _cubic(S[c + 4], S[c + 5], S[c + 6], S[c + 7], h)
    p2, d2, a2, j2 = _cubic(S[c + 8], S[c + 9], S[c + 10], S[c + 11], h)
    return (p0, p1, p2, d0, d1, d2, a0, a1, a2, j0, j1, j2)


def _cubic(c3, c2, c1, c0, h):
    """``c3 h^3 + c2 h^2 + c1 h + c0`` and its three derivatives, by Horner's scheme."""
    return (((c3 * h + c2) * h + c1) * h + c0, (3.0 * c3 * h + 2.0 * c2) * h + c1, 6.0 * c3 * h + 2.0 * c2,
            6.0 * c3)


#: The most points a path with rounded corners is sampled at (a spline of 100,000 pieces: 10 MB of numbers).
MAX_POINTS = 100_000

_cubic = statement(_cubic)
#: :func:`spline_jet` compiled (Waypoints.jet and the sweep kernels call it).
jet_at = statement(spline_jet)


@register(PATHS, "waypoints", Key("points", "raw"), "speed", "turn_radius")
class Waypoints(Path):
    """A C2 cubic spline through waypoints, travelled at a nominal speed.

    Knot times follow the chord lengths: ``t_i = sum |p_k - p_(k-1)| / speed``.
    The spline has natural ends (zero acceleration at both ends, so the vehicle
    never comes to rest and the tangent attitude stays defined); after the last
    point it continues in a straight line with the end velocity. Derivatives
    are the spline's own, exact.

    With ``turn_radius`` R > 0 the corners are rounded first (:func:`rounded_corners`):
    each interior waypoint is replaced by a circular arc of radius R tangent to
    both legs, and the straight stretches get points as dense, so that the spline
    runs straight along the legs and turns on the arcs at the nominal speed (yaw
    rate speed / R), as a vehicle steered by fins can. Without it the spline cuts
    inside each corner and overshoots beyond it, with a turn as tight as the
    points make it.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Waypoints, inertial NED, m (n >= 2, consecutive points distinct).
    speed : float
        Nominal speed along the path, m/s.
    turn_radius : float
        R, m: round the corners (0, the default: the spline through the points as given).
    """

    def __init__(self, points, speed: float, turn_radius: float = 0.0):
        from scipy.interpolate import CubicSpline

        pts = _points(points)
        speed = number(speed, "reference.speed", positive=True)
        turn_radius = number(turn_radius, "reference.turn_radius")
        if turn_radius < 0:
            raise ConfigError("reference.turn_radius", f"must be >= 0 (0: corners as given), got {turn_radius:g}")
        self.waypoints = pts
        self.turn_radius = float(turn_radius)
        if turn_radius > 0:
            pts = rounded_corners(pts, turn_radius)
        steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        self.points = pts
        self.speed = float(speed)
        self.knots = np.concatenate([[0.0], np.cumsum(steps) / speed])
        self.spline = CubicSpline(self.knots, pts, bc_type="natural" if len(pts) > 2 else "not-a-knot")
        self._d1 = self.spline.derivative(1)
        self._d2 = self.spline.derivative(2)
        self._d3 = self.spline.derivative(3)
        self.t_end = float(self.knots[-1])
        self._p_end = self.spline(self.t_end)
        self._v_end = self._d1(self.t_end)
        #: The spline packed for :func:`spline_jet`: knots, coefficients [piece][axis][power 3..0], end position and
        #: velocity; shape (packed_size(pieces),).
        self.pieces = len(self.knots) - 1
        self.packed = np.concatenate([self.knots, np.transpose(self.spline.c, (1, 2, 0)).ravel(), self._p_end,
                                      self._v_end])

    def jet(self, t, order: int = 3) -> tuple[Vec3, ...]:
        """As :meth:`Path.jet`; a float ``t`` is evaluated on floats (Horner on the piece), arrays by SciPy."""
        if not isinstance(t, float):
            return super().jet(t, order)  # arrays: __call__ and _jerk
        j = jet_at(self.packed, 0, self.pieces, t)
        return ((j[0], j[1], j[2]), (j[3], j[4], j[5]), (j[6], j[7], j[8]), (j[9], j[10], j[11]))[: order + 1]

    def __call__(self, t):
        if isinstance(t, (float, int)):
            return self.jet(float(t), 2)
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        inside = np.minimum(tt, self.t_end)
        p, dp, ddp = self.spline(inside), self._d1(inside), self._d2(inside)
        after = tt > self.t_end
        if after.any():
            p[after] = self._p_end + np.outer(tt[after] - self.t_end, self._v_end)
            dp[after] = self._v_end
            ddp[after] = 0.0
        return tuple(p.T), tuple(dp.T), tuple(ddp.T)

    def _jerk(self, t):
        """Third derivative: piecewise constant inside (the spline's own), zero on the straight run after."""
        if isinstance(t, (float, int)):
            return self.jet(float(t), 3)[3]
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        j = self._d3(np.minimum(tt, self.t_end))
        j[tt > self.t_end] = 0.0
        return tuple(j.T)


def rounded_corners(points: np.ndarray, radius: float, max_angle: float = math.radians(15.0)) -> np.ndarray:
    """Points along a polyline with every corner replaced by a circular arc of ``radius`` (m).

    At an interior point with unit directions a (in) and b (out) turning by
    ``theta = acos(a . b)``, the arc starts ``d = R tan(theta / 2)`` before the
    corner and ends d after it, centred on the bisector at ``R / cos(theta / 2)``;
    it is sampled every ``max_angle`` at most, and each straight stretch as
    densely (every ``R max_angle``), so that the spline through them rings little
    where a turn starts.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        The polyline, m (consecutive points distinct).
    radius : float
        R > 0, m.

    Returns
    -------
    ndarray, shape (m, 3)

    Raises
    ------
    ConfigError
        Key ``reference.turn_radius`` when two arcs would overlap on a leg (R too large for it), or when R is
        so small against the path that it would take more than :data:`MAX_POINTS` points.
    """
    legs = np.diff(points, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
    spacing = radius * max_angle  # as the points of the arcs: the spline then rings little where a turn starts
    count = float(lengths.sum()) / spacing + len(points) * (math.pi / max_angle + 2)
    least = float(lengths.sum()) / max_angle / (MAX_POINTS - len(points) * (math.pi / max_angle + 2))
    if not count <= MAX_POINTS:  # before any is made: R sets the density of the points along the whole path
        raise ConfigError("reference.turn_radius", f"{radius:g} m would sample the path at {count:.3g} points (every "
                          f"{spacing:.3g} m), more than {MAX_POINTS:,}: give a turn radius of at least "
                          f"{least:.3g} m, or 0")
    units = legs / lengths[:, None]
    arcs = []  # per interior point: (tangent length d, sampled arc points)
    for i in range(1, len(points) - 1):
        a, b = units[i - 1], units[i]
        theta = math.acos(min(1.0, max(-1.0, float(a @ b))))
        if theta < 1e-9:
            arcs.append((0.0, [points[i]]))
            continue
        if theta > math.pi - 1e-6:
            raise ConfigError("reference.points", f"points[{i}] turns back on its leg (180 deg): give two corners")
        d = radius * math.tan(theta / 2)
        centre = points[i] + (b - a) / np.linalg.norm(b - a) * radius / math.cos(theta / 2)
        u0, u1 = (points[i] - d * a - centre) / radius, (points[i] + d * b - centre) / radius
        n = max(2, math.ceil(theta / max_angle))
        arcs.append((d, [centre + radius * (math.sin((1 - s) * theta) * u0 + math.sin(s * theta) * u1)
                         / math.sin(theta) for s in np.linspace(0.0, 1.0, n + 1)]))
    out = [points[0]]
    for i in range(len(legs)):
        d_in = arcs[i - 1][0] if i > 0 else 0.0
        d_out = arcs[i][0] if i < len(arcs) else 0.0
        if d_in + d_out > lengths[i] * (1 + 1e-12):
            raise ConfigError("reference.turn_radius", f"{radius:g} m is too large for the leg from points[{i}] "
                              f"to points[{i + 1}] ({lengths[i]:.4g} m; its corners need {d_in + d_out:.4g} m)")
        start, stop = points[i] + d_in * units[i], points[i + 1] - d_out * units[i]
        straight = float(np.linalg.norm(stop - start))
        n = math.ceil(straight / spacing - 1e-9)
        out += [start + (stop - start) * k / n for k in range(1, n)] if n > 1 else []
        if i < len(arcs):
            out += arcs[i][1]
        else:
            out.append(points[-1])
    # Keep the points distinct (an arc ends where the next straight stretch starts).
    keep = [out[0]]
    for p in out[1:]:
        if np.linalg.norm(p - keep[-1]) > 1e-9 * max(1.0, radius):
            keep.append(p)
    return np.array(keep)


def _points(points) -> np.ndarray:
    """Waypoints as an (n, 3) array: at least two, finite, no point repeating the one before it."""
    key = "reference.points"
    if isinstance(points, (str, bytes)) or not hasattr(points, "__len__") or len(points) < 2:
        raise ConfigError(key, "expected a list of at least 2 points [x, y, z]")
    out: list[tuple[float, ...]] = []
    for i, p in enumerate(points):
        try:
            xyz = vector(p, 3, f"{key}[{i}]")
        except ConfigError:
            raise ConfigError(f"{key}[{i}]", f"expected [x, y, z] of finite numbers, got {p!r}") from None
        if out and xyz == out[-1]:
            raise ConfigError(f"{key}[{i}]", "repeats the previous point")
        out.append(xyz)
    return np.array(out)
