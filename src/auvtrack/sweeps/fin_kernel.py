"""Compiled batch integration of a vehicle steered by fins (the REMUS 100's cascade), for sweeps.

The closed loop of :class:`~auvtrack.simulation.loop.ClosedLoop` of a fin vehicle (15 states: pose,
velocity over ground, the lagged rudder, stern planes and propeller), the computed-torque law through
the fins and the allocation to fins and propeller, in :mod:`._fin_numba` on the library's statements
(:mod:`auvtrack.vehicles.torpedo`), integrated by the stepping of :mod:`.kernel` (whose outputs and
metrics it shares). Tests hold its right-hand side to ``ClosedLoop.__call__`` bit for bit on random states
and whole runs to ``simulate``: the same steps, E's final position to 1e-14 m (:mod:`._exact_numba`).

Coverage (:func:`supports`): a continuous controller or one sampled at ``controller.rate``, E's position
controlled (x, y, z), the spiral or a waypoint path, the packed currents, RK45 or DOP853; saturated runs
too: the allocation clips a command to its limit, the integrator holds the actuators within their stops
(the plant's ``stops``, :func:`~auvtrack.sweeps.kernel.pack_stops`) and the samples sum the time saturated.
A run whose law is singular stops here with status 4 and is re-made by
:func:`~auvtrack.simulation.simulate.simulate`, as is every run not "ok" here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auvtrack.dynamics import velocity_law
from auvtrack.sweeps import _fin_numba as layout
from auvtrack.sweeps._kernel_numba import HOLD
from auvtrack.sweeps.dynamic_kernel import SLOTS, cascade_loop, set_gain
from auvtrack.sweeps.dynamic_kernel import rhs as dynamic_rhs
from auvtrack.sweeps.kernel import (
    ATTITUDE_CODES,
    N_IP,
    OUTPUTS,
    available,
    integrate_batch,
    pack_path,
    pack_simulation,
    pack_stops,
    pack_water,
)
from auvtrack.sweeps.kernel import row_metrics as _row_metrics

__all__ = ["supports", "pack", "set_gain", "finish", "rhs", "warm", "row_metrics", "SLOTS", "OUTPUTS", "available",
           "integrate_batch"]

KIND_FINS = 2


def supports(scenario) -> str | None:
    """Why the compiled fin path cannot make this scenario, or None when it can."""
    from auvtrack.vehicles import torpedo

    why, loop = cascade_loop(scenario)
    if why:
        return why
    if not scenario.dynamics.fins or len(loop.stages) != 2:
        return "not a vehicle steered by fins"
    model = getattr(loop.plant, "model", None)
    packed = getattr(model, "packed", None)
    if packed is None or len(packed) != torpedo.SIZE:
        return f"model {type(model).__name__} without the torpedo statements' numbers"
    return None


def pack(scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x0, ip, fp)`` of a run: float64 (15,), int64 (N_IP,), float64 (N_FP + the spline's numbers,)."""
    loop = scenario.closed_loop()
    velocity, allocation = loop.stages
    plant: Any = loop.plant
    ip = np.zeros(N_IP, np.int64)
    fp = np.zeros(layout.N_FP)
    velocity_law.pack(scenario.actuation, scenario.gain, velocity.velocity_gain, plant.model.mass_inverse,
                      velocity.basis, ip, fp)
    ip[1] = ATTITUDE_CODES[type(scenario.reference.attitude).__name__]
    ip[4], ip[5] = 1, 0
    ip[26] = KIND_FINS
    fp[layout.MODEL:layout.MODEL + len(plant.model.packed)] = plant.model.packed
    if allocation.lead is not None:
        fp[layout.LEAD:layout.LEAD + 3] = allocation._boost
        fp[layout.LEAD + 3] = 1.0
    fp[layout.START:layout.START + 6] = scenario.dynamics.initial_velocity
    if scenario.dynamics.initial_actuators is not None:
        fp[layout.START + 6] = 1.0
        fp[layout.START + 7:layout.START + 10] = scenario.dynamics.initial_actuators
    pack_simulation(scenario, ip, fp)
    fp[HOLD] = loop.rate or 0.0  # a sampled controller's rate, Hz
    fp = pack_stops(plant.stops, ip, pack_water(scenario, ip, pack_path(scenario, ip, fp)))
    return np.array(loop.initial_state(scenario.initial_pose), dtype=float), ip, fp


def finish(x0: np.ndarray, ip: np.ndarray, fp: np.ndarray) -> None:
    """After :mod:`.bulk` writes the varied values into :data:`SLOTS` (the dynamic kernel's): each run's initial
    velocity over ground and actuators from its pose, current and law (in place, (n, 15)): the actuators, unless
    given, where the controller first commands them from zero (the kind's ``hold``, :func:`._fin_numba.control`)."""
    from auvtrack.sweeps._integrator_numba import W_SIZE
    from auvtrack.sweeps._kinds_numba import functions

    hold = functions(2)[2]
    w, xb = np.zeros(W_SIZE), np.empty(x0.shape[1])
    for b in range(len(x0)):
        if layout.start(x0[b], ip[b], fp[b], w):
            hold(0.0, x0[b:b + 1], 0, ip[b], fp[b], w, xb, x0[b])  # at the state x0[b] (Z not read)
            x0[b, 12:15] = w[layout.CMD:layout.CMD + 3]


def row_metrics(v: dict[str, float], he) -> dict[str, float]:
    """A run's columns from its :data:`OUTPUTS`, as ``simulate``'s row: the errors of E and the actuators' use."""
    return {key.replace("thrust.", "actuators.", 1): value for key, value in _row_metrics(v, he).items()}


def rhs(t: float, x: np.ndarray, ip: np.ndarray, fp: np.ndarray) -> tuple[np.ndarray, bool]:
    """The compiled closed loop at one state: (d/dt of the 15 states, within its cover)."""
    return dynamic_rhs(t, x, ip, fp, kind=2)


def warm() -> None:
    """Load the compiled kernel (from the disk cache, or compile it): one short run of remus100-survey."""
    from auvtrack.scenario.reader import load

    x0, ip, fp = pack(load("remus100-survey").with_simulation(t_final=0.5))
    integrate_batch(x0[None], ip[None], fp[None])
