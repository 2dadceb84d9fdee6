"""Numba code of :mod:`auvtrack.sweeps.autopilot_kernel`: a fin vehicle under the depth and heading autopilots.

The closed loop ``ClosedLoop(None, Remus100Plant, [DepthHeadingStage])`` in continuous time: the fin
vehicle's 15 states (pose, velocity over ground, the lagged rudder, stern planes and propeller: the fin
kind's plant, :func:`._fin_numba.fin_rhs`) followed by the autopilot's seven
(:data:`auvtrack.autopilots.depth_heading.STATE_NAMES`), 22 in all. The law is the library's statement
(:func:`auvtrack.autopilots.depth_heading.law` and :func:`~auvtrack.autopilots.depth_heading.rates`), read
from the packed autopilot at :data:`AUTOPILOT`. Tests hold the right-hand side to ``ClosedLoop.__call__`` bit
for bit on random states and whole runs to ``simulate``.

Packed parameters (:func:`auvtrack.sweeps.autopilot_kernel.pack`): the fin kind's layout (the model at
:data:`._fin_numba.MODEL`, the simulation at [59:64], the water and the stops appended), and the autopilot
(:data:`auvtrack.autopilots.depth_heading.SIZE` numbers) at :data:`AUTOPILOT`. Scratch: the commands at
:data:`._fin_numba.CMD` (what the plant reads) and the rates of the seven states at :data:`RATES`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from auvtrack.autopilots import depth_heading as ap
from auvtrack.sweeps._fin_numba import CMD, MODEL, N_FP, fin_rhs
from auvtrack.sweeps._kernel_numba import HOLD, column
from auvtrack.sweeps._run_numba import FIRST, FLAG, _store
from auvtrack.vehicles import torpedo

#: Where the packed autopilot starts in fp.
AUTOPILOT = N_FP
N_FP_AUTOPILOT = AUTOPILOT + ap.SIZE
#: Scratch: the rates of the autopilot's seven states [RATES:RATES + 7] (the plant's scratch ends at 504).
RATES = FLAG - 7
#: Columns a sample records (:func:`autopilot_sample`): t, z, psi, the actuators as they act (clipped to their
#: stops: rudder, stern planes rad, propeller rpm) and as commanded (clipped), as ``simulate``'s columns.
RECORD = ("t", "z", "psi", "delta_r", "delta_s", "n_rpm", "delta_r_cmd", "delta_s_cmd", "n_rpm_cmd")
PLANT = 15
# typed, not literals: a literal argument compiles a callee once per value
_AP = np.int64(AUTOPILOT)
_FREE = np.bool_(False)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def control(t, Z, b, ip, fp, w, xb, state):
    """The autopilot kind's ``hold`` (:mod:`._kinds_numba`): ``DepthHeadingStage.continuous`` at the state
    ``state`` (22), or Z[:, b] when it is empty: the commands (rudder, stern planes rad, unclipped; propeller
    rpm) into w[CMD:CMD + 3], the rates of the seven states into w[RATES:RATES + 7]."""
    column(Z, b, xb, state)
    x = xb
    p = PLANT
    d_r, d_s, e_z, e_theta, e_psi = ap.law(fp, _AP, x[2], x[4], x[5], x[8], x[10], x[11], x[p], x[p + 1], x[p + 2],
                                           x[p + 3], x[p + 4], x[p + 5], x[p + 6], _FREE, 0.0, 0.0)
    w[CMD], w[CMD + 1], w[CMD + 2] = d_r, d_s, fp[_AP + ap.RPM]
    r = ap.rates(fp, _AP, x[p], x[p + 4], x[p + 5], x[p + 6], e_z, e_theta, e_psi)
    w[RATES], w[RATES + 1], w[RATES + 2], w[RATES + 3] = r[0], r[1], r[2], r[3]
    w[RATES + 4], w[RATES + 5], w[RATES + 6] = r[4], r[5], r[6]


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def autopilot_run(t, Z, b, ip, fp, w, K, s, xb, kb):
    """``run`` of the autopilot kind: the autopilot (:func:`control`), the fin vehicle's plant at its commands
    (:func:`._fin_numba.fin_rhs`) and the autopilot's rates after the plant's 15."""
    column(Z, b, xb, xb[:0])
    if fp[HOLD] == 0.0:
        control(t, Z, b, ip, fp, w, xb, xb[:0])
    fin_rhs(t, xb, ip, fp, kb, 0, w)
    for i in range(7):
        kb[0, PLANT + i] = w[RATES + i]
    _store(kb, K, s, b)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def autopilot_sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb):
    """``sample`` of the autopilot kind: the columns of :data:`RECORD` of sample k (time ts, state ys) into
    hist[k], and O's position and the time into acc[8:12] (the run's ``xe_end``..., ``t_sample``).

    The metrics (the step responses, the fins' activity, the use of the limits) are the library's, made from
    these columns after the run (:func:`auvtrack.sweeps.autopilot_kernel.integrate_batch`).
    """
    control(ts, kb, FIRST, ip, fp, w, kb[0], ys)  # the commands at ys (kb: scratch for its copy of the state)
    if k < hist.shape[0]:
        hist[k, 0], hist[k, 1], hist[k, 2] = ts, ys[2], ys[5]
        for j in range(3):
            bound = fp[MODEL + torpedo.LIMITS + j]
            hist[k, 3 + j] = min(bound, max(-bound, ys[12 + j]))
            hist[k, 6 + j] = min(bound, max(-bound, w[CMD + j]))
    acc[8], acc[9], acc[10], acc[11] = ys[0], ys[1], ys[2], ts
