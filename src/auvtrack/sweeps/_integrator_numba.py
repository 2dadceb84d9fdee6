"""Numba code of SciPy's RK45 and DOP853 stepping (as ``solve_ivp``) for the compiled kernels of sweeps.

One integrator for both closed loops: ``ip[KIND]`` picks the right-hand side,
kinematic (:mod:`._kernel_numba`, 6 states) or dynamic (:mod:`._dynamic_numba`,
12 states); the metrics of the samples are those of :func:`._kernel_numba._sample`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._dynamic_numba import dynamic_rhs
from ._kernel_numba import _sample, rhs

#: ip[KIND]: 0 kinematic, 1 dynamic.
KIND = 26
#: Scratch space per run; w[FLAG] != 0 once the right-hand side has left what the kernel covers.
W_SIZE = 512
FLAG = W_SIZE - 1


@njit(cache=True, inline="always")
def _f(t, x, ip, fp, out, row, w):
    """The right-hand side of the run's closed loop into out[row] (no array view made: no reference counting)."""
    if ip[KIND] == 1:
        dynamic_rhs(t, x, ip, fp, out, row, w)
    else:
        rhs(t, x, ip, fp, out, row, w)


@njit(cache=True, inline="always")
def _rms(a, b, scale):
    """SciPy's ``norm((a - b) / scale)``: the root mean square of the scaled difference."""
    s = 0.0
    for i in range(a.shape[0]):
        v = (a[i] - b[i]) / scale[i]
        s += v * v
    return math.sqrt(s) / math.sqrt(a.shape[0])


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _dense(method, x, y_old, h_dense, Q, F, y):
    """``RkDenseOutput`` (RK45) or ``Dop853DenseOutput`` at the fraction x of the step."""
    if method == 0:
        for i in range(y.shape[0]):
            acc = 0.0
            p = 1.0
            for j in range(Q.shape[1]):
                p *= x
                acc += Q[i, j] * p
            y[i] = y_old[i] + h_dense * acc
    else:
        for i in range(y.shape[0]):
            acc = 0.0
            for n in range(F.shape[0]):
                acc += F[F.shape[0] - 1 - n, i]
                acc *= x if n % 2 == 0 else 1.0 - x
            y[i] = acc + y_old[i]


@njit(cache=True, inline="always")
def _stage(t, y, h, K, A, C, s, ip, fp, tmp, w):
    """Stage s of ``rk_step``: ``K[s] = f(t + C[s] h, y + h sum_j A[s, j] K[j])``."""
    for i in range(y.shape[0]):
        dy = 0.0
        for j in range(s):
            dy += K[j, i] * A[s, j]
        tmp[i] = y[i] + dy * h
    _f(t + C[s] * h, tmp, ip, fp, K, s, w)


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def integrate_one(x0, ip, fp, rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out,
                  K, y, y_new, ys, tmp, scale, zero, Q, F, w, acc):
    """``integrate`` (SciPy's RK45 or DOP853 stepping, as solve_ivp) and the metrics of the samples.

    The work arrays (K (16, nx); y, y_new, ys, tmp, scale, zero (nx,); Q (nx, 4); F (7, nx);
    w (W_SIZE,); acc (11,)) are the caller's: this function makes no array, so it is compiled without
    reference counting (``_nrt=False``), and so is everything inlined into it.
    """
    t_final, rtol, atol, max_step, dt = fp[59], fp[60], fp[61], fp[62], fp[63]
    method, max_steps = ip[24], ip[25]
    if method == 0:
        ns, err_order = 6, 4
        A, B, C = rkA, rkB, rkC
    else:
        ns, err_order = 12, 7
        A, B, C = dA, dB, dC
    nx = x0.shape[0]
    for i in range(nx):
        y[i] = x0[i]
        zero[i] = 0.0
        scale[i] = atol + abs(y[i]) * rtol
        for j in range(16):
            K[j, i] = 0.0
    for i in range(w.shape[0]):
        w[i] = 0.0
    t = 0.0
    _f(t, y, ip, fp, K, 0, w)  # f, kept in K[0] (SciPy's K[0] = f of every step)
    nfev = 1
    # select_initial_step
    for i in range(nx):
        tmp[i] = K[0, i]
    d0, d1 = _rms(y, zero, scale), _rms(tmp, zero, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_final)
    for i in range(nx):
        tmp[i] = y[i] + h0 * K[0, i]
    _f(t + h0, tmp, ip, fp, K, 1, w)
    nfev += 1
    for i in range(nx):
        ys[i] = K[1, i]
        tmp[i] = K[0, i]
    d2 = _rms(ys, tmp, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (err_order + 1))
    h_abs = min(100 * h0, h1, t_final, max_step)
    exponent = -1.0 / (err_order + 1)
    # samples
    n_samples = int(math.floor(t_final / dt * (1.0 + 1e-12) + 1e-9)) + 1
    t_last = min((n_samples - 1) * dt, t_final)
    thr = 0.1 * t_last
    for i in range(11):
        acc[i] = -np.inf if i in (1, 3, 5, 7) else np.nan
    next_sample = 0
    steps = 0
    status = 0
    while t < t_final:
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                status = 3
                break
            t_new = t + h_abs
            if t_new - t_final > 0:
                t_new = t_final
            h = t_new - t
            h_abs = abs(h)
            for s in range(1, ns):
                _stage(t, y, h, K, A, C, s, ip, fp, tmp, w)
            for i in range(nx):
                dy = 0.0
                for j in range(ns):
                    dy += K[j, i] * B[j]
                y_new[i] = y[i] + h * dy
            _f(t + h, y_new, ip, fp, K, ns, w)  # f_new
            nfev += ns
            if method == 0:
                s2 = 0.0
                for i in range(nx):
                    e = 0.0
                    for j in range(ns + 1):
                        e += K[j, i] * rkE[j]
                    e = e * h / (atol + max(abs(y[i]), abs(y_new[i])) * rtol)
                    s2 += e * e
                error_norm = math.sqrt(s2) / math.sqrt(nx)
            else:
                e5s, e3s = 0.0, 0.0
                for i in range(nx):
                    sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                    e5, e3 = 0.0, 0.0
                    for j in range(ns + 1):
                        e5 += K[j, i] * dE5[j]
                        e3 += K[j, i] * dE3[j]
                    e5s += (e5 / sc) ** 2
                    e3s += (e3 / sc) ** 2
                if e5s == 0 and e3s == 0:
                    error_norm = 0.0
                else:
                    error_norm = abs(h) * e5s / math.sqrt((e5s + 0.01 * e3s) * nx)
            if not math.isfinite(error_norm):
                status = 3
                break
            if error_norm < 1:
                factor = 10.0 if error_norm == 0 else min(10.0, 0.9 * error_norm ** exponent)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(0.2, 0.9 * error_norm ** exponent)
            rejected = True
        if status != 0:
            break
        # dense output of the step [t, t_new]
        h_dense = t_new - t
        if method == 0:
            for i in range(nx):
                for c in range(4):
                    v = 0.0
                    for j in range(ns + 1):
                        v += K[j, i] * rkP[j, c]
                    Q[i, c] = v
        else:
            for s in range(ns + 1, 16):
                _stage(t, y, h, K, dA, dC, s, ip, fp, tmp, w)
            nfev += 3
            for i in range(nx):
                dly = y_new[i] - y[i]
                F[0, i] = dly
                F[1, i] = h * K[0, i] - dly
                F[2, i] = 2 * dly - h * (K[ns, i] + K[0, i])
                for r in range(4):
                    v = 0.0
                    for j in range(16):
                        v += dD[r, j] * K[j, i]
                    F[3 + r, i] = h * v
        while next_sample < n_samples:
            ts = min(next_sample * dt, t_final)
            if ts > t_new:
                break
            _dense(method, (ts - t) / h_dense, y, h_dense, Q, F, ys)
            _sample(ts, ys, ip, fp, thr, next_sample == n_samples - 1, acc, w)
            next_sample += 1
        steps += 1
        t = t_new
        for i in range(nx):
            y[i] = y_new[i]
            K[0, i] = K[ns, i]
        if abs(y[4]) >= pitch_limit:
            status = 1
            break
        if w[FLAG] != 0.0:  # the right-hand side left what the kernel covers (a thruster limit)
            status = 4
            break
        if steps >= max_steps and t < t_final:
            status = 2
            break
    out[0] = status
    out[1] = t
    out[2] = nfev
    out[3] = steps
    for i in range(11):
        out[4 + i] = acc[i]


@njit(cache=True, parallel=True)
def integrate_batch(x0, ip, fp, rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out):
    """``integrate_one`` for each run (row) of the batch, the runs shared among Numba's threads."""
    nx = x0.shape[1]
    for r in prange(x0.shape[0]):
        integrate_one(x0[r], ip[r], fp[r], rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out[r],
                      np.zeros((16, nx)), np.empty(nx), np.empty(nx), np.empty(nx), np.empty(nx), np.empty(nx),
                      np.empty(nx), np.empty((nx, 4)), np.empty((7, nx)), np.zeros(W_SIZE), np.empty(11))
