"""Compiled batch integration of the dynamic closed loop (Numba), for sweeps of dynamic scenarios.

The closed loop of :class:`~auvtrack.simulation.loop.ClosedLoop`: Fossen's model
(:class:`~auvtrack.dynamics.plant.DynamicPlant`), the computed-torque velocity
law on the controller's model and the pseudo-inverse thrust allocation, in
:mod:`._dynamic_numba`, integrated by the same RK45 / DOP853 stepping as the
kinematic kernel (:mod:`.kernel`, whose outputs and metrics it shares). Tests
hold its right-hand side to ``ClosedLoop.__call__`` of the dynamic cascade bit for bit on random states
and whole runs to :func:`~auvtrack.simulation.simulate.simulate`: the same steps, E's final position to
1e-14 m (:mod:`._exact_numba`).

Coverage (:func:`supports`): a continuous controller, or one sampled at ``controller.rate`` (its commands
held, each interval a fresh solver, as :func:`~auvtrack.simulation.sampled.solve_sampled`), at most 8
thrusters, with or without lags, E's position controlled (x, y, z: the angles' reference would need its
second derivative), the spiral or a waypoint path, a constant
current, RK45 or DOP853. A run whose allocation leaves the thrust limits (the
allocator would solve a QP there) stops with status 4 and is re-made by
:func:`~auvtrack.simulation.simulate.simulate`, as is every run not "ok" here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auvtrack.kinematics.thrusters import time_constants
from auvtrack.sweeps import _dynamic_numba as layout
from auvtrack.sweeps._kernel_numba import HOLD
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
    row_metrics,
    shared_support,
    water_support,
)

__all__ = ["supports", "cascade_loop", "pack", "set_gain", "rhs", "warm", "SLOTS", "OUTPUTS", "available",
           "integrate_batch", "row_metrics"]

#: Where :mod:`.bulk` writes a varied key's components: ``("x0" or "fp", first index)``.
SLOTS = {"current.velocity": ("fp", 9), "initial.position": ("x0", 0), "initial.attitude": ("x0", 3)}
KIND_DYNAMIC = 1


def cascade_loop(scenario) -> tuple[str | None, Any]:
    """``(why, loop)``: why no compiled dynamic kernel can make this scenario (None when one may), and its loop.

    What the dynamic kernels (thrusters, and fins in :mod:`.fin_kernel`) share: the kinematic law with
    dynamics, :func:`~auvtrack.sweeps.kernel.shared_support`, water they can pack
    (:func:`~auvtrack.sweeps.kernel.water_support`), E's position controlled (x, y, z: the angles'
    reference would need its second derivative), a continuous or sampled controller.
    """
    from auvtrack.scenario.kinematic import Scenario

    if not isinstance(scenario, Scenario):
        return f"{type(scenario).__name__}: not the kinematic law (an autopilot)", None
    if scenario.dynamics is None:
        return "no dynamics", None
    why = shared_support(scenario) or water_support(scenario)
    if why:
        return why, None
    if any(scenario.actuation.he[3:]) or not all(scenario.actuation.he[:3]):
        return "controlled outputs other than x, y, z", None
    loop = scenario.closed_loop()
    if loop.driver not in ("continuous", "sampled"):
        return f"loop of {type(loop.plant).__name__}, {loop.driver}", None
    return None, loop


def supports(scenario) -> str | None:
    """Why the compiled dynamic path cannot make this scenario, or None when it can."""
    from auvtrack.dynamics.plant import DynamicPlant
    from auvtrack.dynamics.stages import AllocationStage, VelocityStage

    why, loop = cascade_loop(scenario)
    if why:
        return why
    if not isinstance(loop.plant, DynamicPlant):
        return f"loop of {type(loop.plant).__name__}, {loop.driver}"
    if [type(s) for s in loop.stages] != [VelocityStage, AllocationStage]:
        return "stages other than velocity law and allocation"
    plant = loop.plant
    if not plant.thrusters or len(plant.thrusters) > layout.MAX_THRUSTERS:
        return "no thrusters, or more than 8"
    return None


def _model(fp: np.ndarray, at: int, model) -> None:
    """The packed VehicleModel (:func:`auvtrack.vehicles.forces.pack`) into fp[at:at+148]."""
    fp[at:at + 148] = model.packed


def pack(scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x0, ip, fp)`` of a run: float64 (12,) (eta m, rad; nu_r m/s, rad/s), int64 (N_IP,), float64 (N_FP, plus a
    waypoint spline's numbers)."""
    loop = scenario.closed_loop()
    velocity, allocation = loop.stages
    plant = loop.plant
    a = scenario.actuation
    ctl, act, un = a.controlled, a.actuated, a.unactuated
    k = len(ctl)
    ip = np.zeros(N_IP, np.int64)
    fp = np.zeros(layout.N_FP)
    ip[1] = ATTITUDE_CODES[type(scenario.reference.attitude).__name__]
    ip[2], ip[3], ip[4], ip[5] = k, len(un), 1, 0
    ip[6:6 + k] = ctl
    ip[12:12 + len(un)] = un
    ip[26] = KIND_DYNAMIC
    ip[27] = len(plant.thrusters)
    ip[28:28 + len(act)] = act
    fp[0:k] = scenario.gain
    fp[6:9] = a.control_point
    fp[23:23 + len(act)] = velocity.velocity_gain
    _model(fp, layout.PLANT, plant.model)
    _model(fp, layout.CONTROL, velocity.model)
    basis = np.zeros((6, 6))
    basis[:, :k] = velocity.basis
    fp[layout.BASIS:layout.BASIS + 36] = basis.ravel()
    n, most, at = len(plant.thrusters), layout.MAX_THRUSTERS, layout.ALLOC
    pinv = np.zeros((most, 6))
    pinv[:n] = allocation.allocator.pseudo_inverse
    config = np.zeros((6, most))
    config[:, :n] = plant.configuration
    fp[at:at + 48] = pinv.ravel()
    fp[at + 48:at + 96] = config.ravel()
    fp[at + 96:at + 96 + n] = allocation.allocator.lower
    fp[at + 104:at + 104 + n] = allocation.allocator.upper
    lags = time_constants(plant.thrusters)
    fp[at + 112:at + 112 + n] = [1.0 / T if T > 0 else 0.0 for T in lags]
    pack_simulation(scenario, ip, fp)
    fp[HOLD] = loop.rate or 0.0  # a sampled controller's rate, Hz
    fp = pack_stops(plant.stops, ip, pack_water(scenario, ip, pack_path(scenario, ip, fp)))
    return np.array(loop.initial_state(scenario.initial_pose), dtype=float), ip, fp


def set_gain(scenario, fp: np.ndarray, gain: np.ndarray) -> None:
    """Write one gain per run (shape (n,), 1/s) into packed ``fp`` (n, width) of either dynamic kernel, with the
    max_step it implies (``1 / max(gain, K_v)``)."""
    fp[:, 0:len(scenario.actuation.controlled)] = gain[:, None]
    if scenario.simulation.max_step is None:
        fp[:, 62] = 1.0 / np.maximum(gain, max(scenario.dynamics.velocity_gain))


def rhs(t: float, x: np.ndarray, ip: np.ndarray, fp: np.ndarray, kind: int = 1) -> tuple[np.ndarray, bool]:
    """The compiled closed loop at one state, as the integrator evaluates it (the kind's ``run``: the controller,
    unless sampled, then the plant): (d/dt (eta, nu_r, lagged forces), shape (nx,); within the kernel's cover).

    ``kind`` 1 the thruster cascade, 2 the fin cascade (:func:`auvtrack.sweeps.fin_kernel.rhs`).
    """
    from auvtrack.sweeps._integrator_numba import W_SIZE
    from auvtrack.sweeps._kinds_numba import functions

    run = functions(kind)[1]
    x = np.asarray(x, dtype=float)
    K, w = np.empty((1, len(x), 1)), np.zeros(W_SIZE)
    run(float(t), np.ascontiguousarray(x[:, None]), 0, ip, fp, w, K, 0, np.empty(len(x)), np.empty((1, len(x))))
    return K[0, :, 0], w[-1] == 0.0


def warm() -> None:
    """Load the compiled kernel (from the disk cache, or compile it): one short run of exercise3-dynamic."""
    from auvtrack.scenario.reader import load

    x0, ip, fp = pack(load("exercise3-dynamic").with_simulation(t_final=0.2))
    integrate_batch(x0[None], ip[None], fp[None])
