"""One run of a block in the compiled integrator (:mod:`._integrator_numba`): the vehicle kinds' ``run`` and
``sample`` (:mod:`._kinds_numba`), and a sampled controller's intervals.

A run's right-hand side is the kind's (``ip[KIND]``: the thruster cascade of :mod:`._dynamic_numba` or the
fin cascade of :mod:`._fin_numba`; the kinematic kind is evaluated a whole block at once). A controller
sampled at ``controller.rate`` (``fp[HOLD]``, Hz) is integrated as
:func:`~auvtrack.simulation.sampled.solve_sampled` does: its commands are held from each sample instant
``k / rate``, each interval ``[k / rate, min((k + 1) / rate, t_final)]`` has a fresh solver (SciPy's
initial step over the interval), and the next interval starts from the dense output at the last one's end.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from auvtrack.sweeps._dynamic_numba import control as thruster_control
from auvtrack.sweeps._dynamic_numba import dynamic_rhs, thrust_fraction
from auvtrack.sweeps._fin_numba import actuator_fraction, fin_rhs, saturated_time
from auvtrack.sweeps._fin_numba import control as fin_control
from auvtrack.sweeps._kernel_numba import HOLD, _sample, column

#: Scratch space per run; w[FLAG] != 0 once the right-hand side has left what the kernel covers.
W_SIZE = 512
FLAG = W_SIZE - 1
# per-run integers, si[., b]: status (-1 running), rejected, nfev, steps, next sample, samples, accepted, the
# sampled controller's interval
_STATUS, _REJ, _NFEV, _STEPS, _NEXT, _NSAMP, _ACC, _SEG = range(8)
#: The column a sample's copy of the state is in (kb[0]): typed int64, not a literal, so that the controller is
#: compiled once for the samples and the right-hand side alike (a literal argument compiles a callee per value).
FIRST = np.int64(0)
#: sf[_TB, b]: where run b's solver ends: t_final, or the end of its controller's interval (a fresh solver each)
_TB = 7


@njit(cache=True, error_model="numpy")
def _store(kb, K, s, b):
    """K[s, :, b] = the derivative a right-hand side wrote into kb[0]."""
    for i in range(kb.shape[1]):
        K[s, i, b] = kb[0, i]


@njit(cache=True, error_model="numpy")
def _peak(acc, f):
    """acc[14]: the largest fraction of the limits at the samples so far."""
    if not f <= acc[14]:
        acc[14] = f


# The functions of the two vehicle kinds (:mod:`._kinds_numba`): ``run`` (K[s, :, b] = f(t, Z[:, b]) at the
# commands held in w) and ``sample`` (the errors of E, ``_sample``, and the thrusts' or the actuators' peak
# fraction of their limits); their ``hold`` is the cascade's ``control`` (:func:`._dynamic_numba.control`,
# :func:`._fin_numba.control`).


@njit(cache=True, error_model="numpy")
def thruster_run(t, Z, b, ip, fp, w, K, s, xb, kb):
    """``run`` of the thruster cascade: its controller (:func:`._dynamic_numba.control`, unless sampled: its
    commands are then held from the last sample) and its plant (:func:`._dynamic_numba.dynamic_rhs`)."""
    column(Z, b, xb, xb[:0])
    if fp[HOLD] == 0.0:
        thruster_control(t, Z, b, ip, fp, w, xb, xb[:0])
    dynamic_rhs(t, xb, ip, fp, kb, 0, w)
    _store(kb, K, s, b)


@njit(cache=True, error_model="numpy")
def thruster_sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb):
    """``sample`` of the thruster cascade: with the thrusts' peak fraction of their limits (at the commands of its
    controller at this sample, unless sampled: they are then held from its last sample)."""
    if fp[HOLD] == 0.0:  # the controller at ys (kb: scratch for its copy of the state)
        thruster_control(ts, kb, FIRST, ip, fp, w, kb[0], ys)
    _sample(ts, ys, ip, fp, thr, acc, w, hist, k)
    _peak(acc, thrust_fraction(ts, ys, ip, fp, w, kb))


@njit(cache=True, error_model="numpy")
def fin_run(t, Z, b, ip, fp, w, K, s, xb, kb):
    """``run`` of the fin cascade: its controller (:func:`._fin_numba.control`, unless sampled: its commands are
    then held from the last sample) and its plant (:func:`._fin_numba.fin_rhs`)."""
    column(Z, b, xb, xb[:0])
    if fp[HOLD] == 0.0:
        fin_control(t, Z, b, ip, fp, w, xb, xb[:0])
    fin_rhs(t, xb, ip, fp, kb, 0, w)
    _store(kb, K, s, b)


@njit(cache=True, error_model="numpy")
def fin_sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb):
    """``sample`` of the fin cascade: with the actuators' peak fraction of their limits and the time saturated
    (whether the allocation of its controller clipped at this sample, unless sampled: held from its last sample)."""
    if fp[HOLD] == 0.0:  # the controller at ys (kb: scratch for its copy of the state)
        fin_control(ts, kb, FIRST, ip, fp, w, kb[0], ys)
    _sample(ts, ys, ip, fp, thr, acc, w, hist, k)
    saturated_time(ts, w, acc)
    _peak(acc, actuator_fraction(ys, fp))


@njit(cache=True, error_model="numpy")
def _held_time(t, rate):
    """``ClosedLoop.held_times``: the sample instant whose output is held at t (s)."""
    return math.floor(t * rate * (1 + 1e-12) + 1e-9) / rate
