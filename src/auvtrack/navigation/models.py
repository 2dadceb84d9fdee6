"""The sensors' equations, written once: the sensors measure the truth with them, the filter predicts with them.

Every function takes the rotation matrix ``R = R(q)`` (body to NED, shape (..., 3, 3), from
:func:`auvtrack.attitude.quaternion.rotation_matrix` or ``rotation_entries``) and vectors of shape
(..., 3), and broadcasts over the leading axes; the Jacobians (one sample) are with respect to
the 15-state error of :mod:`auvtrack.navigation.error_state` (local angular error,
``R = R_hat (I + [dtheta]x)``), Solà 2017 sec. 6.1.1.

* IMU (Fossen 2021, ch. 14; Groves 2013, sec. 2.5): the specific force at the point r in body
  axes, ``f = R^T (a_n - g_n) + omega' x r + omega x (omega x r)``, ``g_n = (0, 0, 9.81)``.
* DVL: ``y = R^T v + omega x r``, the velocity over ground of the DVL's point in body axes.
* Depth: ``y = z``. GNSS and USBL: ``y = p`` (the body origin).
* Compass: ``y = psi = atan2(R10, R00)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.navigation.error_state import BG, TH, N, P, V, skew
from auvtrack.navigation.sensors import G

__all__ = ["GRAVITY", "rotate_back", "lever_acceleration", "specific_force", "dvl", "dvl_jacobian", "heading",
           "heading_jacobian", "depth_jacobian", "position_jacobian", "wrap", "wrap_array"]

GRAVITY = np.array([0.0, 0.0, G])  #: g_n in NED, m/s^2


def rotate_back(R: ArrayLike, x: ArrayLike) -> NDArray:
    """``R^T x``: NED vectors in body axes, shape (..., 3)."""
    return np.einsum("...ji,...j->...i", np.asarray(R, dtype=float), np.asarray(x, dtype=float))


def lever_acceleration(omega: ArrayLike, omega_dot: ArrayLike, r: ArrayLike) -> NDArray:
    """``omega' x r + omega x (omega x r)``, m/s^2, body axes, shape (..., 3): the point r's extra acceleration.

    omega, omega' the body rates (rad/s) and their rate (rad/s^2) in body axes; r in m.
    """
    w = np.asarray(omega, dtype=float)
    if not np.any(r):  # at the body origin (the common case, called once per IMU sample in the loop)
        return np.zeros(w.shape)
    rr = np.broadcast_to(np.asarray(r, dtype=float), w.shape)
    return np.cross(np.asarray(omega_dot, dtype=float), rr) + np.cross(w, np.cross(w, rr))


def specific_force(R: ArrayLike, a_n: ArrayLike, omega: ArrayLike, omega_dot: ArrayLike, r: ArrayLike) -> NDArray:
    """The true specific force at the body point r, ``R^T (a_n - g_n) + omega' x r + omega x (omega x r)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    a_n : array_like, shape (..., 3)
        The body origin's acceleration, NED, m/s^2.
    omega, omega_dot : array_like, shape (..., 3)
        Body rates, rad/s, and their rate, rad/s^2 (body axes).
    r : array_like, shape (3,)
        The IMU's lever arm, body axes, m.

    Returns
    -------
    ndarray, shape (..., 3)
        m/s^2, body axes (at rest and level: (0, 0, -9.81)).
    """
    return rotate_back(R, np.asarray(a_n, dtype=float) - GRAVITY) + lever_acceleration(omega, omega_dot, r)


def dvl(R: ArrayLike, v: ArrayLike, omega: ArrayLike, r: ArrayLike) -> NDArray:
    """``R^T v + omega x r``: velocity over ground of the body point r in body axes, m/s, shape (..., 3)."""
    w = np.asarray(omega, dtype=float)
    if not np.any(r):
        return rotate_back(R, v)
    return rotate_back(R, v) + np.cross(w, np.broadcast_to(np.asarray(r, dtype=float), w.shape))


def dvl_jacobian(R: NDArray, v: NDArray, r: ArrayLike) -> NDArray:
    """H of :func:`dvl` w.r.t. the error state, shape (3, 15), with omega = w_m - b_g.

    ``d/d dv = R^T``, ``d/d dtheta = [R^T v]x`` (as ``R^T = (I - [dtheta]x) R_hat^T``),
    ``d/d db_g = [r]x`` (as ``omega x r = -[r]x omega`` and ``d omega / d db_g = -I``).
    """
    h = np.zeros((3, N))
    h[:, V] = R.T
    h[:, TH] = skew(R.T @ v)
    h[:, BG] = skew(r)
    return h


def heading(R: ArrayLike) -> NDArray:
    """``psi = atan2(R10, R00)``, rad in (-pi, pi], shape (...)."""
    m = np.asarray(R, dtype=float)
    return np.arctan2(m[..., 1, 0], m[..., 0, 0])


def heading_jacobian(R: NDArray) -> NDArray:
    """H of :func:`heading` w.r.t. the error state, shape (1, 15).

    ``dR_i0 = R_i1 dtheta_3 - R_i2 dtheta_2`` (from ``R_hat [dtheta]x``) in
    ``dpsi = (R00 dR10 - R10 dR00) / (R00^2 + R10^2)``. Singular where R00 = R10 = 0 (pitch +-90 deg).
    """
    d = R[0, 0] ** 2 + R[1, 0] ** 2
    h = np.zeros((1, N))
    h[0, 7] = (R[1, 0] * R[0, 2] - R[0, 0] * R[1, 2]) / d
    h[0, 8] = (R[0, 0] * R[1, 1] - R[1, 0] * R[0, 1]) / d
    return h


def depth_jacobian() -> NDArray:
    """H of ``y = z``, shape (1, 15)."""
    h = np.zeros((1, N))
    h[0, 2] = 1.0
    return h


def position_jacobian() -> NDArray:
    """H of ``y = p``, shape (3, 15)."""
    h = np.zeros((3, N))
    h[:, P] = np.eye(3)
    return h


def wrap(angle: float) -> float:
    """An angle in [-pi, pi), rad (a heading residual)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_array(angle: ArrayLike) -> NDArray:
    """Angles in [-pi, pi), rad, of any shape (:func:`wrap` on arrays)."""
    return (np.asarray(angle, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
