"""Numba code of :mod:`auvtrack.sweeps.dynamic_kernel`: the dynamic closed loop of one run.

The equations of :class:`~auvtrack.simulation.loop.ClosedLoop` with a
:class:`~auvtrack.dynamics.plant.DynamicPlant`, the computed-torque law
(:class:`~auvtrack.dynamics.stages.VelocityStage`, i.e.
:func:`~auvtrack.dynamics.velocity_law.dynamic_law`) and the pseudo-inverse step
of the allocation (:class:`~auvtrack.dynamics.stages.AllocationStage`), for
E's position controlled (x, y, z) on a spiral or waypoints, in a constant current or the packed
water (:mod:`auvtrack.sweeps._water_numba`). The model
terms are the statements of :mod:`auvtrack.vehicles.forces`, compiled here with the
matrices read from ``fp``. Tests hold it to the Python right-hand side bit for
bit on random states.

Packed parameters (:func:`auvtrack.sweeps.dynamic_kernel.pack`): ``fp`` as the
kinematic kernel's for the law (gains [0:6], r_E [6:9], current [9:12], path
[12:19], simulation [59:64]), K_v [23:29], then the plant's model at
``PLANT``, the controller's at ``CONTROL`` (each M, M^-1, D_lin, D_quad as 36
row-major numbers, W - B, W r_g - B r_b), the force basis G (6 x 6, k columns
used) at ``BASIS``, the pseudo-inverse (8 x 6), B (6 x 8) and the thrust
limits (8 + 8) and the inverse time constants (8; 0: no lag) at ``ALLOC``. ``ip``: k [2], controlled [6:12], unactuated
[12:18], thrusters [27], actuated [28:34].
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
from auvtrack.vehicles.forces import forces

stopped = statement(plant.stopped)

PLANT, CONTROL, BASIS, ALLOC = 64, 212, 360, 396
N_FP = 516  #: ALLOC + 120: pseudo-inverse, B, the limits and the inverse time constants
MAX_THRUSTERS = 8
#: Scratch space: reference [0:15], bias [20:26], tau [26:32], f applied [32:40], tau applied [40:46], plant forces
#: [46:52], current [52:58]; the law's own (:mod:`auvtrack.dynamics.velocity_law`) from 58 to 480; the plant's
#: water [COMMANDS - 6:COMMANDS]; the thrust commands [COMMANDS:COMMANDS + 8].
COMMANDS = 496
#: the plant integrates nu_r (typed bool, not a literal: a literal argument compiles a callee once per value)
_RELATIVE = np.bool_(True)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def model_forces(fp, o, x, out, oo):
    """``VehicleModel.forces_list(eta, nu_r)`` with x = (eta, nu_r, ...): C nu_r + D nu_r + g into out[oo:oo+6].

    The statement :func:`auvtrack.vehicles.forces.forces`, with the C library's sine and cosine (Python's).
    """
    sf, cf = math.sin(x[3]), math.cos(x[3])
    st, ct = math.sin(x[4]), math.cos(x[4])
    f = forces(fp, o, cf, sf, ct, st, x[6], x[7], x[8], x[9], x[10], x[11])
    for i in range(6):
        out[oo + i] = f[i]


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def control(t, Z, b, ip, fp, w, xb, state):
    """The thruster kind's ``hold`` (:mod:`._kinds_numba`): the cascade's thrust commands (N) into
    w[COMMANDS:COMMANDS + n] for the state ``state`` (eta, nu_r, ...), or Z[:, b] when it is empty.

    ``VelocityStage.__call__`` (tau, body axes, N, N m, into w[26:32]): the library's statement
    :func:`auvtrack.dynamics.velocity_law.dynamic_law`, fed with the kernel's reference, the water the law
    knows (at O, its rate along O's motion ``J1 nu_r + v_c``: ``VelocityStage.water``) and the controller
    model's bias; then the pseudo-inverse step of ``AllocationStage``. Sets w[-1] when A or L M^-1 G is
    singular, O is above the surface in a run with waves, or a command leaves its limits (the allocator would
    then solve a QP): the run leaves what the kernel covers.
    """
    column(Z, b, xb, state)
    x = xb
    R, cf, sf, ct, st = _rotation(x)
    reference(t, ip, fp, w, np.int64(0))  # eta_d [0:6], deta_d [6:12], path acceleration [12:15]
    model_forces(fp, np.int64(CONTROL), x, w, np.int64(20))  # bias of the controller's model (int64: one compilation)
    g0, g1, g2 = rotate(R, x[6], x[7], x[8])
    wet = water(t, x, ip, fp, np.int64(LAW_WATER), w, np.int64(52), g0, g1, g2, _RELATIVE)  # v_c [52:55], rate [55:58]
    ok = dynamic_law(x, R, cf, sf, ct, st, ip, fp, w) and wet
    a = ALLOC
    for j in range(ip[27]):
        f = 0.0
        for i in range(6):
            f += fp[a + 6 * j + i] * w[26 + i]
        if not (fp[a + 96 + j] <= f <= fp[a + 104 + j]):
            ok = False
        w[COMMANDS + j] = f
    if not ok:
        w[w.shape[0] - 1] = 1.0


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def dynamic_rhs(t, x, ip, fp, out, row, w):
    """``DynamicPlant.rhs`` at the thrust commands held in w: d/dt of (eta, nu_r, the lagged thrusters' forces)
    into out[row].

    The commands are :func:`control`'s, at this state for a continuous controller (the kind's ``run``,
    :func:`._run_numba.thruster_run`, evaluates it first), at the last sample for a sampled one (fp[HOLD] > 0:
    its rate, Hz). A thruster with a
    time constant applies its state (the force it has reached), the others their command.
    """
    nt = ip[27]
    a = ALLOC
    lagged = 0
    for j in range(nt):
        f = w[COMMANDS + j]
        inv = fp[a + 112 + j]  # 1 / its time constant, or 0: no lag
        if inv > 0.0:  # a lagged thruster: its force is a state that follows the command (DynamicPlant.rhs)
            s = x[12 + lagged]  # held at its stops: no rate out of the range (plant.stopped; the integrator
            # projects a step that ends past one onto it, _stops_numba)
            out[row, 12 + lagged] = stopped(s, (f - s) * inv, fp[a + 96 + j], fp[a + 104 + j])
            f = min(fp[a + 104 + j], max(fp[a + 96 + j], x[12 + lagged]))  # its state, within its stops
            lagged += 1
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
    if ip[PLANT_WATER] == 0:
        out[row, 0], out[row, 1], out[row, 2] = v0 + fp[9], v1 + fp[10], v2 + fp[11]
    else:  # the water at O (DynamicPlant.rhs: the current's value; its rate is not the plant's)
        if not water(t, x, ip, fp, np.int64(PLANT_WATER), w, np.int64(COMMANDS - 6), v0, v1, v2, _RELATIVE):
            w[w.shape[0] - 1] = 1.0  # above the surface: simulate stops the run with its message
        c = COMMANDS - 6
        out[row, 0], out[row, 1], out[row, 2] = v0 + w[c], v1 + w[c + 1], v2 + w[c + 2]
    out[row, 3], out[row, 4], out[row, 5] = euler_rates(cf, sf, ct, st, p, q, r)


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def thrust_fraction(t, x, ip, fp, w, out):
    """The largest thrust at (t, x) as a fraction of its limit, ``max(f / max_thrust, f / min_thrust)``
    over the thrusters with finite limits (``Result.thrust``), or NaN when none has; out (1, nx) scratch.

    At the commands held in w (:func:`control`'s at this sample, or a sampled controller's), through
    :func:`dynamic_rhs`.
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
