"""Numba code of SciPy's RK45 and DOP853 stepping (as ``solve_ivp``) for the compiled kernels of sweeps.

One integrator for every closed loop: ``ip[KIND]`` picks the right-hand side,
kinematic (:mod:`._kernel_numba`, 6 states), dynamic with thrusters (:mod:`._dynamic_numba`,
12 states and the lagged thrusters) or a vehicle steered by fins (:mod:`._fin_numba`, 15 states); the
metrics of the samples are those of :func:`._kernel_numba._sample`.

The runs of a block advance in lockstep, each with its own time, step size,
acceptance and samples, exactly as each would alone: at every attempt all the
block's live runs make the same stage, so the stage sums, the error norms and
the dense-output coefficients are loops over runs on contiguous memory, which
the compiler vectorises. (A run alone spends most of its time in those short
sums' serial chains.) The runs of a block share their ``ip`` (method, kind,
structure: :func:`~auvtrack.sweeps.kernel.integrate_batch` groups them so).
Every block whose law is evaluated run by run (the vehicles', and the kinematic law except where it runs
on the vector lanes: :func:`._kernel_numba.vectorised`) sums each run's stages, error norm and dense output
through SciPy's own BLAS calls instead (:mod:`._exact_numba`), so that it takes SciPy's steps to the
last digit; a plant's stops are held as ``integrate`` holds them (:mod:`._stops_numba`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from auvtrack.sweeps import _exact_numba as exact
from auvtrack.sweeps import _kinds_numba as kinds
from auvtrack.sweeps._kernel_numba import BLOCK, HOLD, KIND, _shorter_tail, vectorised
from auvtrack.sweeps._run_numba import (
    _ACC,
    _NEXT,
    _NFEV,
    _NSAMP,
    _REJ,
    _STATUS,
    _STEPS,
    _TB,
    FLAG,
    W_SIZE,
    _held_time,
)
from auvtrack.sweeps._start_numba import _ACCEPTED, _LIVE, _fresh_solver, _initial, _next_interval, _stage
from auvtrack.sweeps._steps_numba import (
    _ERR,
    _H,
    _HABS,
    _MIN,
    _T,
    _TNEW,
    _combine,
    _dense,
    _error_norms,
)
from auvtrack.sweeps._stops_numba import STOPS, clip, project

__all__ = ["integrate_batch", "integrate_block", "tableaux", "W_SIZE", "FLAG", "KIND"]


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _dense_at(method, x, Y, b, h, Q, F, Qr, ys, V):
    """Run b's dense output at the fraction x of its step h into ys: RK45 with SciPy's sums through its BLAS call
    (:func:`._exact_numba.dense_rk`, Qr filled), else :func:`._steps_numba._dense`."""
    if method == 0 and Qr.shape[0]:
        exact.dense_rk(x, Qr, b, h, Y, ys, V)
    else:
        _dense(method, x, Y, b, h, Q, F, ys)



@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _advance(block, run, hold, sample, b, method, ns, ip, fp, pitch_limit, K, Y, YN, Z, Q, F, sf, si, w, acc, ys,
             hist, xb, kb, Kr, Qr, V):
    """Run b's accepted step: its samples, then t, y, f <- the step's end; 1 when the run ends there.

    At gimbal lock (|theta| >= pitch_limit at the step's end) the run stops where theta reaches the
    limit on the dense output, as ``integrate`` does (acc[12]); its metrics are those of the samples
    up to there, with that shorter run's threshold of the last 90 %. A dynamic run's samples also give
    its thrusts' peak fraction of their limits (acc[14]) and a fin vehicle's the time saturated (acc[15]).
    A step that ends past a stop is projected onto it, and a fresh solver starts there (``integrate``).
    """
    nx = Y.shape[0]
    t, t_new = sf[_T, b], sf[_TNEW, b]
    t_final, dt = fp[59], fp[63]
    n_samples = si[_NSAMP, b]
    thr = 0.1 * min((n_samples - 1) * dt, t_final)
    h_dense = t_new - t
    t_stop = t_new
    locked = abs(YN[4, b]) >= pitch_limit
    if locked:  # bisection on theta(t) = +-limit (brentq's root to 1e-12 in integrate)
        limit = math.copysign(pitch_limit, YN[4, b])
        lo, hi = t, t_new
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            _dense_at(method, (mid - t) / h_dense, Y, b, h_dense, Q, F, Qr, ys, V)
            if (ys[4] - limit) * limit >= 0:
                hi = mid
            else:
                lo = mid
        t_stop = hi
        acc[12], acc[13] = hi, limit
    rate = fp[HOLD]
    restart = rate != 0.0 and t_new >= sf[_TB, b] and t_new < t_final and not locked
    while si[_NEXT, b] < n_samples:
        k = si[_NEXT, b]
        ts = min(k * dt, t_final)
        if ts > t_stop:
            break
        if restart and ts >= t_new:  # a sample at the interval's end reports the next sample's values: later
            break
        _dense_at(method, (ts - t) / h_dense, Y, b, h_dense, Q, F, Qr, ys, V)
        clip(ys, ip, fp)  # the dense output within the stops (integrate's Projected)
        if rate != 0.0 and ts >= t_final and _held_time(ts, rate) >= ts:  # the values held from t_final itself
            hold(ts, Y, b, ip, fp, w, xb, ys)
        sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb)
        si[_NEXT, b] = k + 1
    if method == 1:
        si[_NFEV, b] += 3
    si[_STEPS, b] += 1
    si[_REJ, b] = 0
    if restart:  # solve_sampled starts the next interval from solution(t_end): the dense output at the step's end
        _dense_at(method, (t_new - t) / h_dense, Y, b, h_dense, Q, F, Qr, ys, V)
        clip(ys, ip, fp)
    # a step that ends past a stop, its solver still running: projected onto it, a fresh solver from there
    stopped = ip[STOPS] > 0 and t_new < sf[_TB, b] and project(YN, b, ip, fp)
    sf[_T, b] = t_new
    for i in range(nx):
        Y[i, b] = ys[i] if restart else YN[i, b]
        K[0, i, b] = K[ns, i, b]
        if Kr.shape[0]:
            Kr[b, 0, i] = Kr[b, ns, i]
    if locked:
        si[_STATUS, b] = 1
        _shorter_tail(acc, hist, dt, si[_NEXT, b])
    elif w[FLAG] != 0.0:  # the right-hand side left what the kernel covers (a thruster limit)
        si[_STATUS, b] = 4
    elif t_new >= t_final:
        si[_STATUS, b] = 0
    elif si[_STEPS, b] >= ip[25]:
        si[_STATUS, b] = 2
    elif stopped:
        _fresh_solver(run, b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb, Kr, V)
    elif restart:  # the end of a sampled controller's interval: a new sample, a fresh solver
        _next_interval(run, hold, b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb, Kr, V)
        while si[_NEXT, b] < n_samples:  # a sample at t_k, with what is held from t_k
            k = si[_NEXT, b]
            ts = min(k * dt, t_final)
            if ts > t_new:
                break
            sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb)
            si[_NEXT, b] = k + 1
    return 0 if si[_STATUS, b] == -1 else 1


@njit(kinds.INTEGRATE_BLOCK, cache=True, error_model="numpy", nogil=True, _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def integrate_block(block, run, hold, sample, x0, ip, fp, rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD,
                    pitch_limit, out, K, Y, YN, Z, Q, F, sf, si, w, acc, xb, kb, ys, P, hist, Kr, Qr, V):
    """``integrate`` (SciPy's RK45 or DOP853 stepping, as solve_ivp) and the metrics of the samples, per run.

    x0 (nb, nx), ip (nb, N_IP), fp (nb, N_FP), out (nb, 20): the block's runs (one ip structure).
    Work arrays (the caller's: this function makes no array): K (16, nx, nb) stages; Y, YN, Z
    (nx, nb) state, new state, stage state; Q (nx, 4, nb), F (7, nx, nb) dense output; sf (8, nb),
    si (8, nb) per-run scalars; w (nb, W_SIZE) scratch; acc (nb, 16) metrics (``_sample``, then the
    time of a gimbal lock and the limit reached, the thrusts' peak fraction, the time saturated); xb (nx,), kb (1, nx),
    ys (nx,); P ((N_FP + 13) * BLOCK,) the parameters transposed, for the kinematic block (row k at
    k * BLOCK), then its scratch rows; hist (nb, n, 4) the errors of the first 10 % of the samples; Kr (nb,
    16, nx) and Qr (nb, nx, 4) each run's stages and RK45 dense output in SciPy's order, V (4, nx) scratch
    (:mod:`._exact_numba`), or Kr and Qr empty where the block's sums are vectorised
    (:func:`._kernel_numba.vectorised`).
    """
    nx, nb = Y.shape
    method = ip[0, 24]
    if method == 0:
        ns, err_order = 6, 4
        A, B, C = rkA, rkB, rkC
    else:
        ns, err_order = 12, 7
        A, B, C = dA, dB, dC
    exponent = -1.0 / (err_order + 1)
    exact_sums = Kr.shape[0] != 0  # SciPy's arithmetic run by run (_exact_numba), not the block's vectorised sums
    for b in range(nb):
        if ip[0, KIND] == 0:
            for i in range(fp.shape[1]):
                P[b + i * BLOCK] = fp[b, i]
        for i in range(w.shape[1]):
            w[b, i] = 0.0
        for i in range(acc.shape[1]):
            acc[b, i] = -np.inf if i in (1, 3, 5, 7, 14) else 0.0 if i == 15 else np.nan
    _initial(block, run, hold, x0, ip, fp, err_order, K, Y, Z, sf, si, w, xb, kb, P, Kr, V)
    live = nb
    while live > 0:
        # the attempt's step of each live run (SciPy's _step_impl: clamp once a step, then retry smaller)
        for b in range(nb):
            si[_ACC, b] = 0
            if si[_STATUS, b] != -1:
                sf[_H, b] = 0.0
                continue
            t = sf[_T, b]
            if si[_REJ, b] == 0:
                sf[_MIN, b] = 10 * abs(np.nextafter(t, np.inf) - t)
                if sf[_HABS, b] > fp[b, 62]:
                    sf[_HABS, b] = fp[b, 62]
                elif sf[_HABS, b] < sf[_MIN, b]:
                    sf[_HABS, b] = sf[_MIN, b]
            if sf[_HABS, b] < sf[_MIN, b]:
                si[_STATUS, b] = 3
                sf[_H, b] = 0.0
                live -= 1
                continue
            t_new = min(t + sf[_HABS, b], sf[_TB, b])
            sf[_TNEW, b] = t_new
            sf[_H, b] = t_new - t
            sf[_HABS, b] = abs(t_new - t)
        if live == 0:
            break
        for s in range(1, ns):
            if exact_sums:
                for b in range(nb):
                    if si[_STATUS, b] == -1:
                        exact.stage_state(Kr, b, A[s], s, Y, sf[_H, b], Z, V)
            else:
                _combine(Y, K, A, s, sf, Z)
            _stage(block, run, C[s], Z, K, s, ip, fp, P, sf, si, _LIVE, w, xb, kb, Kr)
        if exact_sums:
            for b in range(nb):
                if si[_STATUS, b] == -1:
                    exact.new_state(Kr, b, B, ns, Y, sf[_H, b], YN, V)
        else:
            for i in range(nx):
                for b in range(nb):
                    YN[i, b] = 0.0
                for j in range(ns):
                    bj = B[j]
                    for b in range(nb):
                        YN[i, b] += K[j, i, b] * bj
                for b in range(nb):
                    YN[i, b] = Y[i, b] + sf[_H, b] * YN[i, b]
        _stage(block, run, 1.0, YN, K, ns, ip, fp, P, sf, si, _LIVE, w, xb, kb, Kr)  # f_new
        for b in range(nb):
            if si[_STATUS, b] == -1:
                si[_NFEV, b] += ns
                if exact_sums:
                    sf[_ERR, b] = exact.error_norm(method, Kr, b, ns, rkE, dE3, dE5, Y, YN, sf[_H, b], fp[b, 60],
                                                   fp[b, 61], V)
        if not exact_sums:
            _error_norms(method, K, Y, YN, rkE, dE3, dE5, ns, fp, sf, Z)
        for b in range(nb):
            if si[_STATUS, b] != -1:
                continue
            error_norm = sf[_ERR, b]
            if not math.isfinite(error_norm):
                si[_STATUS, b] = 3
                live -= 1
            elif error_norm < 1:
                factor = 10.0 if error_norm == 0 else min(10.0, 0.9 * error_norm ** exponent)
                if si[_REJ, b]:
                    factor = min(1.0, factor)
                sf[_HABS, b] *= factor
                si[_ACC, b] = 1
            else:
                sf[_HABS, b] *= max(0.2, 0.9 * error_norm ** exponent)
                si[_REJ, b] = 1
        # dense output of the accepted steps [t, t_new]
        if exact_sums:
            for s in range(ns + 1, 16 if method == 1 else ns + 1):  # DOP853's three more stages
                for b in range(nb):
                    if si[_ACC, b]:
                        exact.stage_state(Kr, b, dA[s], s, Y, sf[_H, b], Z, V)
                _stage(block, run, dC[s], Z, K, s, ip, fp, P, sf, si, _ACCEPTED, w, xb, kb, Kr)
            for b in range(nb):
                if si[_ACC, b]:
                    exact.dense_coefficients(method, Kr, b, ns, rkP, dD, Y, YN, sf[_H, b], Qr, F, V)
        elif method == 0:
            for i in range(nx):
                for c in range(4):
                    for b in range(nb):
                        Q[i, c, b] = 0.0
                    for j in range(ns + 1):
                        pj = rkP[j, c]
                        for b in range(nb):
                            Q[i, c, b] += K[j, i, b] * pj
        else:
            for s in range(ns + 1, 16):
                _combine(Y, K, dA, s, sf, Z)
                _stage(block, run, dC[s], Z, K, s, ip, fp, P, sf, si, _ACCEPTED, w, xb, kb, Kr)
            for i in range(nx):
                for b in range(nb):
                    h = sf[_H, b]
                    dly = YN[i, b] - Y[i, b]
                    F[0, i, b] = dly
                    F[1, i, b] = h * K[0, i, b] - dly
                    F[2, i, b] = 2 * dly - h * (K[ns, i, b] + K[0, i, b])
                for r in range(4):
                    for b in range(nb):
                        F[3 + r, i, b] = 0.0
                    for j in range(16):
                        d = dD[r, j]
                        for b in range(nb):
                            F[3 + r, i, b] += d * K[j, i, b]
                    for b in range(nb):
                        F[3 + r, i, b] *= sf[_H, b]
        for b in range(nb):
            if si[_ACC, b]:
                live -= _advance(block, run, hold, sample, b, method, ns, ip[b], fp[b], pitch_limit, K, Y, YN, Z, Q, F,
                                 sf, si, w[b], acc[b], ys, hist[b], xb, kb, Kr, Qr, V)
    for b in range(nb):
        out[b, 0] = si[_STATUS, b]
        out[b, 1] = sf[_T, b]
        out[b, 2] = si[_NFEV, b]
        out[b, 3] = si[_STEPS, b]
        for i in range(acc.shape[1]):
            out[b, 4 + i] = acc[b, i]




def integrate_batch(x0, ip, fp, rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD, pitch_limit, out, record=None):
    """:func:`integrate_block` for each block of BLOCK runs (rows) of the batch, one after the other.

    ``record`` (n, samples, columns), C-ordered: where a kind whose metrics are made from its samples after the
    run writes them (the autopilot kind, :func:`._autopilot_numba.autopilot_sample`); the errors of the first
    10 % of the samples go to a work array of their own otherwise.

    Plain Python: the loop over blocks and their work arrays cost microseconds against a block's
    milliseconds, and a compiled caller would have Numba optimise and emit the whole integrator again.
    All runs share one ``ip`` structure (kind, method, controlled outputs). :func:`integrate_block`
    releases the GIL: Python threads share a batch's parts among the cores.
    """
    n, nx = x0.shape
    fn = kinds.functions(int(ip[0, KIND]))
    runs = 0 if vectorised(ip[0]) else BLOCK  # SciPy's sums run by run, unless the block's law is vectorised
    for lo in range(0, n, BLOCK):
        hi = min(n, lo + BLOCK)
        nb = hi - lo
        first = int((0.1 * fp[lo:hi, 59] / fp[lo:hi, 63]).astype(np.int64).max()) + 2  # samples before the last 90 %
        integrate_block(*fn, x0[lo:hi], ip[lo:hi], fp[lo:hi], rkA, rkB, rkC, rkE, rkP, dA, dB, dC, dE3, dE5, dD,
                        pitch_limit, out[lo:hi], np.zeros((16, nx, nb)), np.empty((nx, nb)), np.empty((nx, nb)),
                        np.empty((nx, nb)), np.empty((nx, 4, nb)), np.empty((7, nx, nb)), np.zeros((8, nb)),
                        np.zeros((8, nb), np.int64), np.empty((nb, W_SIZE)), np.empty((nb, 16)), np.empty(nx),
                        np.empty((1, nx)), np.empty(nx), np.zeros((fp.shape[1] + 13) * BLOCK),
                        np.full((nb, first, 4), np.nan) if record is None else record[lo:hi],
                        np.zeros((min(nb, runs), 16, nx)),
                        np.zeros((min(nb, runs), nx, 4)), np.zeros((4, nx)))


def tableaux() -> tuple:
    """SciPy's tableaux as :func:`integrate_block` takes them: RK45's (A, B, C, E, P), DOP853's (A, B, C, E3, E5, D)."""
    from scipy.integrate import DOP853, RK45

    # copies, C-ordered and writeable: the compiled integrator's signature takes no other arrays
    rk = (np.array(RK45.A, dtype=float, order="C"), RK45.B.astype(float), RK45.C.astype(float),
          RK45.E.astype(float), np.array(RK45.P, dtype=float, order="C"))
    d = DOP853
    ns = d.n_stages
    a_full = np.zeros((16, 16))
    a_full[:ns, :ns] = d.A
    a_full[ns + 1:, :] = d.A_EXTRA
    c_full = np.zeros(16)
    c_full[:ns] = d.C
    c_full[ns + 1:] = d.C_EXTRA
    dop = (a_full, d.B.astype(float), c_full, d.E3.astype(float), d.E5.astype(float),
           np.array(d.D, dtype=float, order="C"))
    return rk, dop
