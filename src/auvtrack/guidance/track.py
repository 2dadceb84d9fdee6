"""Waypoint paths: leg geometry, along/cross/vertical track errors, waypoint switching.

Frames and units: positions are NED (x north, y east, z down), metres; angles
are radians. A path of ``n`` waypoints has legs ``0 .. n-2`` (leg ``k`` runs
from waypoint ``k`` to waypoint ``k+1``) and one more, the **hold leg**
``n-1``: after the last waypoint the vehicle holds the last leg's bearing at
the last waypoint's depth (the leg starts at the last waypoint, has the last
leg's horizontal path angle and a vertical path angle of zero, and no end).

Track errors of a leg (Fossen 2021, *Handbook of Marine Craft Hydrodynamics
and Motion Control*, 2nd ed., Ch. 12; Fossen & Aguiar (2024), Automatica
163, 111556, eq. for the path-tangential frame)::

    (x_e, y_e, z_e) = Ry(pi_v)^T Rz(pi_h)^T (p - p_k)
    pi_h = atan2(y_{k+1} - y_k, x_{k+1} - x_k)
    pi_v = atan2(-(z_{k+1} - z_k), |p_{k+1} - p_k|_h)      (> 0 when the leg climbs)

Switching rules (both move only forward):

- ``"circle"`` (3-D circle of acceptance, as MSS's ``ALOS3D.m``): the leg ends
  when ``|p_{k+1} - p| < R``;
- ``"along-track"`` (2-D, as MSS's ``LOSchi.m``, ``ILOSpsi.m``, ``ALOSpsi.m``):
  the leg ends when the horizontal along-track distance left is below ``R``:
  ``|p_{k+1} - p_k|_h - x_e^h < R`` with ``x_e^h`` the horizontal along-track
  error (independent of depth, so a 2-D law whose depth is held elsewhere
  still switches).

The functions :func:`path_angles`, :func:`leg_errors` and :func:`advance_leg`
use only ``math`` and scalar/array indexing, so that they can be compiled by
Numba unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from auvtrack.errors import ConfigError
from auvtrack.guidance._checks import number
from auvtrack.rules import SWITCH_RADIUS, check_magnitudes, within

__all__ = ["SWITCHING_RULES", "Waypoints", "path_angles", "leg_errors", "leg_errors_array", "advance_leg"]

SWITCHING_RULES = ("circle", "along-track")


def path_angles(xk: float, yk: float, zk: float, xn: float, yn: float, zn: float) -> tuple[float, float]:
    """Horizontal and vertical path angles of the straight leg from ``p_k`` to ``p_{k+1}``.

    Parameters
    ----------
    xk, yk, zk : float
        Start waypoint ``p_k``, NED, m.
    xn, yn, zn : float
        End waypoint ``p_{k+1}``, NED, m.

    Returns
    -------
    pi_h : float
        Azimuth of the leg from north, rad, in (-pi, pi].
    pi_v : float
        Elevation of the leg, rad, in [-pi/2, pi/2]; positive when the leg climbs (z decreases).
    """
    dx = xn - xk
    dy = yn - yk
    dz = zn - zk
    pi_h = math.atan2(dy, dx)
    pi_v = math.atan2(-dz, math.sqrt(dx * dx + dy * dy))
    return pi_h, pi_v


def leg_errors(x: float, y: float, z: float, xk: float, yk: float, zk: float,
               pi_h: float, pi_v: float) -> tuple[float, float, float]:
    """Along-, cross- and vertical-track errors of a position on a straight leg.

    ``(x_e, y_e, z_e) = Ry(pi_v)^T Rz(pi_h)^T (p - p_k)`` written out in scalars
    (Fossen & Aguiar (2024), Automatica 163; MSS ``crosstrackWpt3D.m``).

    Parameters
    ----------
    x, y, z : float
        Position ``p``, NED, m.
    xk, yk, zk : float
        Start of the leg ``p_k``, NED, m.
    pi_h, pi_v : float
        Horizontal and vertical path angles, rad (:func:`path_angles`).

    Returns
    -------
    x_e, y_e, z_e : float
        Along-track (m, positive ahead of ``p_k``), cross-track (m, positive to
        starboard of the path) and vertical-track (m, positive below the path) errors.
    """
    dx = x - xk
    dy = y - yk
    dz = z - zk
    ch = math.cos(pi_h)
    sh = math.sin(pi_h)
    cv = math.cos(pi_v)
    sv = math.sin(pi_v)
    a = ch * dx + sh * dy  # Rz(pi_h)^T (p - p_k), first row
    y_e = -sh * dx + ch * dy  # second row
    x_e = cv * a - sv * dz  # Ry(pi_v)^T, first row
    z_e = sv * a + cv * dz  # third row
    return x_e, y_e, z_e


_leg_errors_vectorized = np.vectorize(leg_errors, otypes=[float, float, float])


def leg_errors_array(positions: NDArray, start: NDArray, pi_h: float | NDArray,
                     pi_v: float | NDArray) -> NDArray:
    """:func:`leg_errors` applied to many samples (the same statement, vectorised).

    Parameters
    ----------
    positions : array_like, shape (m, 3)
        Positions, NED, m.
    start : array_like, shape (3,) or (m, 3)
        Start of the leg of each sample, NED, m.
    pi_h, pi_v : float or array_like, shape (m,)
        Path angles of each sample's leg, rad.

    Returns
    -------
    ndarray, shape (m, 3)
        Columns ``x_e, y_e, z_e``, m.
    """
    p = np.asarray(positions, dtype=float).reshape(-1, 3)
    s = np.broadcast_to(np.asarray(start, dtype=float), p.shape)
    x_e, y_e, z_e = _leg_errors_vectorized(p[:, 0], p[:, 1], p[:, 2], s[:, 0], s[:, 1], s[:, 2], pi_h, pi_v)
    return np.column_stack([x_e, y_e, z_e])


def _leg_ended(points: NDArray, leg: int, x: float, y: float, z: float, radius: float, along_track: bool) -> bool:
    """Whether a position has finished leg ``leg`` (< n-1) under the switching rule."""
    xk, yk = points[leg, 0], points[leg, 1]
    xn, yn, zn = points[leg + 1, 0], points[leg + 1, 1], points[leg + 1, 2]
    if along_track:
        dx = xn - xk
        dy = yn - yk
        length_h = math.sqrt(dx * dx + dy * dy)
        x_e_h = ((x - xk) * dx + (y - yk) * dy) / length_h
        return length_h - x_e_h < radius
    ex = xn - x
    ey = yn - y
    ez = zn - z
    return math.sqrt(ex * ex + ey * ey + ez * ez) < radius


def advance_leg(points: NDArray, leg: int, x: float, y: float, z: float, radius: float, along_track: bool) -> int:
    """The active leg after the vehicle reached position ``p``: the same or a later one.

    The rule is applied again on each new leg from the same position, so the
    vehicle skips every leg whose end it is already within (a short leg inside
    the acceptance circle of its successor, or a point past several
    along-track ends). The result is then independent of how often the
    guidance samples: ``advance_leg(.., advance_leg(.., k, p), p) ==
    advance_leg(.., k, p)``. Legs never go backward; from the last real leg
    ``n-2`` the next is the hold leg ``n-1``, which never ends.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        Waypoints, NED, m.
    leg : int
        Active leg, ``0 <= leg <= n-1`` (``n-1`` is the hold leg).
    x, y, z : float
        Position, NED, m.
    radius : float
        Switch radius ``R``, m.
    along_track : bool
        True for the 2-D along-track rule, False for the 3-D circle of acceptance.

    Returns
    -------
    int
        The new active leg.
    """
    last = points.shape[0] - 1
    while leg < last and _leg_ended(points, leg, x, y, z, radius, along_track):
        leg += 1
    return leg


def _leg_lengths(points: NDArray) -> tuple[NDArray, NDArray]:
    d = np.diff(points, axis=0)
    return np.sqrt(np.sum(d * d, axis=1)), np.hypot(d[:, 0], d[:, 1])


@dataclass(frozen=True, eq=False)
class Waypoints:
    """A path of straight legs between waypoints, with its switch radius.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Waypoints ``(x, y, z)``, NED, m; ``n >= 2``, finite, no leg of zero
        length and none straight up or down (a leg needs a bearing, ``pi_h``).
    switch_radius : float
        Radius of the circle of acceptance (or the along-track distance left),
        m; ``> 0`` and at most the shortest leg (3-D length for ``"circle"``,
        horizontal length for ``"along-track"``), else the vehicle would switch
        again on arrival at a leg's start.
    switching : {"circle", "along-track"}
        Switching rule (module docstring).

    Raises
    ------
    auvtrack.errors.ConfigError
        With key ``guidance.waypoints``, ``guidance.switch_radius`` or ``guidance.switching``.
    """

    points: NDArray = field(repr=False)
    switch_radius: float = 5.0
    switching: str = "circle"

    def __post_init__(self) -> None:
        if self.switching not in SWITCHING_RULES:
            raise ConfigError("guidance.switching", f"must be one of {', '.join(SWITCHING_RULES)}, "
                                                    f"not {self.switching!r}")
        try:
            pts = np.array(self.points, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError("guidance.waypoints", "must be a list of [x, y, z] points in metres") from None
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ConfigError("guidance.waypoints", f"must be points [x, y, z] (shape (n, 3)), got shape {pts.shape}")
        if pts.shape[0] < 2:
            raise ConfigError("guidance.waypoints", f"needs at least 2 waypoints, got {pts.shape[0]}")
        if not np.all(np.isfinite(pts)):
            row = int(np.nonzero(~np.all(np.isfinite(pts), axis=1))[0][0])
            raise ConfigError("guidance.waypoints", f"waypoint {row} is not finite: {pts[row].tolist()}")
        check_magnitudes("guidance.waypoints", pts)  # the reader's rule: a waypoint at 1e300 m overflowed
        length, length_h = _leg_lengths(pts)
        for k in range(len(length)):
            if length[k] == 0.0:
                raise ConfigError("guidance.waypoints", f"waypoints {k} and {k + 1} coincide (a leg of zero length)")
            if length_h[k] == 0.0:
                raise ConfigError("guidance.waypoints", f"leg {k} (waypoints {k} to {k + 1}) is vertical: "
                                                        "it has no bearing to follow")
        r = within(number("guidance.switch_radius", self.switch_radius, "metres", positive=True),
                   "guidance.switch_radius", SWITCH_RADIUS)
        limit = length if self.switching == "circle" else length_h
        k = int(np.argmin(limit))
        if r > limit[k]:
            kind = "" if self.switching == "circle" else "horizontal "
            raise ConfigError("guidance.switch_radius", f"{r:g} m is larger than leg {k} ({kind}length "
                                                        f"{limit[k]:.6g} m): the vehicle would skip it")
        pts.setflags(write=False)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "switch_radius", r)

    @property
    def n_legs(self) -> int:
        """Number of real legs, ``n - 1`` (the hold leg is number ``n - 1``)."""
        return self.points.shape[0] - 1

    def leg(self, k: int) -> tuple[NDArray, float, float]:
        """Start point and path angles of leg ``k``.

        Parameters
        ----------
        k : int
            ``0 <= k <= n-1``; ``n-1`` is the hold leg.

        Returns
        -------
        start : ndarray, shape (3,)
            ``p_k``, NED, m.
        pi_h, pi_v : float
            Path angles, rad; the hold leg has the last leg's ``pi_h`` and ``pi_v = 0``.
        """
        n = self.points.shape[0]
        if not 0 <= k < n:
            raise IndexError(f"leg {k} out of range 0..{n - 1}")
        if k == n - 1:
            pi_h, _ = path_angles(*self.points[n - 2], *self.points[n - 1])
            return self.points[n - 1], pi_h, 0.0
        pi_h, pi_v = path_angles(*self.points[k], *self.points[k + 1])
        return self.points[k], pi_h, pi_v

    def errors(self, k: int, position: NDArray, *, horizontal: bool = False) -> tuple[float, float, float]:
        """Track errors ``(x_e, y_e, z_e)`` (m) of a position (NED, m, shape (3,)) on leg ``k``.

        ``horizontal=True`` takes ``pi_v = 0`` (the errors of the 2-D laws, ``z_e`` then
        being the depth below the leg's start).
        """
        start, pi_h, pi_v = self.leg(k)
        return leg_errors(float(position[0]), float(position[1]), float(position[2]),
                          float(start[0]), float(start[1]), float(start[2]), pi_h, 0.0 if horizontal else pi_v)

    def next_leg(self, k: int, position: NDArray) -> int:
        """The active leg after reaching ``position`` (NED, m) on leg ``k`` (:func:`advance_leg`)."""
        if not 0 <= k < self.points.shape[0]:
            raise IndexError(f"leg {k} out of range 0..{self.points.shape[0] - 1}")
        return advance_leg(self.points, int(k), float(position[0]), float(position[1]), float(position[2]),
                           self.switch_radius, self.switching == "along-track")
