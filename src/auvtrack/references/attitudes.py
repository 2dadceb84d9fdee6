"""Attitude rules of a reference (zyx Euler angles, rad), exact derivatives: look-at, tangent, fixed, expression."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.references.base import Attitude, _xp
from auvtrack.references.catalog import ATTITUDES, Key, register
from auvtrack.references.paths import _Compiled
from auvtrack.rules import vector

__all__ = ["LookAt", "Tangent", "Fixed", "ExpressionAttitude", "look_at_rate", "tangent_rate", "heading_rate"]


# The rates as plain arithmetic (floats or arrays alike; the sweep kernels compile them unchanged). The
# angles themselves are one atan2 each, taken by the caller with its own (math, NumPy, or compiled).
def look_at_rate(rx, ry, dz, rho, vx, vy, vz):
    """The look-at roll's rate dphi (rad/s), ``phi = atan2(rho, dz)`` (errata, bug 3).

    ``(rx, ry, dz)``: the path point minus the look-at point (m); ``rho = sqrt(rx^2 + ry^2)``; ``(vx, vy,
    vz)`` the path's velocity (m/s). ``dphi = (dz drho - rho vz) / (rho^2 + dz^2)``.
    """
    drho = (rx * vx + ry * vy) / rho
    return (dz * drho - rho * vz) / (rho * rho + dz * dz)


def tangent_rate(vx, vy, vz, h, ax, ay, az):
    """The tangent pitch's rate dtheta (rad/s), ``theta = atan2(-vz, h)``, ``h = sqrt(vx^2 + vy^2)``.

    ``(vx, vy, vz)``, ``(ax, ay, az)``: the path's velocity (m/s) and acceleration (m/s^2).
    """
    dh = (vx * ax + vy * ay) / h
    return (-h * az + vz * dh) / (vx * vx + vy * vy + vz * vz)


def heading_rate(vx, vy, ax, ay):
    """The rate (rad/s) of the heading ``atan2(vy, vx)`` of the horizontal tangent."""
    return (vx * ay - vy * ax) / (vx * vx + vy * vy)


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
        phi = m.atan2(rho, dz) if m is math else np.arctan2(rho, dz)
        dphi = look_at_rate(rx, ry, dz, rho, dp[0], dp[1], dp[2])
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
    return psi, heading_rate(vx, vy, ddp[0], ddp[1])


def _heading_acceleration(dp, ddp, dddp):
    """Second derivative of the heading atan2(dy, dx): d/dt of (vx ay - vy ax) / (vx^2 + vy^2)."""
    vx, vy = dp[0], dp[1]
    num, den = vx * ddp[1] - vy * ddp[0], vx * vx + vy * vy
    dnum, dden = vx * dddp[1] - vy * dddp[0], 2.0 * (vx * ddp[0] + vy * ddp[1])
    return (dnum * den - num * dden) / (den * den)


@register(ATTITUDES, "tangent", Key("lateral", "raw"))
@dataclass(frozen=True)
class Tangent(Attitude):
    """Looking straight ahead (Exercise 2): body x axis along the path tangent.

    ``psi = atan2(dy, dx)``, ``theta = atan2(-dz, sqrt(dx^2 + dy^2))`` (NED: a
    descending path pitches the nose down), ``phi = 0``. The rates use the
    path's exact second derivative.

    ``lateral`` (NED, optional; ``reference.lateral``): the axis body y is turned towards, normal to the
    tangent, for a quaternion run (``simulation.attitude = "quaternion"``: the rotation
    :class:`auvtrack.attitude.references.TangentFrame` with that axis, smooth through a vertical tangent, as a
    loop is flown). The Euler angles above (phi = 0) are the same rotation wherever the axis's normal part
    points to starboard, which a scenario checks at t = 0; an Euler run stops at gimbal lock where the
    tangent turns vertical.
    """

    lateral: tuple[float, float, float] | None = None

    def __post_init__(self):
        if self.lateral is not None:
            a = vector(self.lateral, 3, "reference.lateral")
            if not any(a):
                raise ConfigError("reference.lateral", f"must not be zero, got {list(a)}")
            object.__setattr__(self, "lateral", a)

    def __call__(self, t, p, dp, ddp):
        m = _xp(t)
        vx, vy, vz = dp
        h = m.sqrt(vx * vx + vy * vy)
        theta = m.atan2(-vz, h) if m is math else np.arctan2(-vz, h)
        dtheta = tangent_rate(vx, vy, vz, h, ddp[0], ddp[1], ddp[2])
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
