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

import math

import numpy as np
from numba import njit

from auvtrack.autopilots import depth_heading as ap
from auvtrack.simulation.compiled import statement
from auvtrack.simulation.sampling import sample_count
from auvtrack.sweeps._fin_numba import CMD, MODEL, N_FP, fin_rhs
from auvtrack.sweeps._kernel_numba import HOLD, column
from auvtrack.sweeps._run_numba import FIRST, FLAG, _store
from auvtrack.vehicles import torpedo

#: Where the packed autopilot starts in fp; then a sampled one's sample time (s) and its RK4 steps per sample.
AUTOPILOT = N_FP
SAMPLE_TIME = AUTOPILOT + ap.SIZE
SUBSTEPS = SAMPLE_TIME + 1
N_FP_AUTOPILOT = SUBSTEPS + 1
#: Scratch: the rates of the autopilot's seven states [RATES:RATES + 7] (the plant's scratch ends at 504).
RATES = FLAG - 7
#: Columns a sample records (:func:`autopilot_sample`): t, z, psi, the actuators as they act (clipped to their
#: stops: rudder, stern planes rad, propeller rpm) and as commanded (clipped), as ``simulate``'s columns.
RECORD = ("t", "z", "psi", "delta_r", "delta_s", "n_rpm", "delta_r_cmd", "delta_s_cmd", "n_rpm_cmd")
PLANT = 15
# typed, not literals: a literal argument compiles a callee once per value
_AP = np.int64(AUTOPILOT)
_FREE = np.bool_(False)
_sample_count = statement(sample_count)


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


# ----------------------------------------------------------------------------- the sampled autopilot
@njit(cache=True, error_model="numpy", nogil=True)
def integrate_held(x0, ip, fp, out, record, pitch_limit):
    """``solve_held`` of each run (row) of a sampled autopilot (``controller.rate``), then its samples.

    At each sample instant ``t_k = k / rate`` the published controller's step
    (:func:`auvtrack.autopilots.depth_heading.sample_step`) on the state, its output held while
    ``fp[SUBSTEPS]`` classical RK4 steps advance the plant (:func:`._fin_numba.fin_rhs`) to ``t_(k+1)``, the
    actuators then held within their stops; the samples of :data:`RECORD` at the output times interpolate the
    states at the sample instants linearly (``np.interp``, as ``Nodes``), and take the command held there
    (``DepthHeadingStage.held``). x0 (n, 15), out (n, len(OUTPUTS)): status (0 ok; 4 a state not finite or
    theta at ``pitch_limit``, which ``simulate`` re-makes with its message), t_end, nfev, steps and O's
    position at the last sample (out[12:15]); record (n, samples, len(RECORD)).
    """
    nx = PLANT
    w = np.zeros(FLAG + 1)
    kb = np.empty((1, nx))
    x, y, k1, k2, k3 = np.empty(nx), np.empty(nx), np.empty(nx), np.empty(nx), np.empty(nx)
    for b in range(x0.shape[0]):
        P, o = fp[b], _AP
        period = 1.0 / P[HOLD]
        t_final, dt, m = P[59], P[63], int(P[SUBSTEPS])
        n = max(1, math.ceil(t_final / period - 1e-9))
        nodes = np.empty((n + 1, nx))
        times = np.empty(n + 1)
        commands = np.empty((n, 3))
        for i in range(nx):
            x[i] = x0[b, i]
            nodes[0, i] = x[i]
        times[0] = 0.0
        s = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        status, taken, nfev = 0, 0, nx + 1  # the Jacobian's evaluations at the first sample (fastest_rate)
        for k in range(n):
            a, end = k * period, min((k + 1) * period, t_final)
            d = ap.sample_step(P, o, P[SAMPLE_TIME], x[2], x[4], x[5], x[8], x[10], x[11], s[0], s[1], s[2], s[3], s[4],
                               s[5], s[6])
            s = (d[2], d[3], d[4], d[5], d[6], d[7], d[8])
            commands[k, 0], commands[k, 1], commands[k, 2] = d[0], d[1], P[o + ap.RPM]
            w[CMD], w[CMD + 1], w[CMD + 2] = d[0], d[1], P[o + ap.RPM]
            _rk4(a, end, m, x, y, k1, k2, k3, kb, ip[b], P, w)
            for j in range(3):
                bound = P[MODEL + torpedo.LIMITS + j]
                x[12 + j] = min(bound, max(-bound, x[12 + j]))
            nfev += 4 * m
            total = 0.0
            for i in range(nx):
                total += x[i]
            taken = k + 1
            times[taken] = end
            for i in range(nx):
                nodes[taken, i] = x[i]
            if not math.isfinite(total) or w[FLAG] != 0.0 or abs(x[4]) >= pitch_limit:
                status = 4
                break
        out[b, 0], out[b, 1], out[b, 2], out[b, 3] = status, times[taken], nfev, taken
        if status == 0:
            _held_samples(times, nodes, commands, taken, period, dt, P, record[b], out[b])


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def _rk4(a, b, m, x, y, k1, k2, k3, kb, ip, fp, w):
    """``rk4_steps``: m classical RK4 steps of the plant from a to b (s), the commands in w held; x in place."""
    nx = x.shape[0]
    h = (b - a) / m
    for j in range(m):
        t = a + j * h if j else a
        end = b if j == m - 1 else a + (j + 1) * h
        fin_rhs(t, x, ip, fp, kb, 0, w)
        for i in range(nx):
            k1[i] = kb[0, i]
            y[i] = x[i] + h / 2 * k1[i]
        fin_rhs(t + h / 2, y, ip, fp, kb, 0, w)
        for i in range(nx):
            k2[i] = kb[0, i]
            y[i] = x[i] + h / 2 * k2[i]
        fin_rhs(t + h / 2, y, ip, fp, kb, 0, w)
        for i in range(nx):
            k3[i] = kb[0, i]
            y[i] = x[i] + h * k3[i]
        fin_rhs(end, y, ip, fp, kb, 0, w)
        for i in range(nx):
            x[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + kb[0, i])


@njit(cache=True, error_model="numpy")
def _held_samples(times, nodes, commands, taken, period, dt, fp, record, out):
    """The output samples (``sample_times(t_end, dt)``) of a held run: :data:`RECORD` into record, O's last
    position into out[12:15] and its time into out[15] (``t_sample``)."""
    t_end = times[taken]
    at, states = times[:taken + 1], nodes[:taken + 1]
    held = 0
    for k in range(min(_sample_count(t_end, dt), record.shape[0])):
        t = min(k * dt, t_end)
        edge = t * (1.0 + 1e-12) + 1e-9  # DepthHeadingStage._index: the last sample at or before t
        while held + 1 < taken and (held + 1) * period <= edge:
            held += 1
        record[k, 0], record[k, 1], record[k, 2] = t, np.interp(t, at, states[:, 2]), np.interp(t, at, states[:, 5])
        for j in range(3):
            bound = fp[MODEL + torpedo.LIMITS + j]
            record[k, 3 + j] = min(bound, max(-bound, np.interp(t, at, states[:, 12 + j])))
            record[k, 6 + j] = min(bound, max(-bound, commands[held, j]))
        for j in range(3):
            out[12 + j] = np.interp(t, at, states[:, j])
        out[15] = t
