"""Numba code of :mod:`auvtrack.sweeps.fin_kernel`: the closed loop of a vehicle steered by fins, one run.

The equations of :class:`~auvtrack.simulation.loop.ClosedLoop` with the fin vehicle's plant (pose,
velocity over ground, the lagged rudder, stern planes and propeller: 15 states), the computed-torque
law on the state relative to the water (:func:`~auvtrack.dynamics.velocity_law.dynamic_law`, with the
model's hull forces and the propeller's roll moment as its bias) and the allocation to fins and
propeller, all the library's statements (:mod:`auvtrack.vehicles.torpedo`), compiled here. Tests
hold it to the Python right-hand side bit for bit on random states.

Packed parameters (:func:`auvtrack.sweeps.fin_kernel.pack`): the law's as the dynamic kernel's (gains
[0:6], r_E [6:9], current [9:12], spiral [12:19], K_v [23:29], M^-1 at
:data:`~auvtrack.dynamics.velocity_law.MINV`, the force basis at
:data:`~auvtrack.dynamics.velocity_law.BASIS`, simulation [59:64]), the model at ``MODEL``
(:func:`auvtrack.vehicles.torpedo.pack`), the lead's factors ``T / lead`` (3, and a flag) at ``LEAD``,
the initial velocity relative to the water (6) at ``START`` and, with a flag, the initial actuators
(3); a waypoint spline after them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from auvtrack.dynamics import plant
from auvtrack.dynamics.velocity_law import dynamic_law
from auvtrack.simulation.compiled import statement
from auvtrack.sweeps._kernel_numba import _rotation, column, euler_rates, reference, rotate
from auvtrack.sweeps._water_numba import LAW_WATER, PLANT_WATER, water
from auvtrack.vehicles import torpedo

stopped = statement(plant.stopped)

MODEL = 400
LEAD = MODEL + torpedo.SIZE  #: boost (3), then 1.0 when the actuators are commanded through their lags
START = LEAD + 4  #: nu_r at t = 0 (6), then 1.0 when the actuators' start is given, and it (3)
N_FP = START + 10
#: Scratch (beside the law's own, :mod:`auvtrack.dynamics.velocity_law`): the state relative to the water
#: [480:492], the commands [492:495], whether the allocation clipped them [495].
REL, CMD, SAT = 480, 492, 495
#: Scratch of the plant's water at O and its rate along O's motion [WET:WET + 6] (the law's goes to [52:58]).
WET = 496
#: The last sample's saturation (0 or 1) and time (s): the time saturated is summed from them.
LAST = WET + 6
# typed int64 and bool, not literals: a literal argument compiles a callee once per value
_PLANT, _LAW, _WET, _AT52, _AT0 = np.int64(PLANT_WATER), np.int64(LAW_WATER), np.int64(WET), np.int64(52), np.int64(0)
_RELATIVE = np.bool_(False)
_MODEL = np.int64(MODEL)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def control(t, Z, b, ip, fp, w, xb, state):
    """The fin kind's ``hold`` (:mod:`._kinds_numba`): the cascade's commands (rudder, stern planes rad, propeller
    rpm) into w[CMD:CMD + 3] for the state ``state`` (15), or Z[:, b] when it is empty.

    ``FinVelocityStage`` (the state relative to the water, the bias: the hull forces and the propeller's
    roll moment at its state x[14]) then ``FinAllocationStage`` (the fins and the propeller at the present
    flow, through the lags' lead), and into w[SAT] 1.0 when the allocation clipped one to its limit
    (``FinCommands.saturated``), else 0.0. Sets w[-1] when the law is singular: the run leaves what the
    kernel covers.
    """
    column(Z, b, xb, state)
    x = xb
    o = _MODEL
    phi, theta, psi = x[3], x[4], x[5]
    u, v, ww, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    R, cf, sf, ct, st = _rotation(x)
    g0, g1, g2 = rotate(R, u, v, ww)  # O's velocity over ground, where each water's rate is taken along
    wet = water(t, x, ip, fp, _PLANT, w, _WET, g0, g1, g2, _RELATIVE)  # the plant's: nu_r (Remus100Plant.relative)
    c = torpedo.water(fp, o, phi, theta, psi, p, q, r, w[WET], w[WET + 1], w[WET + 2], 0.0, 0.0, 0.0)
    ur, vr, wr = u - c[0], v - c[1], ww - c[2]
    for i in range(6):
        w[REL + i] = x[i]
    w[REL + 6], w[REL + 7], w[REL + 8], w[REL + 9], w[REL + 10], w[REL + 11] = ur, vr, wr, p, q, r
    h = torpedo.hull_forces(fp, o, phi, theta, ur, vr, wr, p, q, r)
    for i in range(6):
        w[20 + i] = -h[i]
    w[23] -= torpedo.propeller_forces(fp, o, x[14], math.sqrt(u * u + v * v + ww * ww))[1]
    reference(t, ip, fp, w, _AT0)  # eta_d [0:6], deta_d [6:12], the path's acceleration [12:15]
    wet = water(t, x, ip, fp, _LAW, w, _AT52, g0, g1, g2, _RELATIVE) and wet  # FinVelocityStage.water
    if not dynamic_law(w[REL:REL + 12], R, cf, sf, ct, st, ip, fp, w) or not wet:
        w[w.shape[0] - 1] = 1.0
        return
    d_r, d_s, n, sat_r, sat_s, sat_n = torpedo.allocate(fp, o, u, v, ww, ur, vr, wr, w[26], w[30], w[31])
    w[CMD], w[CMD + 1], w[CMD + 2] = d_r, d_s, n
    w[SAT] = 1.0 if sat_r or sat_s or sat_n else 0.0
    if fp[LEAD + 3] != 0.0:  # command through the lags: actual + (T / lead) (wanted - actual), clipped
        for k in range(3):
            lim = fp[o + torpedo.LIMITS + k]
            w[CMD + k] = min(lim, max(-lim, x[12 + k] + fp[LEAD + k] * (w[CMD + k] - x[12 + k])))


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def fin_rhs(t, x, ip, fp, out, row, w):
    """``Remus100Plant.rhs`` at the commands held in w: d/dt of the 15 states into out[row].

    The commands are :func:`control`'s, at this state for a continuous controller (the kind's ``run``,
    :func:`._run_numba.fin_run`, evaluates it first), at the last sample for a sampled one (fp[HOLD] > 0).

    Eq. (10) with the velocity over ground, the model's acceleration at the actual (clipped) actuators, the
    lags towards the clipped commands held at their stops. A step that ends past a stop is projected onto it
    by the integrator (:mod:`._stops_numba`), as ``integrate`` does.
    """
    o = _MODEL
    lim = o + torpedo.LIMITS
    a0 = min(fp[lim], max(-fp[lim], x[12]))
    a1 = min(fp[lim + 1], max(-fp[lim + 1], x[13]))
    a2 = min(fp[lim + 2], max(-fp[lim + 2], x[14]))
    phi, theta, psi = x[3], x[4], x[5]
    u, v, ww, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    R, cf, sf, ct, st = _rotation(x)
    g0, g1, g2 = rotate(R, u, v, ww)  # eq. (10)
    if not water(t, x, ip, fp, _PLANT, w, _WET, g0, g1, g2, _RELATIVE):  # Remus100Plant.water
        w[w.shape[0] - 1] = 1.0  # above the surface: simulate stops the run with its message
    acc = torpedo.acceleration(fp, o, phi, theta, psi, u, v, ww, p, q, r, a0, a1, a2,
                               w[WET], w[WET + 1], w[WET + 2], w[WET + 3], w[WET + 4], w[WET + 5])
    out[row, 0], out[row, 1], out[row, 2] = g0, g1, g2
    out[row, 3], out[row, 4], out[row, 5] = euler_rates(cf, sf, ct, st, p, q, r)
    for i in range(6):
        out[row, 6 + i] = acc[i]
    for k in range(3):
        bound = fp[lim + k]
        command = min(bound, max(-bound, w[CMD + k]))
        out[row, 12 + k] = stopped(x[12 + k], (command - x[12 + k]) * fp[o + torpedo.INV_LAG + k], -bound, bound)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def start(x0, ip, fp, w):
    """The initial state's velocity over ground and actuators, as the scenario makes them, into x0 (15,).

    ``nu = nu_r(0) + (nu_c1, 0)`` (the model's current in body axes at the initial pose), and the
    actuators as given; else at zero, returning True: they start where the controller first commands them
    (:func:`control` at x0, :func:`auvtrack.sweeps.fin_kernel.finish`).
    """
    o = _MODEL
    water(0.0, x0, ip, fp, _PLANT, w, _WET, 0.0, 0.0, 0.0, _RELATIVE)  # at t = 0, at O (no rate needed)
    c = torpedo.water(fp, o, x0[3], x0[4], x0[5], fp[START + 3], fp[START + 4], fp[START + 5], w[WET], w[WET + 1],
                      w[WET + 2], 0.0, 0.0, 0.0)
    for i in range(6):
        x0[6 + i] = fp[START + i] + (c[i] if i < 3 else 0.0)
    if fp[START + 6] != 0.0:
        for k in range(3):
            x0[12 + k] = fp[START + 7 + k]
        return False
    for k in range(3):
        x0[12 + k] = 0.0
    return True


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def saturated_time(t, w, acc):
    """``actuator_use``'s ``time_saturated_s["any"]`` (``time_where`` of the samples the allocation clipped) so
    far, into acc[15], at the sample t (s): whether the allocation held in w clipped (w[SAT]: :func:`control`'s
    at this sample for a continuous controller, the last sample's for a sampled one). Each sample's flag holds
    until the next sample."""
    if w[LAST]:
        acc[15] += t - w[LAST + 1]
    w[LAST], w[LAST + 1] = w[SAT], t


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def actuator_fraction(y, fp):
    """The largest actuator position at the state y as a fraction of its limit (``Result``'s
    ``actuators.peak_fraction_of_limit``: the clipped position over the limit)."""
    peak = 0.0
    for k in range(3):
        bound = fp[MODEL + torpedo.LIMITS + k]
        v = min(bound, abs(y[12 + k])) / bound
        if v > peak:
            peak = v
    return peak
