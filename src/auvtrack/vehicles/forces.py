"""Fossen's 6-DOF equations of motion on floats: ``C(nu) nu + D(nu) nu + g(eta)`` and ``M^-1 (tau - ...)``.

One statement each, compiled by Numba (:func:`~auvtrack.simulation.compiled.statement`): the
single-run path calls the compiled functions (a call costs about a microsecond, less than the
straight-line Python this replaces), and the sweep kernels inline the same functions.

The model's numbers travel as one packed float array ``P`` from offset ``o`` (:func:`pack`):
M, M^-1, D_lin and D_quad as 36 row-major numbers each, then ``W - B`` and ``W r_g - B r_b``.
Velocities ``(u, v, w, p, q, r)`` are relative to the water, body axes (m/s, rad/s); ``cf, sf,
ct, st`` are cos and sin of roll and pitch (the caller's, so that a kernel may use its own sine).

Equations (Fossen 2021): C(nu) nu from the mass matrix (Theorem 3.2), D(nu) = D_lin + D_quad
diag(|nu|), g(eta) of weight at r_g and buoyancy at r_b (eq. 4.6), all about the body origin O.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from auvtrack.simulation.compiled import called, statement

__all__ = ["pack", "forces", "relative_acceleration", "restoring", "quadratic", "SIZE", "MASS", "MASS_INV", "D_LIN",
           "D_QUAD", "RESTORING"]

#: Offsets in a packed model and its length.
MASS, MASS_INV, D_LIN, D_QUAD, RESTORING = 0, 36, 72, 108, 144
SIZE = 148


def pack(mass: NDArray, mass_inv: NDArray, d_lin: NDArray, d_quad: NDArray, dw: float, moments: NDArray,
         out: NDArray | None = None, at: int = 0) -> NDArray:
    """The model's numbers in the layout the statements read, shape (SIZE,) (or into ``out[at:at + SIZE]``).

    Parameters
    ----------
    mass, mass_inv, d_lin, d_quad : ndarray, shape (6, 6)
        M (symmetric), M^-1, D_lin and D_quad (force ``D_quad (|nu| * nu)``).
    dw : float
        ``W - B``, N.
    moments : ndarray, shape (3,)
        ``W r_g - B r_b``, N m.
    """
    target = np.zeros(SIZE) if out is None else out
    at = 0 if out is None else at
    for offset, matrix in ((MASS, mass), (MASS_INV, mass_inv), (D_LIN, d_lin), (D_QUAD, d_quad)):
        target[at + offset:at + offset + 36] = np.asarray(matrix, dtype=float).ravel()
    target[at + RESTORING] = dw
    target[at + RESTORING + 1:at + RESTORING + 4] = np.asarray(moments, dtype=float)
    return target


@statement
def restoring(dw, gx, gy, gz, cf, sf, ct, st):
    """g(eta): restoring forces and moments of weight at r_g and buoyancy at r_b, body axes (N, N m), a 6-tuple.

    ``dw = W - B`` (N), ``(gx, gy, gz) = W r_g - B r_b`` (N m); ``cf, sf, ct, st``: cos and sin of roll and pitch.
    The equations of motion carry it on the left-hand side (``M nu_dot + C nu + D nu + g = tau``).
    """
    return (dw * st, -dw * ct * sf, -dw * ct * cf, -gy * ct * cf + gz * ct * sf, gz * st + gx * ct * cf,
            -gx * ct * sf - gy * st)


@statement
def quadratic(Q, o, u, v, w, p, q, r):
    """``(sum_jk Q[i, j, k] nu_j nu_k)_i`` for the (6, 6, 6) array packed row-major at Q[o:]: a 6-tuple.

    ``C(nu) nu`` of a model whose C is given by its values on the unit vectors (``Q[i, j, k] = C(e_j)[i, k]``),
    as the REMUS 100's, whose published C_A has entries zeroed that Theorem 3.2 would keep.
    """
    n = (u, v, w, p, q, r)
    out0 = out1 = out2 = out3 = out4 = out5 = 0.0
    for j in range(6):
        for k in range(6):
            nn = n[j] * n[k]
            b = o + 6 * j + k
            out0 += Q[b] * nn
            out1 += Q[b + 36] * nn
            out2 += Q[b + 72] * nn
            out3 += Q[b + 108] * nn
            out4 += Q[b + 144] * nn
            out5 += Q[b + 180] * nn
    return (out0, out1, out2, out3, out4, out5)


@called
def forces(P, o, cf, sf, ct, st, u, v, w, p, q, r):
    """``C(nu) nu + D(nu) nu + g(eta)`` of the model packed at P[o:], body axes (N, N m), a 6-tuple."""
    n = (u, v, w, p, q, r)
    a0, a1, a2, b0, b1, b2 = _times(P, o, n)  # (a, b) = M nu: C(nu) nu = (omega x a, v x a + omega x b)
    c = (q * a2 - r * a1, r * a0 - p * a2, p * a1 - q * a0,
         v * a2 - w * a1 + q * b2 - r * b1, w * a0 - u * a2 + r * b0 - p * b2, u * a1 - v * a0 + p * b1 - q * b0)
    k = o + RESTORING
    g = restoring(P[k], P[k + 1], P[k + 2], P[k + 3], cf, sf, ct, st)
    i0, i1, i2, i3, i4, i5 = _ROWS
    return (_row(P, o, i0, n, c[0], g[0]), _row(P, o, i1, n, c[1], g[1]), _row(P, o, i2, n, c[2], g[2]),
            _row(P, o, i3, n, c[3], g[3]), _row(P, o, i4, n, c[4], g[4]), _row(P, o, i5, n, c[5], g[5]))


#: the rows 0 to 5 as int64, not literals: Numba compiles a callee once per literal value it is given
_ROWS = tuple(np.int64(i) for i in range(6))


@statement
def _row(P, o, i, n, coriolis, restoring):
    """Row i of the sum: ``(C nu)_i + (D_lin nu)_i + (D_quad |nu| nu)_i + g_i``, summed in that order."""
    acc = coriolis
    for j in range(6):
        acc += P[o + D_LIN + 6 * i + j] * n[j]
    for j in range(6):
        acc += P[o + D_QUAD + 6 * i + j] * (abs(n[j]) * n[j])
    return acc + restoring


@called
def relative_acceleration(P, o, cf, sf, ct, st, u, v, w, p, q, r, t0, t1, t2, t3, t4, t5):
    """``nu_r_dot = M^-1 (tau - C nu - D nu - g)`` for tau = (t0 .. t5) (N, N m): a 6-tuple, m/s^2 and rad/s^2."""
    f = forces(P, o, cf, sf, ct, st, u, v, w, p, q, r)
    return _times(P, o + MASS_INV, (t0 - f[0], t1 - f[1], t2 - f[2], t3 - f[3], t4 - f[4], t5 - f[5]))


@statement
def _times(P, at, x):
    """The 6 x 6 matrix packed row-major at P[at:] times the 6-tuple x: a 6-tuple, each row summed in order."""
    r0 = r1 = r2 = r3 = r4 = r5 = 0.0
    for j in range(6):
        r0 += P[at + j] * x[j]
        r1 += P[at + 6 + j] * x[j]
        r2 += P[at + 12 + j] * x[j]
        r3 += P[at + 18 + j] * x[j]
        r4 += P[at + 24 + j] * x[j]
        r5 += P[at + 30 + j] * x[j]
    return (r0, r1, r2, r3, r4, r5)
