"""Numba code of :mod:`auvtrack.sweeps.kernel`: the kinematic closed loop and the metrics of a sample.

Each function mirrors a Python one, named in its docstring; keep them in step.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ._trig_numba import sincos

TWO_PI = 2.0 * math.pi


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # compiled apart (inlining it tripled the compile time)
def reference(t, ip, fp, w, o):
    """``Reference.__call__`` for Spiral with LookAt (0), Tangent (1) or Fixed (2): eta_d, deta_d into w[o:o+12].

    The path's acceleration (``Spiral.__call__``'s third value) goes into w[o+12:o+15].

    The attitude is computed only when the angles are controlled (ip[5]).
    """
    r, om, cx, cy, cz, c = fp[12], fp[13], fp[14], fp[15], fp[16], fp[17]
    s, co = sincos(om * t)
    p0, p1, p2 = cx + r * s, cy - r * co, cz + c * t
    d0, d1, d2 = r * om * co, r * om * s, c
    a0, a1, a2 = -r * om * om * s, r * om * om * co, 0.0
    w[o], w[o + 1], w[o + 2] = p0, p1, p2
    w[o + 6], w[o + 7], w[o + 8] = d0, d1, d2
    w[o + 12], w[o + 13], w[o + 14] = a0, a1, a2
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


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # compiled apart (inlining it tripled the compile time)
def _rotation(x):
    """``j1_entries`` of the pose x, row-major, and cos/sin of phi and theta."""
    sf, cf = sincos(x[3])
    st, ct = sincos(x[4])
    sp, cp = sincos(x[5])
    R = (cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,
         sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,
         -st, ct * sf, ct * cf)
    return R, cf, sf, ct, st


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # compiled apart (inlining it tripled the compile time)
def rhs(t, x, ip, fp, out, row, w):
    """``ClosedLoop.__call__`` of the kinematic plant and ``KinematicController._law`` (block case, constant current).

    ``w`` is scratch space, shape (48,) at least: eta_E [0:6], eta_d, deta_d [6:18], u [18:24],
    (J^-1 u, V_u) [24:30].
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
    out[row, 0] = r00 * uu + r01 * vv + r02 * ww
    out[row, 1] = r10 * uu + r11 * vv + r12 * ww
    out[row, 2] = r20 * uu + r21 * vv + r22 * ww
    a = sf * q + cf * r
    out[row, 3] = p + a * st / ct
    out[row, 4] = cf * q - sf * r
    out[row, 5] = a / ct


@njit(cache=True, _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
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


