"""Numba code of :mod:`auvtrack.sweeps.kernel`: the kinematic closed loop and the metrics of a sample.

Each function is a Python one of the library, named in its docstring, compiled: its equations are the
library's statements (the law, J1 and its products, the spiral and the attitudes' rates), called here.

The law is the library's statement :func:`auvtrack.kinematics.velocities.block_law`, compiled here for
one run whose parameters are the column b of the block's transposed parameters P (N_FP rows of BLOCK, flat);
:func:`kinematic_block` evaluates it for every run of a block. When only E's
position is controlled (the attitude reference, whose ``atan2`` the compiler
cannot vectorise, is not needed) and every angle is below 1e5 rad, that loop
is branch-free and runs on the vector lanes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from auvtrack.kinematics import products, rotations, velocities
from auvtrack.references import attitudes, paths, waypoints
from auvtrack.simulation.compiled import into_vectorised, statement
from auvtrack.sweeps._trig_numba import sincos_small
from auvtrack.sweeps._water_numba import PLANT_WATER, water_at

j1_entries = statement(rotations.j1_entries)
rotate = statement(products.rotate)
rotate_back = statement(products.rotate_back)
euler_rates = statement(products.euler_rates)
point = statement(products.point)
block_law = velocities.block_law
spiral_at = statement(paths.spiral_at)
look_at_rate = statement(attitudes.look_at_rate)
tangent_rate = statement(attitudes.tangent_rate)
heading_rate = statement(attitudes.heading_rate)
jet_at = waypoints.jet_at
#: ip entries of a waypoint path: where its packed spline starts in fp, and its number of pieces.
SPLINE_AT, PIECES = 35, 36
#: ip[KIND]: 0 kinematic, 1 dynamic (thrusters), 2 a vehicle steered by fins.
KIND = 26
#: fp[HOLD]: the rate of a sampled controller (Hz, ``controller.rate``), 0 for a continuous one.
HOLD = 19
#: ip[1] of the lecture program's reference as printed; ip[PRINTED]: its law's J2^T for J2^-1 (``as_printed``)
LECTURE_PROGRAM, PRINTED = 3, 34

TWO_PI = 2.0 * math.pi
_AT0 = np.int64(0)  # typed, not a literal: a literal argument compiles a callee once per value
#: Runs in a block: the row length of the transposed parameters P (N_FP * BLOCK,), a constant so that
#: all the law's reads of P are one range for the vectoriser's alias checks.
BLOCK = 32


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def _sc(x, exact):
    """The C library's sine and cosine (Python's), or the branch-free :func:`~._trig_numba.sincos_small` (within
    an ulp of them, |x| < 1e5 known) that the vectorised loop takes when ``exact`` is False."""
    return (math.sin(x), math.cos(x)) if exact else sincos_small(x)


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def _spiral(t, r, om, cx, cy, cz, c, exact):
    """``Spiral.__call__``: the library's statement :func:`~auvtrack.references.paths.spiral_at` with the
    kernel's sine and cosine; position, velocity and acceleration (m, m/s, m/s^2), three 3-tuples."""
    s, co = _sc(om * t, exact)
    return spiral_at(s, co, t, r, om, cx, cy, cz, c)


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def _attitude(kind, p, d, a, g0, g1, g2):
    """The attitude of ``Reference.__call__`` and its rate (rad, rad/s; two 3-tuples) on the path (p, d, a).

    kind: LookAt (0, at the point g), Tangent (1) or Fixed (2, the angles g); the rates are the library's
    statements (:mod:`auvtrack.references.attitudes`).
    """
    if kind == 2:
        return (g0, g1, g2), (0.0, 0.0, 0.0)
    psi = math.atan2(d[1], d[0])
    dpsi = heading_rate(d[0], d[1], a[0], a[1])
    if kind == 0:
        rx, ry, dz = p[0] - g0, p[1] - g1, p[2] - g2
        rho = math.sqrt(rx * rx + ry * ry)
        return (math.atan2(rho, dz), 0.0, psi), (look_at_rate(rx, ry, dz, rho, d[0], d[1], d[2]), 0.0, dpsi)
    h = math.sqrt(d[0] * d[0] + d[1] * d[1])
    return (0.0, math.atan2(-d[2], h), psi), (0.0, tangent_rate(d[0], d[1], d[2], h, a[0], a[1], a[2]), dpsi)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _printed_reference(t, fp, w, o):
    """``LectureProgramSpiral.__call__``: the spiral's position looking at fp[20:23] with psi = omega t, and the
    printed derivatives (``dxr = r cos(w t)``, ``dphir = 1 / (1 + phir^2)``: wrong, as the lecture prints them)."""
    r, om, climb = fp[12], fp[13], fp[17]
    wt = om * t
    sn, cs = math.sin(wt), math.cos(wt)
    x, y, z = fp[14] + r * sn, fp[15] - r * cs, fp[16] + climb * t
    rho = math.sqrt((x - fp[20]) ** 2.0 + (y - fp[21]) ** 2.0)
    phi = math.atan2(rho, z - fp[22])
    w[o], w[o + 1], w[o + 2], w[o + 3], w[o + 4], w[o + 5] = x, y, z, phi, 0.0, wt
    w[o + 6], w[o + 7], w[o + 8] = r * cs, r * sn, climb
    w[o + 9], w[o + 10], w[o + 11] = 1.0 / (1.0 + phi * phi), 0.0, om
    w[o + 12], w[o + 13], w[o + 14] = 0.0, 0.0, 0.0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart (inlining it tripled the compile time)
def reference(t, ip, fp, w, o):
    """``Reference.__call__`` for Spiral (ip[0] = 0) or Waypoints (1) with LookAt (0), Tangent (1) or Fixed (2) (ip[1]):
    eta_d, deta_d into w[o:o+12].

    The path's acceleration (``Spiral.__call__``'s third value) goes into w[o+12:o+15].

    The attitude is computed only when the angles are controlled (ip[5]). ip[1] = 3: the lecture program's
    ``ref_traj`` as printed (:class:`~auvtrack.references.lecture.LectureProgramSpiral`, errata bugs 2-3).
    """
    if ip[1] == LECTURE_PROGRAM:
        _printed_reference(t, fp, w, o)
        return
    if ip[0] == 1:  # waypoints: the packed spline's jet (Waypoints.jet)
        j = jet_at(fp, ip[SPLINE_AT], ip[PIECES], t)
        p, d, a = (j[0], j[1], j[2]), (j[3], j[4], j[5]), (j[6], j[7], j[8])
    else:  # with the C library's sine and cosine (Python's): the vehicles' right-hand sides are Python's to the bit
        wt = fp[13] * t
        p, d, a = spiral_at(math.sin(wt), math.cos(wt), t, fp[12], fp[13], fp[14], fp[15], fp[16], fp[17])
    for i in range(3):
        w[o + i], w[o + 6 + i], w[o + 12 + i] = p[i], d[i], a[i]
    if not ip[5]:  # angles not controlled: the law and the metrics read only the position
        return
    ang, rate = _attitude(ip[1], p, d, a, fp[20], fp[21], fp[22])
    for i in range(3):
        w[o + 3 + i], w[o + 9 + i] = ang[i], rate[i]


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def _j1(phi, theta, psi, exact):
    """``j1_entries`` of the angles (three rows of three) and cos/sin of phi and theta."""
    sf, cf = _sc(phi, exact)
    st, ct = _sc(theta, exact)
    sp, cp = _sc(psi, exact)
    return j1_entries(cf, sf, ct, st, cp, sp), cf, sf, ct, st


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart (inlining it tripled the compile time)
def _rotation(x):
    """``j1_entries`` of the pose x (three rows of three) and cos/sin of phi and theta."""
    return _j1(x[3], x[4], x[5], True)


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def _law(t, x0, x1, x2, x3, x4, x5, P, b, has_pos, has_ang, printed, exact, v0, v1, v2, eta_d, deta_d):
    """``ClosedLoop.__call__`` of the kinematic plant and ``KinematicController._law`` (block case).

    d/dt of the CG pose (a 6-tuple) at time t (s) and pose x (m, rad), for the run whose packed
    parameters are P[b + (:) * BLOCK], on the reference eta_d and its rate deta_d (6-tuples): the
    library's statement of eq. (37) (:func:`auvtrack.kinematics.velocities.block_law`; ``printed``: the
    lecture program's J2^T) and eq. (10), in the current (v0, v1, v2) (inertial NED, m/s: the constant
    one, or the water at O) that the plant drifts in and the law knows.
    """
    R, cf, sf, ct, st = _j1(x3, x4, x5, exact)
    c0, c1, c2 = rotate_back(R, v0, v1, v2)  # the current, J1^T v_c
    n, _ = block_law(P, b, BLOCK, R, cf, sf, ct, st, x0, x1, x2, x3, x4, x5, eta_d, deta_d,
                     c0, c1, c2, 0.0, 0.0, 0.0, has_pos, has_ang, printed, False)
    v0, v1, v2 = rotate(R, n[0], n[1], n[2])  # eq. (10)
    a0, a1, a2 = euler_rates(cf, sf, ct, st, n[3], n[4], n[5])
    return (v0, v1, v2, a0, a1, a2)


@njit(cache=True, error_model="numpy")
def vectorised(ip):
    """Whether the kinematic block's law runs on the vector lanes for the structure ip: E's position alone, on
    a spiral, in a constant current. Otherwise it runs run by run, and the integrator sums as SciPy does."""
    return ip[KIND] == 0 and ip[4] != 0 and ip[5] == 0 and ip[0] == 0 and ip[PLANT_WATER] == 0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def kinematic_block(ts, Z, ip, P, K, s, S, D, fp):
    """K[s, :, b] = the closed loop's d/dt of the pose at (ts[b], Z[:, b]) for every run b of a block.

    ts (nb,) s; Z (6, nb) CG poses (m, rad); ip the block's structure (N_IP,); P (N_FP * BLOCK,) the
    runs' packed parameters, transposed (row k, run b at k * BLOCK + b); K (16, 6, nb); nb <= BLOCK;
    S (7 * BLOCK,), D (6 * BLOCK,) scratch; fp (nb, width) the runs' packed rows, whose water
    (``ip[PLANT_WATER]`` > 0: :mod:`._water_numba`) is evaluated at O run by run.

    The vectorised loop reads rows of S (pose, t) and P and writes rows of D (the derivatives): three
    arrays, rows a constant apart, so that the compiler's alias checks stay few.
    """
    nb = Z.shape[1]
    has_pos, has_ang = ip[4] != 0, ip[5] != 0
    small = True  # the branch-free sine's range
    for b in range(nb):
        phase = P[b + 13 * BLOCK] * ts[b]  # the spiral's omega t
        if not (abs(Z[3, b]) < 1e5 and abs(Z[4, b]) < 1e5 and abs(Z[5, b]) < 1e5 and abs(phase) < 1e5):
            small = False
    wet = ip[PLANT_WATER]
    if not (small and vectorised(ip)):
        for b in range(nb):
            v0, v1, v2 = P[b + 9 * BLOCK], P[b + 10 * BLOCK], P[b + 11 * BLOCK]
            if wet != 0:
                e = water_at(fp[b], wet, ts[b], Z[0, b], Z[1, b], Z[2, b])
                v0, v1, v2 = e[0], e[1], e[2]
            K[s, 0, b], K[s, 1, b], K[s, 2, b], K[s, 3, b], K[s, 4, b], K[s, 5, b] = _law_exact(
                ts[b], Z[0, b], Z[1, b], Z[2, b], Z[3, b], Z[4, b], Z[5, b], P, b, has_pos, has_ang, v0, v1, v2,
                ip, fp[b], S)
        return
    for i in range(6):
        for b in range(nb):
            S[b + i * BLOCK] = Z[i, b]
    for b in range(nb):
        S[b + 6 * BLOCK] = ts[b]
    for b in range(nb):  # branch-free: vectorised
        t = S[b + 6 * BLOCK]
        p, d, a = _spiral(t, P[b + 12 * BLOCK], P[b + 13 * BLOCK], P[b + 14 * BLOCK], P[b + 15 * BLOCK],
                          P[b + 16 * BLOCK], P[b + 17 * BLOCK], False)
        f = _law(t, S[b], S[b + BLOCK], S[b + 2 * BLOCK], S[b + 3 * BLOCK], S[b + 4 * BLOCK], S[b + 5 * BLOCK], P, b,
                 True, False, False, False, P[b + 9 * BLOCK], P[b + 10 * BLOCK], P[b + 11 * BLOCK],
                 (p[0], p[1], p[2], 0.0, 0.0, 0.0), (d[0], d[1], d[2], 0.0, 0.0, 0.0))
        for i in range(6):
            D[b + i * BLOCK] = f[i]
    for i in range(6):
        for b in range(nb):
            K[s, i, b] = D[b + i * BLOCK]


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart: one inlined copy
def _law_exact(t, x0, x1, x2, x3, x4, x5, P, b, has_pos, has_ang, v0, v1, v2, ip, f, w):
    """:func:`_law` run by run, with the C library's sine and cosine: any controlled outputs and angles, moving
    water, a waypoint path, the lecture program as printed; the reference is :func:`reference`'s, of the run's
    packed row f (w: scratch for it)."""
    reference(t, ip, f, w, _AT0)
    eta_d = (w[0], w[1], w[2], w[3], w[4], w[5])
    deta_d = (w[6], w[7], w[8], w[9], w[10], w[11])
    return _law(t, x0, x1, x2, x3, x4, x5, P, b, has_pos, has_ang, ip[PRINTED] != 0, True, v0, v1, v2, eta_d, deta_d)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _sample(t, y, ip, fp, thr, acc, w, hist, k):
    """The errors of E at sample k, time t (``sample_signals`` and ``Result.metrics``), into acc.

    acc: final and running maximum over t >= thr of the position error (m) [0:2] and of each angle's
    (rad) [2:8], E's position [8:11], the sample's time [11]. The errors of the samples before thr go
    to hist[k] (position, phi, theta, psi), while it has room: a run that stops early (gimbal lock) has
    a shorter run's threshold.
    """
    R, _, _, _, _ = _rotation(y)
    reference(t, ip, fp, w, np.int64(6))
    w[0], w[1], w[2] = point(R, y[0], y[1], y[2], fp[6], fp[7], fp[8])  # E (eq. 5)
    before = t < thr and k < hist.shape[0]
    if ip[4]:
        s = 0.0
        for i in range(3):
            e = w[6 + i] - w[i]
            s += e * e
        v = math.sqrt(s)
        acc[0] = v
        if t >= thr and not v <= acc[1]:
            acc[1] = v
        if before:
            hist[k, 0] = v
    if ip[5]:
        for i in range(3):
            e = w[9 + i] - y[3 + i]
            e = abs((e + math.pi) % TWO_PI - math.pi)
            acc[2 + 2 * i] = e
            if t >= thr and not e <= acc[3 + 2 * i]:
                acc[3 + 2 * i] = e
            if before:
                hist[k, 1 + i] = e
    acc[8], acc[9], acc[10], acc[11] = w[0], w[1], w[2], t


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def kinematic_sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb):
    """The kinematic kind's ``sample`` (:mod:`._kinds_numba`): :func:`_sample` of sample k at ts of the state ys."""
    _sample(ts, ys, ip, fp, thr, acc, w, hist, k)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def column(Z, b, xb, state):
    """xb (nx,) = ``state`` (nx,), or Z[:, b] when it is empty: the state a vehicle kind's function is evaluated
    at (:mod:`._kinds_numba`)."""
    for i in range(xb.shape[0]):
        xb[i] = state[i] if state.shape[0] else Z[i, b]


@njit(cache=True, error_model="numpy")
def _shorter_tail(acc, hist, dt, n):
    """The maxima over the last 90 % of a run stopped after n samples: with the samples before the full
    run's threshold (kept in hist) that are past the shorter run's, 0.1 (n - 1) dt."""
    thr = 0.1 * (n - 1) * dt
    for k in range(min(n, hist.shape[0])):
        if k * dt >= thr:
            for j in range(4):
                v = hist[k, j]
                if v == v and not v <= acc[1 + 2 * j]:  # NaN: not controlled
                    acc[1 + 2 * j] = v
