"""Reference attitudes as rotations: R_d(t), omega_d and omega_d' in the reference's body axes, exact.

A frame builds R_d = [x_d y_d z_d] (its body axes as NED columns) from the path's exact jet
``(p, p', p'', p''')`` (:meth:`auvtrack.references.base.Path.jet`), or from Euler angles and their
exact rates, and carries the first and second time derivatives through every step in closed
form (product and quotient rules: no finite differences). Then

    omega_d = vee(R_d^T R_d'),    omega_d' = vee(R_d^T R_d'' - S(omega_d)^2)

(``R_d' = R_d S(omega_d)`` gives ``R_d'' = R_d (S(omega_d)^2 + S(omega_d'))``). These have no
singularity where the frame itself is smooth: :class:`TangentFrame` with a lateral axis passes the
vertical of a loop, where every Euler description of the same frame jumps.

The conventions are those of :mod:`auvtrack.references.attitudes`: where the Euler rules are
defined, ``TangentFrame()`` equals ``J1`` of :class:`~auvtrack.references.attitudes.Tangent`'s angles,
``LookAtFrame(pa)`` that of :class:`~auvtrack.references.attitudes.LookAt`'s, and their omega_d are
``J2^-1`` of the Euler rates. Every call takes a float t or an array of shape (n,) and returns
arrays of shape (3, 3) and (3,), or (n, 3, 3) and (n, 3).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.quaternion import from_matrix_array
from auvtrack.errors import ConfigError
from auvtrack.kinematics.rotations import j1
from auvtrack.references.attitudes import LookAt, Tangent
from auvtrack.references.base import Attitude, Path
from auvtrack.rules import vector

__all__ = ["Frame", "TangentFrame", "LookAtFrame", "EulerFrame", "frame_of", "vee", "angular_velocity"]

Jet = tuple[NDArray, NDArray, NDArray]  # a quantity and its first two time derivatives
_EZ = np.array([0.0, 0.0, 1.0])


def _vec(v) -> NDArray:
    """A 3-tuple of floats or arrays (n,) as an array (..., 3)."""
    return np.stack(np.broadcast_arrays(*(np.asarray(c, dtype=float) for c in v)), axis=-1)


_NEXT, _LAST = [1, 2, 0], [2, 0, 1]


def _d(x: NDArray, y: NDArray) -> NDArray:
    return (x * y).sum(axis=-1)


def _c(x: NDArray, y: NDArray) -> NDArray:
    """``x x y`` on the last axis (np.cross is ten times slower on one vector)."""
    return x[..., _NEXT] * y[..., _LAST] - x[..., _LAST] * y[..., _NEXT]


def _dot(a: Jet, b: Jet) -> Jet:
    d = _d
    return d(a[0], b[0]), d(a[1], b[0]) + d(a[0], b[1]), d(a[2], b[0]) + 2.0 * d(a[1], b[1]) + d(a[0], b[2])


def _cross(a: Jet, b: Jet) -> Jet:
    c = _c
    return c(a[0], b[0]), c(a[1], b[0]) + c(a[0], b[1]), c(a[2], b[0]) + 2.0 * c(a[1], b[1]) + c(a[0], b[2])


def _scale(s: Jet, a: Jet) -> Jet:
    """The product of a scalar jet and a vector jet."""
    s0, s1, s2 = (x[..., None] for x in s)
    return s0 * a[0], s1 * a[0] + s0 * a[1], s2 * a[0] + 2.0 * s1 * a[1] + s0 * a[2]


def _norm(a: Jet) -> Jet:
    """``|a|``: ``n' = a.a'/n``, ``n'' = (a'.a' + a.a'' - n'^2) / n``."""
    _, d1, d2 = _dot(a, a)  # (a.a)' = 2 a.a', (a.a)'' = 2 (a'.a' + a.a'')
    n = np.sqrt(_d(a[0], a[0]))
    n1 = 0.5 * d1 / n
    return n, n1, (0.5 * d2 - n1 * n1) / n


def _unit(a: Jet) -> Jet:
    """``a / |a|``: ``u' = (a' - u n') / n``, ``u'' = (a'' - 2 u' n' - u n'') / n``."""
    n, n1, n2 = (x[..., None] for x in _norm(a))
    u = a[0] / n
    u1 = (a[1] - u * n1) / n
    return u, u1, (a[2] - 2.0 * u1 * n1 - u * n2) / n


def _constant(v: NDArray, like: NDArray) -> Jet:
    c = np.broadcast_to(v, like.shape).copy()
    return c, np.zeros_like(c), np.zeros_like(c)


def _columns(x: Jet, y: Jet, z: Jet) -> Jet:
    return tuple(np.stack((x[i], y[i], z[i]), axis=-1) for i in range(3))  # type: ignore[return-value]


def vee(m: NDArray) -> NDArray:
    """The vector of the skew-symmetric part of m, shape (..., 3): ``vee(S(w)) = w``."""
    return 0.5 * np.stack((m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]),
                          axis=-1)


def angular_velocity(r: NDArray, dr: NDArray, ddr: NDArray) -> tuple[NDArray, NDArray]:
    """``omega = vee(R^T R')`` and ``omega' = vee(R^T R'' - S(omega)^2)``, body axes, rad/s and rad/s^2.

    Parameters
    ----------
    r, dr, ddr : ndarray, shape (..., 3, 3)
        A rotation (body to NED) and its first two time derivatives.
    """
    rt = np.swapaxes(r, -1, -2)
    w = vee(rt @ dr)
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    # S(w)^2 = w w^T - |w|^2 I
    s2 = w[..., :, None] * w[..., None, :] - (x * x + y * y + z * z)[..., None, None] * np.eye(3)
    return w, vee(rt @ ddr - s2)


class Frame(ABC):
    """A reference attitude as a rotation R_d(t) with its exact angular velocity and acceleration."""

    @abstractmethod
    def matrix_jet(self, t, path_jet: Sequence) -> Jet:
        """``(R_d, R_d', R_d'')``, shape (..., 3, 3) each, from the path's jet ``(p, p', p'', p''')``."""

    def __call__(self, t, path_jet: Sequence) -> tuple[NDArray, NDArray, NDArray]:
        """``(R_d, omega_d, omega_d')``: shapes (..., 3, 3), (..., 3), (..., 3); body to NED, rad/s, rad/s^2.

        omega_d and its rate in the reference's own body axes.
        """
        r, dr, ddr = self.matrix_jet(t, path_jet)
        w, dw = angular_velocity(r, dr, ddr)
        return r, w, dw

    def quaternion(self, t, path_jet: Sequence) -> NDArray:
        """q_d of R_d, shape (..., 4), with q0 >= 0 (so its sign may flip along t: irrelevant to the error)."""
        return from_matrix_array(self.matrix_jet(t, path_jet)[0])

    def along(self, path: Path) -> Callable[[float], tuple[NDArray, NDArray, NDArray]]:
        """``t -> (R_d, omega_d, omega_d')`` along ``path`` (which must give its third derivative)."""
        return lambda t: self(t, path.jet(t, 3))


@dataclass(frozen=True)
class TangentFrame(Frame):
    """Body x along the path's tangent; body y horizontal (no roll) or towards a lateral axis.

    ``x_d = p' / |p'|``. With ``lateral=None`` (the Euler rule's convention) ``y_d = e_z x x_d`` normalised,
    horizontal to starboard, and ``z_d = x_d x y_d``: the frame of
    :class:`~auvtrack.references.attitudes.Tangent` (phi = 0), undefined where the tangent is vertical.

    With a ``lateral`` axis a (NED), ``y_d`` is a's part normal to the tangent, normalised: smooth
    wherever the tangent is not along a. For a loop in the x-z plane, ``lateral=(0, 1, 0)`` gives
    ``y_d = e_y`` throughout: pitch passes +-90 deg smoothly and the vehicle is inverted over the
    top, as a real loop is flown; the Euler rule flips by 180 deg of roll at each vertical instead
    (its angles jump: psi by pi, theta folds back). The two agree wherever a's normal part points
    to starboard (along ``e_z x x_d``): on that loop, from the bottom up to the first vertical.
    """

    lateral: tuple[float, float, float] | None = None

    def __post_init__(self):
        if self.lateral is not None:
            a = vector(self.lateral, 3, "reference.lateral")
            if not np.linalg.norm(a) > 0.0:
                raise ConfigError("reference.lateral", f"must not be zero, got {list(a)}")
            object.__setattr__(self, "lateral", a)

    def matrix_jet(self, t, path_jet):
        _, dp, ddp, dddp = path_jet
        x = _unit((_vec(dp), _vec(ddp), _vec(dddp)))
        if self.lateral is None:
            y = _unit(_cross(_constant(_EZ, x[0]), x))
        else:
            a = _constant(np.asarray(self.lateral, dtype=float), x[0])
            along = _dot(a, x)
            y = _unit(tuple(ai - si for ai, si in zip(a, _scale(along, x))))  # type: ignore[arg-type]
        return _columns(x, y, _cross(x, y))


@dataclass(frozen=True)
class LookAtFrame(Frame):
    """The lecture's look-at as a rotation: x along the horizontal tangent, -z towards the point pa.

    ``x_d`` is the horizontal tangent (vx, vy, 0) normalised and ``y_h = e_z x x_d`` the starboard
    horizontal; with ``rho`` the horizontal distance from pa and ``zeta = z - pa_z``,
    ``(cos phi, sin phi) = (zeta, rho) / sqrt(rho^2 + zeta^2)``, ``y_d = cos phi y_h + sin phi e_z``
    and ``z_d = -sin phi y_h + cos phi e_z``: ``R_d = Rz(psi) Rx(phi)``, the frame of
    :class:`~auvtrack.references.attitudes.LookAt` (theta = 0). The body -z axis points at pa when
    pa is abeam to starboard (the spiral); otherwise it is the direction to pa turned about the
    vertical into the beam plane, as the lecture's formula has it. Undefined over pa (rho = 0) and
    for a vertical tangent.
    """

    point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "point", vector(self.point, 3, "reference.look_at"))

    def matrix_jet(self, t, path_jet):
        p, dp, ddp, dddp = path_jet
        flat = np.array([1.0, 1.0, 0.0])
        x = _unit((_vec(dp) * flat, _vec(ddp) * flat, _vec(dddp) * flat))
        ez = _constant(_EZ, x[0])
        yh = _cross(ez, x)
        r = ((_vec(p) - np.asarray(self.point)) * flat, _vec(dp) * flat, _vec(ddp) * flat)
        rho = _norm(r)
        zeta = tuple(np.asarray(_vec(v)[..., 2]) for v in (p, dp, ddp))
        zeta = (zeta[0] - self.point[2], zeta[1], zeta[2])
        zero = tuple(np.zeros_like(c) for c in rho)
        cs = _unit(tuple(np.stack((a, b, c), axis=-1) for a, b, c in zip(zeta, rho, zero)))  # type: ignore[arg-type]
        c, s = tuple(v[..., 0] for v in cs), tuple(v[..., 1] for v in cs)
        y = tuple(u + w for u, w in zip(_scale(c, yh), _scale(s, ez)))
        z = tuple(w - u for u, w in zip(_scale(s, yh), _scale(c, ez)))
        return _columns(x, y, z)  # type: ignore[arg-type]


def _axis_jet(axis: int, a: NDArray, da: NDArray, dda: NDArray) -> Jet:
    """An elementary rotation about body axis ``axis`` by a(t), with its derivatives.

    ``R' = R S(e) a'``, ``R'' = R (S(e)^2 a'^2 + S(e) a'')``.
    """
    angles = np.zeros(np.shape(a) + (3,))
    angles[..., axis] = a
    r = j1(angles)
    s = np.zeros((3, 3))
    i, k = (axis + 1) % 3, (axis + 2) % 3
    s[k, i], s[i, k] = 1.0, -1.0  # S(e_axis)
    da, dda = np.asarray(da, dtype=float)[..., None, None], np.asarray(dda, dtype=float)[..., None, None]
    return r, r @ s * da, r @ (s @ s) * da * da + r @ s * dda


def _product_jet(a: Jet, b: Jet) -> Jet:
    return a[0] @ b[0], a[1] @ b[0] + a[0] @ b[1], a[2] @ b[0] + 2.0 * a[1] @ b[1] + a[0] @ b[2]


@dataclass(frozen=True)
class EulerFrame(Frame):
    """An attitude given by zyx Euler angles (any :class:`~auvtrack.references.base.Attitude`: an
    expression, fixed angles), as the rotation ``R_d = J1 = Rz(psi) Ry(theta) Rx(phi)``.

    R_d' and R_d'' by the product rule on the three elementary rotations from the angles' exact jet
    (:meth:`~auvtrack.references.base.Attitude.jet`); omega_d equals ``J2^-1`` of the Euler rates.
    Smooth wherever the angles are, also at theta = +-90 deg (where J2 is singular but J1 is not).
    """

    attitude: Attitude

    def matrix_jet(self, t, path_jet):
        ang, rates, acc = self.attitude.jet(t, path_jet)
        rx, ry, rz = (_axis_jet(i, *np.broadcast_arrays(ang[i], rates[i], acc[i])) for i in range(3))
        return _product_jet(rz, _product_jet(ry, rx))


def frame_of(attitude: Attitude) -> Frame:
    """The rotation frame of an Euler attitude rule: its own vector construction where there is one.

    :class:`~auvtrack.references.attitudes.LookAt` -> :class:`LookAtFrame` (same point),
    :class:`~auvtrack.references.attitudes.Tangent` -> ``TangentFrame(lateral)`` (its ``lateral`` axis, None by
    default), any other -> :class:`EulerFrame`.
    """
    if isinstance(attitude, LookAt):
        return LookAtFrame(attitude.point)
    if isinstance(attitude, Tangent):
        return TangentFrame(attitude.lateral)
    return EulerFrame(attitude)
