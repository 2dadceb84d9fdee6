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

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Path", "Attitude", "Reference", "cross_track", "Vec3"]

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


class Attitude(ABC):
    """A rule giving the reference Euler angles of E from time and the path."""

    @abstractmethod
    def __call__(self, t, p: Vec3, dp: Vec3, ddp: Vec3) -> tuple[Vec3, Vec3]:
        """Return ``(angles, rates)``: (phi, theta, psi) in rad and their time derivatives."""

    def jet(self, t, path_jet: Sequence[Vec3]) -> tuple[Vec3, Vec3, Vec3]:
        """``(angles, rates, accelerations)`` (rad, rad/s, rad/s^2) from the path's jet up to order 3."""
        raise NotImplementedError(f"{type(self).__name__} gives no second derivative")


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
