"""Numba code of :mod:`auvtrack.sweeps.dynamic_kernel`: the dynamic closed loop of one run.

The equations of :class:`~auvtrack.simulation.dynamic_loop.DynamicLoop` with a
:class:`~auvtrack.dynamics.plant.DynamicPlant`, the computed-torque law
(:class:`~auvtrack.dynamics.stages.VelocityStage`, i.e.
:func:`~auvtrack.dynamics.computed_torque.kinematic_law_rate` and
:class:`~auvtrack.dynamics.computed_torque.ComputedTorque`) and the pseudo-inverse step
of the allocation (:class:`~auvtrack.dynamics.stages.AllocationStage`), for
E's position controlled (x, y, z) on a spiral in a constant current. The model
terms are the statements of :mod:`auvtrack.vehicles.forces`, compiled here with the
matrices read from ``fp``. Tests hold it to the Python right-hand side to
1e-10 on random states.

Packed parameters (:func:`auvtrack.sweeps.dynamic_kernel.pack`): ``fp`` as the
kinematic kernel's for the law (gains [0:6], r_E [6:9], current [9:12], path
[12:19], simulation [59:64]), K_v [23:29], then the plant's model at
``PLANT``, the controller's at ``CONTROL`` (each M, M^-1, D_lin, D_quad as 36
row-major numbers, W - B, W r_g - B r_b), the force basis G (6 x 6, k columns
used) at ``BASIS``, the pseudo-inverse (8 x 6), B (6 x 8) and the thrust
limits (8 + 8) at ``ALLOC``. ``ip``: k [2], controlled [6:12], unactuated
[12:18], thrusters [27], actuated [28:34].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from auvtrack.kinematics import products
from auvtrack.simulation.compiled import statement
from auvtrack.sweeps._kernel_numba import _rotation, euler_rates, reference, rotate, rotate_back
from auvtrack.sweeps._trig_numba import sincos
from auvtrack.vehicles.forces import forces

body_current_rate = statement(products.body_current_rate)

PLANT, CONTROL, BASIS, ALLOC = 64, 212, 360, 396
N_FP = 508
MAX_THRUSTERS = 8
#: Scratch space: reference [0:15], bias [20:26], tau [26:32], f [32:40], tau applied [40:46],
#: N [64:100], N_dot [100:136], A^-1 / (L M^-1 G)^-1 [136:172], Gauss-Jordan [172:244],
#: law vectors [250:300], L M^-1 [300:336], L M^-1 G [336:372], coupling [372:408].
_N, _ND, _INV, _GJ, _V, _LM, _LMG, _CPL = 64, 100, 136, 172, 250, 300, 336, 372


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def model_forces(fp, o, x, out, oo):
    """``VehicleModel.forces_list(eta, nu_r)`` with x = (eta, nu_r, ...): C nu_r + D nu_r + g into out[oo:oo+6].

    The statement :func:`auvtrack.vehicles.forces.forces`, with the kernels' own sine and cosine.
    """
    sf, cf = sincos(x[3])
    st, ct = sincos(x[4])
    f = forces(fp, o, cf, sf, ct, st, x[6], x[7], x[8], x[9], x[10], x[11])
    for i in range(6):
        out[oo + i] = f[i]


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _invert(w, a, k, inv):
    """Inverse of the k x k matrix at w[a:] (row stride 6) into w[inv:] (stride 6), Gauss-Jordan with pivoting.

    Returns False when it is singular.
    """
    g = _GJ
    for i in range(k):
        for j in range(k):
            w[g + 12 * i + j] = w[a + 6 * i + j]
            w[g + 12 * i + k + j] = 1.0 if i == j else 0.0
    for col in range(k):
        piv, best = col, abs(w[g + 12 * col + col])
        for i in range(col + 1, k):
            if abs(w[g + 12 * i + col]) > best:
                piv, best = i, abs(w[g + 12 * i + col])
        if best == 0.0:
            return False
        if piv != col:
            for j in range(2 * k):
                w[g + 12 * col + j], w[g + 12 * piv + j] = w[g + 12 * piv + j], w[g + 12 * col + j]
        d = 1.0 / w[g + 12 * col + col]
        for j in range(2 * k):
            w[g + 12 * col + j] *= d
        for i in range(k):
            f = w[g + 12 * i + col]
            if i != col and f != 0.0:
                for j in range(2 * k):
                    w[g + 12 * i + j] -= f * w[g + 12 * col + j]
    for i in range(k):
        for j in range(k):
            w[inv + 6 * i + j] = w[g + 12 * i + k + j]
    return True


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def law(t, x, ip, fp, w):
    """``VelocityStage.__call__``: tau (body axes, N, N m) into w[26:32] for the state x (eta, nu_r).

    Eq. (37-38), their rate (D2) and the computed torque (D3) for E's position
    controlled, as :func:`~auvtrack.dynamics.computed_torque.kinematic_law_rate` and
    :class:`~auvtrack.dynamics.computed_torque.ComputedTorque`. Returns False when A or
    L M^-1 G is singular.
    """
    R, cf, sf, ct, st = _rotation(x)
    p, q, r = x[9], x[10], x[11]
    vx, vy, vz = fp[9], fp[10], fp[11]
    ex, ey, ez = fp[6], fp[7], fp[8]
    reference(t, ip, fp, w, np.int64(0))  # eta_d [0:6], deta_d [6:12], path acceleration [12:15]
    model_forces(fp, np.int64(CONTROL), x, w, np.int64(20))  # bias of the controller's model (int64: one compilation)
    V = _V
    # nu_c1 = J1^T v_c [V:V+3]; nu over ground [V+3:V+9]; -omega x nu_c1 [V+9:V+12]
    c0, c1, c2 = rotate_back(R, vx, vy, vz)
    w[V], w[V + 1], w[V + 2] = c0, c1, c2
    for j in range(6):
        w[V + 3 + j] = x[6 + j] + (w[V + j] if j < 3 else 0.0)
    w[V + 9], w[V + 10], w[V + 11] = body_current_rate(p, q, r, c0, c1, c2, 0.0, 0.0, 0.0)  # constant current
    k, m = ip[2], ip[3]
    for n in range(k):
        i = ip[6 + n]
        r0, r1, r2 = R[i]
        # row i of P = J S: (R, -R S(r_E)); of P_dot: (R S(omega), -R S(omega) S(r_E))
        o0, o1, o2 = r1 * r - r2 * q, r2 * p - r0 * r, r0 * q - r1 * p
        row = (r0, r1, r2, -(r1 * ez - r2 * ey), -(r2 * ex - r0 * ez), -(r0 * ey - r1 * ex))
        drow = (o0, o1, o2, -(o1 * ez - o2 * ey), -(o2 * ex - o0 * ez), -(o0 * ey - o1 * ex))
        pn = 0.0
        for j in range(6):
            w[_N + 6 * n + j] = row[j]
            w[_ND + 6 * n + j] = drow[j]
            pn += row[j] * w[V + 3 + j]
        e = w[i] - (x[i] + r0 * ex + r1 * ey + r2 * ez)
        lam = fp[n]
        w[V + 12 + n] = w[6 + i] + lam * e  # w of eq. (37)
        w[V + 18 + n] = w[12 + i] + lam * (w[6 + i] - pn)  # its rate
        for a in range(k):
            w[_LMG + 6 * n + a] = row[ip[28 + a]]  # A, held in the L M^-1 G block for now
    if not _invert(w, _LMG, k, _INV):
        return False
    # resid = w - B V_u; V_adt = A^-1 resid; nu_hat; B_u = -A^-1 B
    for n in range(k):
        s = w[V + 12 + n]
        for b in range(m):
            s -= w[_N + 6 * n + ip[12 + b]] * w[V + 3 + ip[12 + b]]
        w[V + 24 + n] = s
    for n in range(k):
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 24 + a]
        w[V + 30 + n] = s  # V_adt
        for b in range(m):
            s2 = 0.0
            for a in range(k):
                s2 += w[_INV + 6 * n + a] * w[_N + 6 * a + ip[12 + b]]
            w[_CPL + 6 * n + b] = -s2
    for j in range(6):
        w[V + 36 + j] = w[V + 3 + j]
    for n in range(k):
        w[V + 36 + ip[28 + n]] = w[V + 30 + n]
    # drift a = A^-1 (w_dot - N_dot nu_hat - B nu_c_dot[hu]) - nu_c_dot[ha]; rhs of (D3)
    for n in range(k):
        s = w[V + 18 + n]
        for j in range(6):
            s -= w[_ND + 6 * n + j] * w[V + 36 + j]
        for b in range(m):
            jb = ip[12 + b]
            s -= w[_N + 6 * n + jb] * (w[V + 9 + jb] if jb < 3 else 0.0)
        w[V + 24 + n] = s
    for n in range(k):
        ja = ip[28 + n]
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 24 + a]
        drift = s - (w[V + 9 + ja] if ja < 3 else 0.0)
        v_adr = w[V + 30 + n] - (w[V + ja] if ja < 3 else 0.0)
        total = drift + fp[23 + n] * (v_adr - x[6 + ja])
        for i in range(6):  # L M^-1 = M^-1[ha] - B_u M^-1[hu] (controller's model)
            lm = fp[CONTROL + 36 + 6 * ja + i]
            for b in range(m):
                lm -= w[_CPL + 6 * n + b] * fp[CONTROL + 36 + 6 * ip[12 + b] + i]
            w[_LM + 6 * n + i] = lm
            total += lm * w[20 + i]
        w[V + 42 + n] = total
    for n in range(k):
        for a in range(k):
            s = 0.0
            for i in range(6):
                s += w[_LM + 6 * n + i] * fp[BASIS + 6 * i + a]
            w[_LMG + 6 * n + a] = s
    if not _invert(w, _LMG, k, _INV):
        return False
    for n in range(k):
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 42 + a]
        w[V + 30 + n] = s  # w_f
    for i in range(6):
        s = 0.0
        for a in range(k):
            s += fp[BASIS + 6 * i + a] * w[V + 30 + a]
        w[26 + i] = s
    return True


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def dynamic_rhs(t, x, ip, fp, out, row, w):
    """``DynamicLoop.__call__``: d/dt of (eta, nu_r), shape (12,), into out[row].

    Thrusts are the pseudo-inverse allocation of the law's tau; when one leaves
    its limits (the allocator would then solve a QP) or the law is singular,
    w[-1] is set and the run must be re-made by ``simulate``.
    """
    if not law(t, x, ip, fp, w):
        w[w.shape[0] - 1] = 1.0
    nt = ip[27]
    a = ALLOC
    for j in range(nt):
        f = 0.0
        for i in range(6):
            f += fp[a + 6 * j + i] * w[26 + i]
        if not (fp[a + 96 + j] <= f <= fp[a + 104 + j]):
            w[w.shape[0] - 1] = 1.0
        w[32 + j] = f
    for i in range(6):
        s = 0.0
        for j in range(nt):
            s += fp[a + 48 + MAX_THRUSTERS * i + j] * w[32 + j]
        w[40 + i] = s
    model_forces(fp, np.int64(PLANT), x, w, np.int64(46))
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += fp[PLANT + 36 + 6 * i + j] * (w[40 + j] - w[46 + j])
        out[row, 6 + i] = acc
    R, cf, sf, ct, st = _rotation(x)
    u, v, ww, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    v0, v1, v2 = rotate(R, u, v, ww)  # eq. (10), over ground: J1 nu_r1 + v_c
    out[row, 0], out[row, 1], out[row, 2] = v0 + fp[9], v1 + fp[10], v2 + fp[11]
    out[row, 3], out[row, 4], out[row, 5] = euler_rates(cf, sf, ct, st, p, q, r)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def thrust_fraction(t, x, ip, fp, w, out):
    """The largest thrust at (t, x) as a fraction of its limit, ``max(f / max_thrust, f / min_thrust)``
    over the thrusters with finite limits (``Result.thrust``), or NaN when none has; out (1, 12) scratch.

    Through :func:`dynamic_rhs`: a thrust outside its limits sets w[-1], as in the integration.
    """
    dynamic_rhs(t, x, ip, fp, out, 0, w)
    peak = np.nan
    for j in range(ip[27]):
        lo, hi, f = fp[ALLOC + 96 + j], fp[ALLOC + 104 + j], w[32 + j]
        if math.isfinite(lo) and math.isfinite(hi):
            v = max(f / hi if hi != 0 else 0.0, f / lo if lo != 0 else 0.0)
            if not v <= peak:
                peak = v
    return peak
