"""Rigid-body kinematics of the AUV: J1, J2, J and S (lecture eq. 6-10).

Conventions are Fossen's (SNAME notation, NED inertial axes, zyx Euler angles):
``attitude = (phi, theta, psi)`` in radians and ``J1 = Rz(psi) Ry(theta) Rx(phi)``
maps body-axis vectors to the inertial frame.

Every function accepts one attitude of shape ``(3,)`` or a stack of shape
``(..., 3)`` and returns matrices of shape ``(..., 3, 3)`` (or ``(..., 6, 6)``).

The printed J1 and J2 of the lecture (pages 6 and 10) contain misprints; the
formulas here are the correct ones of its MATLAB program (pages 23 and 26), see
``docs/theory.md`` and the errata.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "j1",
    "j2",
    "j2_inv",
    "j2_rate",
    "jacobian",
    "jacobian_inv",
    "skew",
    "point_velocity_matrix",
]


def j1_entries(cf, sf, ct, st, cp, sp):
    """Entries of J1 from the cosines and sines of (phi, theta, psi).

    Pure arithmetic, so the same formula serves Python floats (the fast
    right-hand side of the integrator) and NumPy arrays (everything else).

    Returns
    -------
    tuple of 3 tuples of 3
        Row-major entries of J1, body to inertial.
    """
    return (
        (cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st),
        (sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf),
        (-st, ct * sf, ct * cf),
    )


def j2_entries(cf, sf, ct, st):
    """Entries of J2 (body rates to Euler-angle rates) from cos/sin of phi, theta."""
    return (
        (1.0 + 0.0 * cf, sf * st / ct, cf * st / ct),
        (0.0 * cf, cf, -sf),
        (0.0 * cf, sf / ct, cf / ct),
    )


def j2_inv_entries(cf, sf, ct, st):
    """Entries of the closed-form inverse of J2 (Euler-angle rates to body rates)."""
    return (
        (1.0 + 0.0 * cf, 0.0 * cf, -st),
        (0.0 * cf, cf, sf * ct),
        (0.0 * cf, -sf, cf * ct),
    )


def _trig(attitude: ArrayLike) -> tuple[NDArray, ...]:
    a = np.asarray(attitude, dtype=float)
    if a.shape[-1:] != (3,):
        raise ValueError(f"attitude must have shape (..., 3), got {a.shape}")
    phi, theta, psi = a[..., 0], a[..., 1], a[..., 2]
    return np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)


def _stack(entries) -> NDArray:
    rows = [np.stack(np.broadcast_arrays(*row), axis=-1) for row in entries]
    return np.stack(rows, axis=-2)


def j1(attitude: ArrayLike) -> NDArray:
    """Rotation matrix J1 from body to inertial axes (eq. 8).

    Parameters
    ----------
    attitude : array_like, shape (..., 3)
        Euler angles (phi, theta, psi) in rad.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``J1 = Rz(psi) Ry(theta) Rx(phi)``; orthonormal with determinant 1, so
        its inverse is its transpose.
    """
    return _stack(j1_entries(*_trig(attitude)))


def j2(attitude: ArrayLike) -> NDArray:
    """Transformation J2 from body rates (p, q, r) to Euler-angle rates (eq. 9).

    Parameters
    ----------
    attitude : array_like, shape (..., 3)
        Euler angles (phi, theta, psi) in rad; psi does not enter.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``det J2 = 1 / cos(theta)``: singular at theta = +-90 deg (gimbal lock),
        where the entries are infinite.
    """
    cf, sf, ct, st, _, _ = _trig(attitude)
    with np.errstate(divide="ignore"):
        return _stack(j2_entries(cf, sf, ct, st))


def j2_inv(attitude: ArrayLike) -> NDArray:
    """Closed-form inverse of J2: Euler-angle rates to body rates (p, q, r).

    Parameters
    ----------
    attitude : array_like, shape (..., 3)
        Euler angles (phi, theta, psi) in rad.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Finite everywhere; singular (rank 2) at theta = +-90 deg.
    """
    cf, sf, ct, st, _, _ = _trig(attitude)
    return _stack(j2_inv_entries(cf, sf, ct, st))


def _blockdiag(a: NDArray, b: NDArray) -> NDArray:
    out = np.zeros(a.shape[:-2] + (6, 6))
    out[..., :3, :3] = a
    out[..., 3:, 3:] = b
    return out


def jacobian(attitude: ArrayLike) -> NDArray:
    """The 6x6 kinematic transformation J = blkdiag(J1, J2) of eq. (10).

    Parameters
    ----------
    attitude : array_like, shape (..., 3)
        Euler angles (phi, theta, psi) in rad.

    Returns
    -------
    ndarray, shape (..., 6, 6)
        Maps body velocities (u, v, w, p, q, r) to d/dt (x, y, z, phi, theta, psi).
    """
    return _blockdiag(j1(attitude), j2(attitude))


def jacobian_inv(attitude: ArrayLike) -> NDArray:
    """Closed-form inverse of J: blkdiag(J1^T, J2^-1), shape (..., 6, 6)."""
    return _blockdiag(np.swapaxes(j1(attitude), -1, -2), j2_inv(attitude))


def skew(v: ArrayLike) -> NDArray:
    """Cross-product matrix: ``skew(a) @ b == np.cross(a, b)``.

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    a = np.asarray(v, dtype=float)
    x, y, z = a[..., 0], a[..., 1], a[..., 2]
    zero = np.zeros_like(x)
    return _stack(((zero, -z, y), (z, zero, -x), (-y, x, zero)))


def point_velocity_matrix(r_e: ArrayLike) -> NDArray:
    """The matrix S(r_E) of eq. (35): velocity of E from the velocity of the CG.

    ``v_E = S @ V_CG`` stacks ``v1_E = v1_CG + omega x r_E`` (eq. 6) and
    ``omega_E = omega_CG`` (eq. 7).

    Parameters
    ----------
    r_e : array_like, shape (3,)
        Position (ex, ey, ez) of the control point E in body axes, m.

    Returns
    -------
    ndarray, shape (6, 6)
        ``[[I, -skew(r_E)], [0, I]]``.
    """
    s = np.eye(6)
    s[:3, 3:] = -skew(r_e)
    return s


def j2_rate(attitude: ArrayLike, attitude_rate: ArrayLike) -> NDArray:
    """Exact time derivative of J2 along a motion, shape (3, 3).

    ``dJ2/dt = dJ2/dphi * dphi/dt + dJ2/dtheta * dtheta/dt`` in closed form
    (psi does not enter J2). Used by the feedforward of the dynamic law, which
    differentiates the kinematic law (eq. 37) along the closed loop.

    Parameters
    ----------
    attitude : array_like, shape (3,)
        Euler angles (phi, theta, psi), rad.
    attitude_rate : array_like, shape (3,)
        Their time derivatives, rad/s (``J2 @ omega`` for body rates omega).
    """
    att, rates = np.asarray(attitude, dtype=float), np.asarray(attitude_rate, dtype=float)
    phi, theta, dphi, dtheta = float(att[0]), float(att[1]), float(rates[0]), float(rates[1])
    return np.array(j2_rate_entries(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), dphi, dtheta))


def j2_rate_entries(cf, sf, ct, st, dphi, dtheta):
    """Entries of dJ2/dt (three rows of three) from cos/sin of phi, theta and their rates (rad/s).

    ``dJ2/dphi * dphi + dJ2/dtheta * dtheta``; pure arithmetic (the compiled dynamic law calls it too).
    """
    tt, sec2 = st / ct, 1.0 / (ct * ct)
    return (
        (0.0 * cf, cf * tt * dphi + sf * sec2 * dtheta, -sf * tt * dphi + cf * sec2 * dtheta),
        (0.0 * cf, -sf * dphi + 0.0 * dtheta, -cf * dphi + 0.0 * dtheta),
        (0.0 * cf, cf / ct * dphi + sf * st * sec2 * dtheta, -sf / ct * dphi + cf * st * sec2 * dtheta),
    )
