"""One run of a block in the compiled integrator (:mod:`._integrator_numba`): its right-hand side, its samples,
and a sampled controller's hold and intervals.

A run's right-hand side is the kind's (``ip[KIND]``: the thruster cascade of :mod:`._dynamic_numba` or the
fin cascade of :mod:`._fin_numba`; the kinematic kind is evaluated a whole block at once). A controller
sampled at ``controller.rate`` (``fp[HOLD]``, Hz) is integrated as
:func:`~auvtrack.simulation.sampled.solve_sampled` does: its commands are held from each sample instant
``k / rate``, each interval ``[k / rate, min((k + 1) / rate, t_final)]`` has a fresh solver (SciPy's
initial step over the interval), and the next interval starts from the dense output at the last one's end.
"""

from __future__ import annotations

import math

from numba import njit

from auvtrack.sweeps._dynamic_numba import HOLD, dynamic_rhs, thrust_fraction
from auvtrack.sweeps._dynamic_numba import control as dynamic_control
from auvtrack.sweeps._fin_numba import actuator_fraction, fin_rhs
from auvtrack.sweeps._fin_numba import control as fin_control
from auvtrack.sweeps._kernel_numba import _sample
from auvtrack.sweeps._steps_numba import _HABS, _T, first_step, second_step

#: ip[KIND]: 0 kinematic, 1 dynamic (thrusters), 2 a vehicle steered by fins.
KIND = 26
#: Scratch space per run; w[FLAG] != 0 once the right-hand side has left what the kernel covers.
W_SIZE = 512
FLAG = W_SIZE - 1
# per-run integers, si[., b]: status (-1 running), rejected, nfev, steps, next sample, samples, accepted, the
# sampled controller's interval
_STATUS, _REJ, _NFEV, _STEPS, _NEXT, _NSAMP, _ACC, _SEG = range(8)
#: sf[_TB, b]: where run b's solver ends: t_final, or the end of its controller's interval (a fresh solver each)
_TB = 7


@njit(cache=True, error_model="numpy", inline="always")
def _eval(t, Z, b, ip, fp, w, K, s, xb, kb):
    """K[s, :, b] = f(t, Z[:, b]) for the dynamic run b of the block (thrusters or fins: ip[KIND])."""
    nx = Z.shape[0]
    for i in range(nx):
        xb[i] = Z[i, b]
    if ip[KIND] == 1:
        dynamic_rhs(t, xb, ip, fp, kb, 0, w)
    else:
        fin_rhs(t, xb, ip, fp, kb, 0, w)
    for i in range(nx):
        K[s, i, b] = kb[0, i]




@njit(cache=True, error_model="numpy", inline="always")
def _hold(t, Z, b, ip, fp, w, xb, state):
    """A sampled controller's sample (``ClosedLoop.control``) at t of the state ``state`` (a 1-D array), or of
    Z[:, b] when it is empty: its commands held in w until the next (the thrusters' or the fins'); w[FLAG]
    set when they leave what the kernel covers (a limit)."""
    for i in range(Z.shape[0]):
        xb[i] = state[i] if state.shape[0] else Z[i, b]
    ok = dynamic_control(t, xb, ip, fp, w) if ip[KIND] == 1 else fin_control(t, xb, ip, fp, w)
    if not ok:
        w[FLAG] = 1.0


@njit(cache=True, error_model="numpy", inline="always")
def _held_time(t, rate):
    """``ClosedLoop.held_times``: the sample instant whose output is held at t (s)."""
    return math.floor(t * rate * (1 + 1e-12) + 1e-9) / rate


@njit(cache=True, error_model="numpy", inline="always")
def _take_sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb):
    """Sample k at ts of the state ys: the errors of E (``_sample``) and, for a dynamic run, the thrusts' or the
    actuators' peak fraction of their limits."""
    _sample(ts, ys, ip, fp, thr, acc, w, hist, k)
    if ip[KIND] != 0:
        f = thrust_fraction(ts, ys, ip, fp, w, kb) if ip[KIND] == 1 else actuator_fraction(ys, fp)
        if not f <= acc[14]:
            acc[14] = f


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # compiled apart
def _next_interval(b, method, ip, fp, K, Y, Z, sf, si, w, xb, kb):
    """``solve_sampled``'s next interval for run b at its time t_k, from the state Y[:, b] there: the controller's
    sample held, a new solver: f(t_k, y_k) and SciPy's ``select_initial_step`` over [t_k, min(t_k + period,
    t_final)]."""
    nx = Y.shape[0]
    t = sf[_T, b]
    k = si[_SEG, b] + 1
    si[_SEG, b] = k
    period, t_final, rtol, atol, max_step = 1.0 / fp[HOLD], fp[59], fp[60], fp[61], fp[62]
    sf[_TB, b] = min((k + 1) * period, t_final)
    _hold(t, Y, b, ip, fp, w, xb, xb[:0])
    _eval(t, Y, b, ip, fp, w, K, 0, xb, kb)  # f0
    interval = abs(sf[_TB, b] - t)
    h0, d1 = first_step(Y, K, b, rtol, atol, interval)
    for i in range(nx):
        Z[i, b] = Y[i, b] + h0 * K[0, i, b]
    _eval(t + h0, Z, b, ip, fp, w, K, 1, xb, kb)  # f1
    sf[_HABS, b] = second_step(Y, K, b, rtol, atol, interval, max_step, h0, d1, 4 if method == 0 else 7)
    si[_NFEV, b] += 3  # f0, f1 and the controller's sample
