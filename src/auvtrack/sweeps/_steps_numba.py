"""The arithmetic of one Runge-Kutta attempt for a block of runs in lockstep (:mod:`._integrator_numba`).

Stage sums, SciPy's error norms of RK45 and DOP853, and the dense-output coefficients: loops over the
block's runs on contiguous memory, which the compiler vectorises.
"""

from __future__ import annotations

import math

from numba import njit

# per-run scalars of a block, sf[., b]: time, |h| proposed, step h, end of the step, min_step, error norm,
# the stage's time
_T, _HABS, _H, _TNEW, _MIN, _ERR, _TS = range(7)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _combine(Y, K, A, s, sf, Z):
    """Z[:, b] = Y[:, b] + h_b sum_{j<s} A[s, j] K[j, :, b] for every run b (``rk_step``'s stage state)."""
    nx, nb = Y.shape
    for i in range(nx):
        for b in range(nb):
            Z[i, b] = 0.0
        for j in range(s):
            a = A[s, j]
            for b in range(nb):
                Z[i, b] += K[j, i, b] * a
        for b in range(nb):
            Z[i, b] = Y[i, b] + sf[_H, b] * Z[i, b]

@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _dense(method, x, Y, b, h_dense, Q, F, ys):
    """``RkDenseOutput`` (RK45) or ``Dop853DenseOutput`` of run b at the fraction x of its step, into ys."""
    if method == 0:
        for i in range(ys.shape[0]):
            acc = 0.0
            p = 1.0
            for j in range(Q.shape[1]):
                p *= x
                acc += Q[i, j, b] * p
            ys[i] = Y[i, b] + h_dense * acc
    else:
        for i in range(ys.shape[0]):
            acc = 0.0
            for n in range(F.shape[0]):
                acc += F[F.shape[0] - 1 - n, i, b]
                acc *= x if n % 2 == 0 else 1.0 - x
            ys[i] = acc + Y[i, b]

@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _error_norms(method, K, Y, YN, rkE, dE3, dE5, ns, fp, sf, Z):
    """SciPy's error norm of each run's attempt into sf[:, _ERR] (Z is scratch: the scales)."""
    nx, nb = Y.shape
    for b in range(nb):
        sf[_ERR, b] = 0.0
    for i in range(nx):
        for b in range(nb):
            Z[i, b] = fp[b, 61] + max(abs(Y[i, b]), abs(YN[i, b])) * fp[b, 60]
    if method == 0:
        for i in range(nx):
            for b in range(nb):
                e = 0.0
                for j in range(ns + 1):
                    e += K[j, i, b] * rkE[j]
                e = e * sf[_H, b] / Z[i, b]
                sf[_ERR, b] += e * e
        for b in range(nb):
            sf[_ERR, b] = math.sqrt(sf[_ERR, b]) / math.sqrt(nx)
        return
    for b in range(nb):
        e5s = e3s = 0.0
        for i in range(nx):
            e5 = e3 = 0.0
            for j in range(ns + 1):
                e5 += K[j, i, b] * dE5[j]
                e3 += K[j, i, b] * dE3[j]
            e5s += (e5 / Z[i, b]) ** 2
            e3s += (e3 / Z[i, b]) ** 2
        if e5s == 0 and e3s == 0:
            sf[_ERR, b] = 0.0
        else:
            sf[_ERR, b] = abs(sf[_H, b]) * e5s / math.sqrt((e5s + 0.01 * e3s) * nx)


@njit(cache=True, error_model="numpy", inline="always")
def first_step(Y, K, b, rtol, atol, interval):
    """SciPy's ``select_initial_step``, its first half, for run b: ``(h0, d1, Z state)`` from y0 = Y[:, b] and
    f0 = K[0, :, b] over an interval of ``interval`` s; returns h0 and d1 (the norm of f0)."""
    nx = Y.shape[0]
    d0 = d1 = 0.0
    for i in range(nx):
        scale = atol + abs(Y[i, b]) * rtol
        d0 += (Y[i, b] / scale) ** 2
        d1 += (K[0, i, b] / scale) ** 2
    d0, d1 = math.sqrt(d0 / nx), math.sqrt(d1 / nx)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    return min(h0, interval), d1


@njit(cache=True, error_model="numpy", inline="always")
def second_step(Y, K, b, rtol, atol, interval, max_step, h0, d1, err_order):
    """SciPy's ``select_initial_step``, its second half: |h| of the first step from f1 = K[1, :, b] at
    y0 + h0 f0 (``min(100 h0, h1, interval, max_step)``)."""
    nx = Y.shape[0]
    d2 = 0.0
    for i in range(nx):
        d2 += ((K[1, i, b] - K[0, i, b]) / (atol + abs(Y[i, b]) * rtol)) ** 2
    d2 = math.sqrt(d2 / nx) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (err_order + 1))
    return min(100 * h0, h1, interval, max_step)
