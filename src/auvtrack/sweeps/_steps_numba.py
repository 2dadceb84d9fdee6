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
