"""Numba code of :mod:`auvtrack.sweeps.kernel` (imported, and compiled or loaded from cache, on first use).

Each function mirrors a Python one, named in its docstring; keep them in step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ._trig_numba import sincos

TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always")
def reference(t, ip, fp, w, o):
    """``Reference.__call__`` for Spiral with LookAt (0), Tangent (1) or Fixed (2): eta_d, deta_d into w[o:o+12].

    The attitude is computed only when the angles are controlled (ip[5]).
    """
    r, om, cx, cy, cz, c = fp[12], fp[13], fp[14], fp[15], fp[16], fp[17]
    s, co = sincos(om * t)
    p0, p1, p2 = cx + r * s, cy - r * co, cz + c * t
    d0, d1, d2 = r * om * co, r * om * s, c
    a0, a1, a2 = -r * om * om * s, r * om * om * co, 0.0
    w[o], w[o + 1], w[o + 2] = p0, p1, p2
    w[o + 6], w[o + 7], w[o + 8] = d0, d1, d2
    kind = ip[1]
    if not ip[5]:  # angles not controlled: the law and the metrics read only the position
        return
    if kind == 2:
        for i in range(3):
            w[o + 3 + i] = fp[20 + i]
            w[o + 9 + i] = 0.0
        return
    psi = math.atan2(d1, d0)
    dpsi = (d0 * a1 - d1 * a0) / (d0 * d0 + d1 * d1)
    if kind == 0:
        rx, ry, dz = p0 - fp[20], p1 - fp[21], p2 - fp[22]
        rho = math.sqrt(rx * rx + ry * ry)
        drho = (rx * d0 + ry * d1) / rho
        w[o + 3], w[o + 4], w[o + 5] = math.atan2(rho, dz), 0.0, psi
        w[o + 9], w[o + 10], w[o + 11] = (dz * drho - rho * d2) / (rho * rho + dz * dz), 0.0, dpsi
    else:
        h2 = d0 * d0 + d1 * d1
        h = math.sqrt(h2)
        dh = (d0 * a0 + d1 * a1) / h
        w[o + 3], w[o + 4], w[o + 5] = 0.0, math.atan2(-d2, h), psi
        w[o + 9], w[o + 10], w[o + 11] = 0.0, (-h * a2 + d2 * dh) / (h2 + d2 * d2), dpsi


@njit(cache=True, inline="always")
def _rotation(x):
    """``j1_entries`` of the pose x, row-major, and cos/sin of phi and theta."""
    sf, cf = sincos(x[3])
    st, ct = sincos(x[4])
    sp, cp = sincos(x[5])
    R = (cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,
         sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,
         -st, ct * sf, ct * cf)
    return R, cf, sf, ct, st


@njit(cache=True, inline="always")
def rhs(t, x, ip, fp, out, w):
    """``ClosedLoop.__call__`` of the kinematic plant and ``KinematicController._law`` (block case, constant current).

    ``w`` is scratch space, shape (48,): eta_E [0:6], eta_d, deta_d [6:18], u [18:24], (J^-1 u, V_u) [24:30].
    """
    R, cf, sf, ct, st = _rotation(x)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    cx, cy, cz = fp[9], fp[10], fp[11]
    vc0 = r00 * cx + r10 * cy + r20 * cz
    vc1 = r01 * cx + r11 * cy + r21 * cz
    vc2 = r02 * cx + r12 * cy + r22 * cz
    ex, ey, ez = fp[6], fp[7], fp[8]
    w[0] = x[0] + r00 * ex + r01 * ey + r02 * ez
    w[1] = x[1] + r10 * ex + r11 * ey + r12 * ez
    w[2] = x[2] + r20 * ex + r21 * ey + r22 * ez
    w[3], w[4], w[5] = x[3], x[4], x[5]
    reference(t, ip, fp, w, 6)
    k, m = ip[2], ip[3]
    for n in range(k):
        i = ip[6 + n]
        e = w[6 + i] - w[i]
        if i >= 3:
            e = e - TWO_PI * np.rint(e / TWO_PI)  # math.remainder
        w[18 + n] = w[12 + i] + fp[n] * e
    n = 24
    if ip[4]:
        u0, u1, u2 = w[18], w[19], w[20]
        w[24] = r00 * u0 + r10 * u1 + r20 * u2
        w[25] = r01 * u0 + r11 * u1 + r21 * u2
        w[26] = r02 * u0 + r12 * u1 + r22 * u2
        n = 27
    if ip[5]:
        a, b, c = w[n - 6], w[n - 5], w[n - 4]
        w[n], w[n + 1], w[n + 2] = a - st * c, cf * b + sf * ct * c, -sf * b + cf * ct * c
    for j in range(m):
        q = ip[12 + j]
        w[24 + k + j] = (vc0 if q == 0 else vc1 if q == 1 else vc2) if q < 3 else 0.0
    for r in range(6):  # k + m = 6: a fixed-size product, unrolled by the compiler
        acc = 0.0
        for c in range(6):
            acc += fp[23 + 6 * r + c] * w[24 + c]
        w[30 + r] = acc
    uu, vv, ww = w[30 + ip[18]], w[30 + ip[19]], w[30 + ip[20]]
    p, q, r = w[30 + ip[21]], w[30 + ip[22]], w[30 + ip[23]]
    out[0] = r00 * uu + r01 * vv + r02 * ww
    out[1] = r10 * uu + r11 * vv + r12 * ww
    out[2] = r20 * uu + r21 * vv + r22 * ww
    a = sf * q + cf * r
    out[3] = p + a * st / ct
    out[4] = cf * q - sf * r
    out[5] = a / ct


@njit(cache=True)
def _rms(v):
    return math.sqrt(np.sum(v * v)) / math.sqrt(v.size)


@njit(cache=True)
def _dense(method, x, y_old, h_dense, Q, F, y):
    """``RkDenseOutput`` (RK45) or ``Dop853DenseOutput`` at the fraction x of the step."""
    if method == 0:
        for i in range(6):
            acc = 0.0
            p = 1.0
            for j in range(Q.shape[1]):
                p *= x
                acc += Q[i, j] * p
            y[i] = y_old[i] + h_dense * acc
    else:
        for i in range(6):
            acc = 0.0
            for n in range(F.shape[0]):
                acc += F[F.shape[0] - 1 - n, i]
                acc *= x if n % 2 == 0 else 1.0 - x
            y[i] = acc + y_old[i]


@njit(cache=True)
def _sample(t, y, ip, fp, thr, is_last, acc, w):
    """The errors of E at one sample (``sample_signals`` and ``Result.metrics``), into acc."""
    R, _, _, _, _ = _rotation(y)
    reference(t, ip, fp, w, 6)
    for i in range(3):
        w[i] = y[i] + R[3 * i] * fp[6] + R[3 * i + 1] * fp[7] + R[3 * i + 2] * fp[8]
    if ip[4]:
        s = 0.0
        for i in range(3):
            e = w[6 + i] - w[i]
            s += e * e
        v = math.sqrt(s)
        acc[0] = v
        if t >= thr and not v <= acc[1]:
            acc[1] = v
    if ip[5]:
        for i in range(3):
            e = w[9 + i] - y[3 + i]
            e = abs((e + math.pi) % TWO_PI - math.pi)
            acc[2 + 2 * i] = e
            if t >= thr and not e <= acc[3 + 2 * i]:
                acc[3 + 2 * i] = e
    if is_last:
        acc[8], acc[9], acc[10] = w[0], w[1], w[2]


@njit(cache=True, inline="always")
def _stage(t, y, h, K, A, C, s, ip, fp, tmp, w):
    """Stage s of ``rk_step``: ``K[s] = f(t + C[s] h, y + h sum_j A[s, j] K[j])``."""
    for i in range(6):
        dy = 0.0
        for j in range(s):
            dy += K[j, i] * A[s, j]
        tmp[i] = y[i] + dy * h
    rhs(t + C[s] * h, tmp, ip, fp, K[s], w)


@njit(cache=True)
def integrate_one(x0, ip, fp, rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out):
    """``integrate`` (SciPy's RK45 or DOP853 stepping, as solve_ivp) and the metrics of the samples."""
    t_final, rtol, atol, max_step, dt = fp[59], fp[60], fp[61], fp[62], fp[63]
    method, max_steps = ip[24], ip[25]
    if method == 0:
        ns, err_order = 6, 4
        A, B, C = rkA, rkB, rkC
    else:
        ns, err_order = 12, 7
        A, B, C = dA, dB, dC
    K = np.zeros((16, 6))
    y = x0.copy()
    t = 0.0
    f = np.empty(6)
    w = np.empty(48)
    rhs(t, y, ip, fp, f, w)
    nfev = 1
    # select_initial_step
    scale = atol + np.abs(y) * rtol
    d0, d1 = _rms(y / scale), _rms(f / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_final)
    f1 = np.empty(6)
    rhs(t + h0, y + h0 * f, ip, fp, f1, w)
    nfev += 1
    d2 = _rms((f1 - f) / scale) / h0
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
    acc = np.full(11, np.nan)
    acc[1] = -np.inf
    acc[3] = acc[5] = acc[7] = -np.inf
    next_sample = 0
    steps = 0
    status = 0
    y_new = np.empty(6)
    f_new = np.empty(6)
    ys = np.empty(6)
    Q = np.empty((6, 4))
    F = np.empty((7, 6))
    tmp = np.empty(6)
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
            K[0] = f
            for s in range(1, ns):
                _stage(t, y, h, K, A, C, s, ip, fp, tmp, w)
            for i in range(6):
                dy = 0.0
                for j in range(ns):
                    dy += K[j, i] * B[j]
                y_new[i] = y[i] + h * dy
            rhs(t + h, y_new, ip, fp, f_new, w)
            nfev += ns
            K[ns] = f_new
            if method == 0:
                s2 = 0.0
                for i in range(6):
                    e = 0.0
                    for j in range(ns + 1):
                        e += K[j, i] * rkE[j]
                    e = e * h / (atol + max(abs(y[i]), abs(y_new[i])) * rtol)
                    s2 += e * e
                error_norm = math.sqrt(s2) / math.sqrt(6.0)
            else:
                e5s, e3s = 0.0, 0.0
                for i in range(6):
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
                    error_norm = abs(h) * e5s / math.sqrt((e5s + 0.01 * e3s) * 6)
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
            for i in range(6):
                for c in range(4):
                    v = 0.0
                    for j in range(ns + 1):
                        v += K[j, i] * rkP[j, c]
                    Q[i, c] = v
        else:
            for s in range(ns + 1, 16):
                _stage(t, y, h, K, dA, dC, s, ip, fp, tmp, w)
            nfev += 3
            for i in range(6):
                dly = y_new[i] - y[i]
                F[0, i] = dly
                F[1, i] = h * K[0, i] - dly
                F[2, i] = 2 * dly - h * (f_new[i] + K[0, i])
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
        for i in range(6):
            y[i] = y_new[i]
            f[i] = f_new[i]
        if abs(y[4]) >= pitch_limit:
            status = 1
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
    for r in prange(x0.shape[0]):
        integrate_one(x0[r], ip[r], fp[r], rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out[r])
