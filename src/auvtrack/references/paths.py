"""Reference trajectories eta_Ed(t) of the control point E, with exact derivatives.

A reference is a *path* (the position of E, inertial NED axes, m) and an
*attitude* rule (Euler angles, rad). Each returns its values and exact time
derivatives; the path also its second derivative, which the "tangent" attitude
needs for its feedforward (Exercise 2).

``jet(t, order)`` gives more: :meth:`Reference.jet` the pose and its first
and second derivatives (the dynamic law needs V_adr_dot, hence d^2 eta_d/dt^2),
for which :meth:`Path.jet` gives up to the third derivative of the path (the
attitude rules differentiate the path's tangent once more). All exact: closed
forms, the spline's own derivatives, or SymPy's for expressions.

Every call accepts a float ``t`` (returns floats: the fast path used inside the
integrator) or an array ``t`` of shape (n,) (returns arrays of shape (n,)).
"""

from __future__ import annotations

import bisect
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.references.catalog import ATTITUDES, PATHS, Key, register
from auvtrack.rules import number, vector

__all__ = [
    "Path",
    "Spiral",
    "Attitude",
    "LookAt",
    "Tangent",
    "Reference",
    "LectureProgramSpiral",
    "ExpressionPath",
    "Waypoints",
    "Fixed",
    "ExpressionAttitude",
    "helix",
    "circle",
    "lemniscate",
    "line",
    "cross_track",
    "rounded_corners",
]

Vec3 = tuple  # three floats, or three arrays of shape (n,)


def _xp(t):
    """The math namespace fitting ``t``: :mod:`math` for scalars, NumPy for arrays."""
    return math if isinstance(t, (float, int)) else np


class Path(ABC):
    """Position of E over time, inertial NED axes."""

    @abstractmethod
    def __call__(self, t) -> tuple[Vec3, Vec3, Vec3]:
        """Return ``(p, dp, ddp)``: position (m), velocity (m/s), acceleration (m/s^2)."""

    def jet(self, t, order: int = 3) -> tuple[Vec3, ...]:
        """``(p, dp, ..., d^order p / dt^order)``, exact; ``order`` up to 3 (jerk, m/s^3).

        A subclass gives order 3 by overriding :meth:`_jerk`.
        """
        p, dp, ddp = self(t)
        if order <= 2:
            return (p, dp, ddp)[: order + 1]
        return p, dp, ddp, self._jerk(t)

    def _jerk(self, t) -> Vec3:
        raise NotImplementedError(f"{type(self).__name__} gives no third derivative")


def cross_track(path: Path, t: np.ndarray, error: np.ndarray) -> np.ndarray:
    """The part of a position error across the path: ``|e - (e . T) T|`` with T the unit tangent at each time.

    Parameters
    ----------
    path : Path
    t : ndarray, shape (n,)
        Times, s.
    error : ndarray, shape (n, 3)
        Position errors (``eta_d - p_E``), inertial, m.

    Returns
    -------
    ndarray, shape (n,)
        m: the error with its part along the reference's direction of travel removed.
    """
    _, dp, _ = path(np.asarray(t, dtype=float))
    tangent = np.stack(np.broadcast_arrays(*dp), axis=1)
    tangent = tangent / np.linalg.norm(tangent, axis=1)[:, None]
    e = np.asarray(error, dtype=float)
    return np.linalg.norm(e - (e * tangent).sum(axis=1)[:, None] * tangent, axis=1)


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
        s, co = m.sin(w * t), m.cos(w * t)
        zero = 0.0 * t
        p = (cx + r * s, cy - r * co, cz + c * t)
        dp = (r * w * co, r * w * s, c + zero)
        ddp = (-r * w * w * s, r * w * w * co, zero)
        return p, dp, ddp

    def _jerk(self, t):
        m = _xp(t)
        r, w = self.radius, self.omega
        return (-r * w**3 * m.cos(w * t), -r * w**3 * m.sin(w * t), 0.0 * t)


class Attitude(ABC):
    """A rule giving the reference Euler angles of E from time and the path."""

    @abstractmethod
    def __call__(self, t, p: Vec3, dp: Vec3, ddp: Vec3) -> tuple[Vec3, Vec3]:
        """Return ``(angles, rates)``: (phi, theta, psi) in rad and their time derivatives."""

    def jet(self, t, path_jet: Sequence[Vec3]) -> tuple[Vec3, Vec3, Vec3]:
        """``(angles, rates, accelerations)`` (rad, rad/s, rad/s^2) from the path's jet up to order 3."""
        raise NotImplementedError(f"{type(self).__name__} gives no second derivative")


@register(ATTITUDES, "look-at", Key("look_at", "vector", "point"))
@dataclass(frozen=True)
class LookAt(Attitude):
    """The lecture's attitude "looking at the point pa" (page 11).

    ``phi = atan2(rho, z - pa_z)`` with ``rho`` the horizontal distance from
    ``pa``; ``theta = 0``; ``psi`` the heading of the horizontal path tangent
    (``w t`` on the spiral). For a point abeam, as on the spiral, this turns
    the top of the vehicle (body -z axis) towards ``pa``.

    The rate of phi is the exact derivative (errata, bug 3):
    ``dphi = (zeta drho - rho dz) / (rho^2 + zeta^2)``, with ``zeta = z - pa_z``
    and ``drho``, ``dz`` the rates of ``rho`` and ``z``.
    Undefined where the path passes over ``pa`` (rho = 0) or moves vertically.
    """

    point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "point", vector(self.point, 3, "reference.look_at"))

    def __call__(self, t, p, dp, ddp):
        m = _xp(t)
        ax, ay, az = self.point
        rx, ry, dz = p[0] - ax, p[1] - ay, p[2] - az
        rho = m.sqrt(rx * rx + ry * ry)
        drho = (rx * dp[0] + ry * dp[1]) / rho
        phi = m.atan2(rho, dz) if m is math else np.arctan2(rho, dz)
        dphi = (dz * drho - rho * dp[2]) / (rho * rho + dz * dz)
        psi, dpsi = _heading(m, dp, ddp)
        zero = 0.0 * phi
        return (phi, zero, psi), (dphi, zero, dpsi)

    def jet(self, t, path_jet):
        p, dp, ddp, dddp = path_jet
        (phi, zero, psi), (dphi, _, dpsi) = self(t, p, dp, ddp)
        m = _xp(t)
        ax, ay, az = self.point
        rx, ry, dz = p[0] - ax, p[1] - ay, p[2] - az
        rho = m.sqrt(rx * rx + ry * ry)
        drho = (rx * dp[0] + ry * dp[1]) / rho
        ddrho = (dp[0] * dp[0] + dp[1] * dp[1] + rx * ddp[0] + ry * ddp[1] - drho * drho) / rho
        # dphi = N / D with N = dz drho - rho dz', D = rho^2 + dz^2.
        num, den = dz * drho - rho * dp[2], rho * rho + dz * dz
        dnum, dden = dz * ddrho - rho * ddp[2], 2.0 * (rho * drho + dz * dp[2])
        ddphi = (dnum * den - num * dden) / (den * den)
        return (phi, zero, psi), (dphi, zero, dpsi), (ddphi, zero, _heading_acceleration(dp, ddp, dddp))


def _heading(m, dp, ddp):
    """Heading of the horizontal tangent and its exact rate."""
    vx, vy = dp[0], dp[1]
    psi = m.atan2(vy, vx) if m is math else np.arctan2(vy, vx)
    dpsi = (vx * ddp[1] - vy * ddp[0]) / (vx * vx + vy * vy)
    return psi, dpsi


def _heading_acceleration(dp, ddp, dddp):
    """Second derivative of the heading atan2(dy, dx): d/dt of (vx ay - vy ax) / (vx^2 + vy^2)."""
    vx, vy = dp[0], dp[1]
    num, den = vx * ddp[1] - vy * ddp[0], vx * vx + vy * vy
    dnum, dden = vx * dddp[1] - vy * dddp[0], 2.0 * (vx * ddp[0] + vy * ddp[1])
    return (dnum * den - num * dden) / (den * den)


@register(ATTITUDES, "tangent")
@dataclass(frozen=True)
class Tangent(Attitude):
    """Looking straight ahead (Exercise 2): body x axis along the path tangent.

    ``psi = atan2(dy, dx)``, ``theta = atan2(-dz, sqrt(dx^2 + dy^2))`` (NED: a
    descending path pitches the nose down), ``phi = 0``. The rates use the
    path's exact second derivative.
    """

    def __call__(self, t, p, dp, ddp):
        m = _xp(t)
        vx, vy, vz = dp
        h2 = vx * vx + vy * vy
        h = m.sqrt(h2)
        dh = (vx * ddp[0] + vy * ddp[1]) / h
        theta = m.atan2(-vz, h) if m is math else np.arctan2(-vz, h)
        dtheta = (-h * ddp[2] + vz * dh) / (h2 + vz * vz)
        psi, dpsi = _heading(m, dp, ddp)
        zero = 0.0 * psi
        return (zero, theta, psi), (zero, dtheta, dpsi)

    def jet(self, t, path_jet):
        p, dp, ddp, dddp = path_jet
        (zero, theta, psi), (_, dtheta, dpsi) = self(t, p, dp, ddp)
        m = _xp(t)
        vx, vy, vz = dp
        h2 = vx * vx + vy * vy
        h = m.sqrt(h2)
        dh = (vx * ddp[0] + vy * ddp[1]) / h
        ddh = (ddp[0] * ddp[0] + ddp[1] * ddp[1] + vx * dddp[0] + vy * dddp[1] - dh * dh) / h
        # dtheta = N / D with N = -h vz' + vz h', D = h^2 + vz^2.
        num, den = -h * ddp[2] + vz * dh, h2 + vz * vz
        dnum, dden = -h * dddp[2] + vz * ddh, 2.0 * (h * dh + vz * ddp[2])
        ddtheta = (dnum * den - num * dden) / (den * den)
        return (zero, theta, psi), (zero, dtheta, dpsi), (zero, ddtheta, _heading_acceleration(dp, ddp, dddp))


@dataclass(frozen=True)
class Reference:
    """A reference pose of E: a path and an attitude rule.

    Calling it returns ``(eta_d, deta_d)``, two 6-tuples ordered
    (x, y, z, phi, theta, psi), exact values and exact first derivatives.
    """

    path: Path
    attitude: Attitude

    def __call__(self, t):
        p, dp, ddp = self.path(t)
        ang, dang = self.attitude(t, p, dp, ddp)
        return p + ang, dp + dang

    def jet(self, t) -> tuple[tuple, tuple, tuple]:
        """``(eta_d, deta_d, ddeta_d)``: the pose of E and its first and second time derivatives, exact.

        Six-tuples ordered (x, y, z, phi, theta, psi); m, m/s, m/s^2 and rad,
        rad/s, rad/s^2. The second derivative is the feedforward of a dynamic
        law (V_adr_dot).
        """
        pj = self.path.jet(t, 3)
        ang, dang, ddang = self.attitude.jet(t, pj)
        return pj[0] + ang, pj[1] + dang, pj[2] + ddang

    def sample(self, t: Sequence[float] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Vectorised evaluation.

        Parameters
        ----------
        t : array_like, shape (n,)
            Times, s.

        Returns
        -------
        eta_d, deta_d : ndarray, shape (n, 6)
        """
        t = np.asarray(t, dtype=float)
        eta, deta = self(t)
        bc = lambda cols: np.stack(np.broadcast_arrays(t, *cols)[1:], axis=-1)  # noqa: E731
        return bc(eta), bc(deta)


@dataclass(frozen=True)
class LectureProgramSpiral(Reference):
    """The lecture program's ``ref_traj`` exactly as printed (page 25), bugs included.

    Values are those of the spiral looking at ``pa`` with ``psi = wmin t``; the
    derivatives are the printed ones, which are wrong (errata, bugs 2 and 3):
    ``dxr = r cos(w t)`` and ``dyr = r sin(w t)`` miss the factor w, and
    ``dphir = 1 / (1 + phir^2)`` is not the derivative of phir. Only the
    ``lecture-program`` scenario uses it, to compare with MATLAB.
    """

    path: Spiral = Spiral()
    attitude: LookAt = LookAt()

    def __call__(self, t):
        m = _xp(t)
        sp = self.path
        w, r, (cx, cy, cz) = sp.omega, sp.radius, sp.center
        s, c = m.sin(w * t), m.cos(w * t)
        x, y, z = cx + r * s, cy - r * c, cz + sp.climb_rate * t
        ax, ay, az = self.attitude.point
        rho = m.sqrt((x - ax) ** 2 + (y - ay) ** 2)
        phi = m.atan2(rho, z - az) if m is math else np.arctan2(rho, z - az)
        zero = 0.0 * t
        eta = (x, y, z, phi, zero, w * t)
        deta = (r * c, r * s, sp.climb_rate + zero, 1.0 / (1.0 + phi * phi), zero, w + zero)
        return eta, deta

    def jet(self, t):
        """Values, the printed first derivatives and the exact derivatives of those (what a law would use)."""
        eta, deta = self(t)
        m = _xp(t)
        sp = self.path
        w, r = sp.omega, sp.radius
        phi = eta[3]
        dphi_true = Reference(sp, self.attitude)(t)[1][3]
        zero = 0.0 * t
        dd = (-r * w * m.sin(w * t), r * w * m.cos(w * t), zero, -2.0 * phi * dphi_true / (1.0 + phi * phi) ** 2,
              zero, zero)
        return eta, deta, dd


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
        # The pieces' coefficients as floats, for the scalar jet the integrator calls (no NumPy per call).
        self._knots = self.knots.tolist()
        self._coef = np.transpose(self.spline.c, (1, 2, 0)).tolist()  # [piece][axis][power 3..0]
        self._end = (tuple(self._p_end.tolist()), tuple(self._v_end.tolist()))

    def jet(self, t, order: int = 3) -> tuple[Vec3, ...]:
        """As :meth:`Path.jet`; a float ``t`` is evaluated on floats (Horner on the piece), arrays by SciPy."""
        if not isinstance(t, float):
            return super().jet(t, order)  # arrays: __call__ and _jerk
        if t > self.t_end:
            (p_end, v_end), s = self._end, t - self.t_end
            zero = (0.0, 0.0, 0.0)
            return (tuple(p + s * v for p, v in zip(p_end, v_end)), v_end, zero, zero)[: order + 1]
        i = min(max(bisect.bisect_right(self._knots, t) - 1, 0), len(self._coef) - 1)
        h = t - self._knots[i]
        out: list[list[float]] = [[], [], [], []]
        for c3, c2, c1, c0 in self._coef[i]:
            out[0].append(((c3 * h + c2) * h + c1) * h + c0)
            out[1].append((3.0 * c3 * h + 2.0 * c2) * h + c1)
            out[2].append(6.0 * c3 * h + 2.0 * c2)
            out[3].append(6.0 * c3)
        return tuple(tuple(v) for v in out[: order + 1])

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
        Key ``reference.turn_radius`` when two arcs would overlap on a leg (R too large for it).
    """
    legs = np.diff(points, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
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
    spacing = radius * max_angle  # as the points of the arcs: the spline then rings little where a turn starts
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


@register(ATTITUDES, "fixed", Key("fixed", "vector", "angles"))
@dataclass(frozen=True)
class Fixed(Attitude):
    """Constant Euler angles (phi, theta, psi), rad."""

    angles: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "angles", vector(self.angles, 3, "reference.fixed"))

    def __call__(self, t, p, dp, ddp):
        zero = 0.0 * t
        return tuple(a + zero for a in self.angles), (zero, zero, zero)

    def jet(self, t, path_jet):
        angles, rates = self(t, None, None, None)
        return angles, rates, rates


@register(ATTITUDES, "expression", *(Key(k, "expression") for k in ("phi", "theta", "psi")), wants_keys=True)
class ExpressionAttitude(Attitude):
    """Euler angles given by three expressions of t, rates exact."""

    def __init__(self, phi, theta, psi, keys=("reference.phi", "reference.theta", "reference.psi")):
        self.exprs = (phi, theta, psi)
        self.keys = tuple(keys)
        self._compiled = _Compiled(self.exprs, self.keys, 1)

    def __call__(self, t, p, dp, ddp):
        v = self._compiled.get(1)(t)
        return v[0:3], v[3:6]

    def jet(self, t, path_jet):
        v = self._compiled.get(2)(t)
        return v[0:3], v[3:6], v[6:9]

    def check(self, times) -> None:
        self._compiled.get(1).check_finite(times, self.keys)
