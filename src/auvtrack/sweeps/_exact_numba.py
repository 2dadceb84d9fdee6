"""SciPy's RK45 and DOP853 arithmetic for one run, through the same BLAS calls, where the law runs run by run.

SciPy sums a step's stages with ``np.dot`` (``rk_step``: ``np.dot(K[:s].T, a[:s])``; the error estimate,
``np.dot(K.T, E)``; the dense output, ``K.T.dot(P)`` and ``np.dot(D, K)``) and takes its norms with
``np.linalg.norm``. OpenBLAS evaluates these with vector registers and fused multiply-adds, in an order
of its own: a sequential sum differs from it in the last digit for about a third of the stage sums,
and a norm of 16 or more numbers likewise. Over the 2,000 steps of a 470-s REMUS 100 survey such a last
digit now and then flips a step's acceptance, and the kernel's run ended 3e-8 m from ``simulate``'s.

Numba's ``np.dot`` on the same views (``K[:s].T`` of a C-ordered (stages, n) array: a Fortran-ordered
matrix) calls the same BLAS routines with the same arguments, and gives SciPy's results bit for bit;
:mod:`._blas_numba` makes those calls without reference counting.
These functions do so for run b of a block, on its stages copied into ``Kr[b]`` (16, nx), C-ordered
as SciPy's ``K``: for the vehicles, and for the kinematic law where it is evaluated run by run. A
kinematic block on the vector lanes (:func:`._kernel_numba.vectorised`) keeps the block's vectorised
sums of :mod:`._steps_numba`: E then agrees with ``simulate`` to about 1e-14 m.

Scratch: V (4, nx), rows 0-2 vectors, row 3 the powers of the dense output's fraction.
"""

from __future__ import annotations

import math

from numba import njit

from auvtrack.sweeps._blas_numba import dot, gemm, gemv


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def take(K, s, Kr, b):
    """Kr[b, s] = K[s, :, b]: a stage of run b into its SciPy-ordered copy."""
    for i in range(K.shape[1]):
        Kr[b, s, i] = K[s, i, b]
    return 0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def stage_state(Kr, b, a, s, Y, h, Z, V):
    """``rk_step``'s stage state, Z[:, b] = y + np.dot(K[:s].T, a[:s]) * h (a: a row of the tableau's A)."""
    d = V[0]
    gemv(Kr[b, :s].T, a[:s], d)
    for i in range(d.shape[0]):
        Z[i, b] = Y[i, b] + d[i] * h
    return 0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def new_state(Kr, b, B, ns, Y, h, YN, V):
    """``rk_step``'s y_new, YN[:, b] = y + h * np.dot(K[:-1].T, B)."""
    d = V[0]
    gemv(Kr[b, :ns].T, B, d)
    for i in range(d.shape[0]):
        YN[i, b] = Y[i, b] + h * d[i]
    return 0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _rms(x):
    """SciPy's ``norm``: ``np.linalg.norm(x) / x.size ** 0.5``."""
    return math.sqrt(dot(x, x)) / x.shape[0] ** 0.5


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def error_norm(method, Kr, b, ns, E, E3, E5, Y, YN, h, rtol, atol, V):
    """``_estimate_error_norm`` of RK45 (method 0) or DOP853 for run b's attempt of step h."""
    nx = Y.shape[0]
    scale, e, e3 = V[2], V[0], V[1]
    for i in range(nx):
        scale[i] = atol + max(abs(Y[i, b]), abs(YN[i, b])) * rtol
    if method == 0:
        gemv(Kr[b, :ns + 1].T, E, e)
        for i in range(nx):
            e[i] = e[i] * h / scale[i]
        return _rms(e)
    gemv(Kr[b, :ns + 1].T, E5, e)
    gemv(Kr[b, :ns + 1].T, E3, e3)
    for i in range(nx):
        e[i] /= scale[i]
        e3[i] /= scale[i]
    e5_2 = math.sqrt(dot(e, e)) ** 2
    e3_2 = math.sqrt(dot(e3, e3)) ** 2
    if e5_2 == 0 and e3_2 == 0:
        return 0.0
    return abs(h) * e5_2 / math.sqrt((e5_2 + 0.01 * e3_2) * nx)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def first_step(Y, Kr, b, rtol, atol, interval, V):
    """``select_initial_step``, its first half, for run b from y0 = Y[:, b], f0 = Kr[b, 0]: (h0, d1)."""
    scale, v = V[2], V[0]
    for i in range(Y.shape[0]):
        scale[i] = atol + abs(Y[i, b]) * rtol
        v[i] = Y[i, b] / scale[i]
    d0 = _rms(v)
    for i in range(Y.shape[0]):
        v[i] = Kr[b, 0, i] / scale[i]
    d1 = _rms(v)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    return min(h0, interval), d1


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def second_step(Y, Kr, b, rtol, atol, interval, max_step, h0, d1, err_order, V):
    """``select_initial_step``, its second half, from f1 = Kr[b, 1] at y0 + h0 f0: |h| of the first step."""
    v = V[0]
    for i in range(Y.shape[0]):
        v[i] = (Kr[b, 1, i] - Kr[b, 0, i]) / (atol + abs(Y[i, b]) * rtol)
    d2 = _rms(v) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1 / (err_order + 1))
    return min(100 * h0, h1, interval, max_step)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def dense_coefficients(method, Kr, b, ns, P, D, Y, YN, h, Qr, F, V):
    """The accepted step's dense output: RK45's Q = K.T.dot(P) into Qr[b] (nx, 4), or DOP853's F (7, nx, nb)
    for run b (``F[3:] = h * np.dot(D, K)`` on the 16 stages: the caller has made the extra three)."""
    if method == 0:
        gemm(Kr[b, :ns + 1].T, P, Qr[b])
        return 0
    rows = V  # (4, nx)
    gemm(D, Kr[b], rows)
    for i in range(Y.shape[0]):
        dly = YN[i, b] - Y[i, b]
        F[0, i, b] = dly
        F[1, i, b] = h * Kr[b, 0, i] - dly
        F[2, i, b] = 2 * dly - h * (Kr[b, ns, i] + Kr[b, 0, i])
        for r in range(4):
            F[3 + r, i, b] = h * rows[r, i]
    return 0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def dense_rk(x, Qr, b, h, Y, ys, V):
    """RK45's ``RkDenseOutput`` of run b at the fraction x of its step h, into ys: y_old + h np.dot(Q, p)."""
    p = V[3, :4]
    p[0] = x
    for j in range(1, 4):
        p[j] = p[j - 1] * x
    gemv(Qr[b], p, ys)
    for i in range(ys.shape[0]):
        ys[i] = h * ys[i] + Y[i, b]
    return 0
