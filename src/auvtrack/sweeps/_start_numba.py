"""A block's stage evaluations and each run's solver start, for the compiled integrator (:mod:`._integrator_numba`).

A solver starts at t = 0, at each sample of a sampled controller (``solve_sampled``'s fresh solver per
interval) and where a step ended past a stop (``integrate``'s restart): f(t, y) and SciPy's
``select_initial_step``. A block whose law is evaluated run by run takes SciPy's arithmetic run by run
(:mod:`._exact_numba`, the stages copied into Kr), a vectorised kinematic block its vectorised sums
(:mod:`._steps_numba`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from auvtrack.simulation.compiled import statement
from auvtrack.simulation.sampling import sample_count
from auvtrack.sweeps import _exact_numba as exact
from auvtrack.sweeps._kernel_numba import BLOCK, HOLD, KIND
from auvtrack.sweeps._run_numba import _ACC, _NEXT, _NFEV, _NSAMP, _REJ, _SEG, _STATUS, _STEPS, _TB
from auvtrack.sweeps._steps_numba import _ERR, _H, _HABS, _T, _TS, first_step, second_step

_sample_count = statement(sample_count)

# which runs a dynamic stage evaluates: those running, or those whose step was accepted (typed int64, not
# literals: a literal argument makes Numba compile a function once per value)
_LIVE, _ACCEPTED = np.int64(-1), np.int64(-2)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _stage(block, run, c, Z, K, s, ip, fp, P, sf, si, which, w, xb, kb, Kr):
    """K[s, :, b] = f(t_b + c h_b, Z[:, b]) for the runs still running (which = _LIVE) or accepted (_ACCEPTED).

    The kinematic loop evaluates the whole block at once (:func:`._kernel_numba.kinematic_block`; the
    other runs' columns are scratch); the vehicles' run by run. With SciPy's sums (Kr not empty) each stage
    is also copied into Kr[b, s].
    """
    nb = Z.shape[1]
    ts = sf[_TS]
    for b in range(nb):
        ts[b] = sf[_T, b] + c * sf[_H, b]
    if ip[0, KIND] == 0:
        top = P.shape[0]  # P's last 13 rows: the kinematic block's scratch
        block(ts, Z, ip[0], P, K, s, P[top - 13 * BLOCK:top - 6 * BLOCK], P[top - 6 * BLOCK:], fp)
        for b in range(nb if Kr.shape[0] else 0):  # a block law evaluated run by run: SciPy's sums (_exact_numba)
            exact.take(K, s, Kr, b)
        return
    for b in range(nb):
        if (si[_STATUS, b] == -1) if which == _LIVE else (si[_ACC, b] != 0):
            run(ts[b], Z, b, ip[b], fp[b], w[b], K, s, xb, kb)
            exact.take(K, s, Kr, b)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _initial(block, run, hold, x0, ip, fp, err_order, K, Y, Z, sf, si, w, xb, kb, P, Kr, V):
    """Each run's start: y0, f(y0) into K[0], SciPy's ``select_initial_step`` into sf[_HABS]."""
    nx, nb = Y.shape
    exact_sums = Kr.shape[0] != 0  # SciPy's sums (_exact_numba)
    for b in range(nb):
        for i in range(nx):
            Y[i, b] = x0[b, i]
            for j in range(K.shape[0]):
                K[j, i, b] = 0.0
        sf[_T, b] = 0.0
        sf[_H, b] = 0.0
        si[_STATUS, b] = -1
        rate = fp[b, HOLD]  # a sampled controller (Hz): its first interval, its first sample held
        sf[_TB, b] = fp[b, 59] if rate == 0.0 else min(1.0 / rate, fp[b, 59])
        si[_SEG, b] = 0
        if rate != 0.0:
            hold(0.0, Y, b, ip[b], fp[b], w[b], xb, xb[:0])
    _stage(block, run, 0.0, Y, K, np.int64(0), ip, fp, P, sf, si, _LIVE, w, xb, kb, Kr)  # f(t0, y0)
    for b in range(nb):
        rtol, atol = fp[b, 60], fp[b, 61]  # over the interval's length (from t0 = 0)
        h0, d1 = (exact.first_step(Y, Kr, b, rtol, atol, sf[_TB, b], V) if exact_sums else
                  first_step(Y, K, b, rtol, atol, sf[_TB, b]))
        sf[_H, b] = h0
        sf[_ERR, b] = d1
        for i in range(nx):
            Z[i, b] = Y[i, b] + h0 * K[0, i, b]
    _stage(block, run, 1.0, Z, K, np.int64(1), ip, fp, P, sf, si, _LIVE, w, xb, kb, Kr)  # f(t0 + h0, y0 + h0 f0)
    for b in range(nb):
        t_final, dt, rtol, atol, max_step = fp[b, 59], fp[b, 63], fp[b, 60], fp[b, 61], fp[b, 62]
        h0, d1 = sf[_H, b], sf[_ERR, b]
        sf[_HABS, b] = (exact.second_step(Y, Kr, b, rtol, atol, sf[_TB, b], max_step, h0, d1, err_order, V)
                        if exact_sums else second_step(Y, K, b, rtol, atol, sf[_TB, b], max_step, h0, d1, err_order))
        sf[_H, b] = 0.0
        si[_REJ, b] = 0
        si[_NFEV, b] = 2 if fp[b, HOLD] == 0.0 else 3  # and the controller's sample (solve_sampled's count)
        si[_STEPS, b] = 0
        si[_NEXT, b] = 0
        si[_NSAMP, b] = _sample_count(t_final, dt)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _next_interval(run, hold, b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb, Kr, V):
    """``solve_sampled``'s next interval for run b at its time t_k, from the state Y[:, b] there: the controller's
    sample held, a new solver over [t_k, min(t_k + period, t_final)]."""
    k = si[_SEG, b] + 1
    si[_SEG, b] = k
    period = 1.0 / fp[HOLD]
    sf[_TB, b] = min((k + 1) * period, fp[59])  # as solve_sampled's
    hold(sf[_T, b], Y, b, ip, fp, w, xb, xb[:0])
    si[_NFEV, b] += 1  # the controller's sample
    _fresh_solver(run, b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb, Kr, V)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _fresh_solver(run, b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb, Kr, V):
    """A new solver for run b (a vehicle's, with SciPy's sums) at its time t from Y[:, b], up to sf[_TB, b]:
    f(t, y) and SciPy's ``select_initial_step`` over what is left of the interval (two evaluations)."""
    nx = Y.shape[0]
    t = sf[_T, b]
    rtol, atol, max_step = fp[60], fp[61], fp[62]
    run(t, Y, b, ip, fp, w, K, np.int64(0), xb, kb)  # f0
    exact.take(K, np.int64(0), Kr, b)
    interval = abs(sf[_TB, b] - t)
    h0, d1 = exact.first_step(Y, Kr, b, rtol, atol, interval, V)
    for i in range(nx):
        Z[i, b] = Y[i, b] + h0 * K[0, i, b]
    run(t + h0, Z, b, ip, fp, w, K, np.int64(1), xb, kb)  # f1
    exact.take(K, np.int64(1), Kr, b)
    sf[_HABS, b] = exact.second_step(Y, Kr, b, rtol, atol, interval, max_step, h0, d1, 4 if method == 0 else 7, V)
    si[_NFEV, b] += 2
