"""Compiled batch integration of the kinematic closed loop (Numba), for sweeps.

The same equations as :class:`~auvtrack.simulation.loop.ClosedLoop` of a
:class:`~auvtrack.kinematics.plant.KinematicPlant` driven by
:class:`~auvtrack.kinematics.law.KinematicController` (the block case of eq. 37-38),
and the same integrators as SciPy's ``RK45`` and ``DOP853``: the same
tableaux (read from SciPy), initial step selection, error norm, step-size
control, dense output and step limits, so that a compiled run takes the steps
SciPy takes. A batch of runs is integrated in one call, each run with its own
adaptive step; no Python runs per right-hand-side evaluation. The metrics of a
run (errors of E at the sample times, as :meth:`~auvtrack.results.result.Result.metrics`)
are computed on the fly from the dense output.

Tests hold the right-hand side to the Python one to 1e-10 on random states and
whole runs to :func:`~auvtrack.simulation.simulate.simulate`: the same steps, E's final position to
1e-6 m where the block's law is vectorised (about 1e-14 m in fact), to 1e-14 m where it is evaluated run
by run with SciPy's sums (:mod:`._exact_numba`).

Coverage (:func:`supports`): kinematic model; he taking the position and angle
blocks whole or not at all; the spiral or a waypoint path; look-at, tangent and fixed
attitudes; a constant current; methods RK45 and DOP853. Anything else, and any
run that ends here other than "ok" or at gimbal lock (a step limit, a failed
step: its message is SciPy's), is made by :func:`~auvtrack.simulation.simulate.simulate`.

Compiled on first use and cached on disk (``cache=True``, in ``__pycache__`` or
``NUMBA_CACHE_DIR``).
"""

from __future__ import annotations

import math

import numpy as np

from auvtrack.kinematics import velocities

__all__ = ["available", "supports", "pack", "set_gain", "integrate_batch", "rhs", "cores", "OUTPUTS",
           "METHOD_CODES", "SLOTS"]

METHOD_CODES = {"RK45": 0, "DOP853": 1}
PATH_CODES = {"Spiral": 0, "Waypoints": 1}
ATTITUDE_CODES = {"LookAt": 0, "Tangent": 1, "Fixed": 2}
#: Columns of the kernel's output per run.
OUTPUTS = ("status", "t_end", "nfev", "steps", "pos_final", "pos_max", "phi_final", "phi_max", "theta_final",
           "theta_max", "psi_final", "psi_max", "xe_end", "ye_end", "ze_end", "t_sample", "t_lock", "theta_lock",
           "thrust_peak_fraction", "time_saturated")
N_FP = 136  #: :data:`auvtrack.kinematics.velocities.SIZE`
N_IP = 42


def available() -> bool:
    """True when Numba can be imported."""
    import importlib.util

    return importlib.util.find_spec("numba") is not None


def supports(scenario) -> str | None:
    """Why the compiled path cannot make this scenario, or None when it can."""
    from auvtrack.kinematics.plant import KinematicPlant
    from auvtrack.scenario.kinematic import Scenario

    if not isinstance(scenario, Scenario):
        return f"{type(scenario).__name__}: not the kinematic law (an autopilot)"
    if scenario.dynamics is not None:
        return "dynamics"
    why = shared_support(scenario)
    if why:
        return why
    from auvtrack.ocean.at_vehicle import known_water, sea_of

    if known_water(scenario.current, scenario.water) is not scenario.current:  # block_law: one current
        return f"controller.water = {scenario.water!r}"
    why = water_support(scenario)
    if why:
        return why
    if sea_of(scenario.current) is not None:
        return "waves (a kinematic run's drift term)"
    if not scenario.actuation.block_complete:
        return "he splits a block"
    loop = scenario.closed_loop()
    if not isinstance(loop.plant, KinematicPlant) or loop.stages:
        return f"plant {type(loop.plant).__name__}" + (" with stages" if loop.stages else "")
    return None


def shared_support(scenario) -> str | None:
    """What the kernels need: Euler angles, the spiral or a waypoint path, a covered attitude, RK45 or DOP853."""
    if getattr(scenario.simulation, "attitude", "euler") != "euler":  # the kernels integrate Euler angles
        return f"attitude {scenario.simulation.attitude}"
    if type(scenario.reference.path).__name__ not in PATH_CODES:
        return f"path {type(scenario.reference.path).__name__}"
    if type(scenario.reference.attitude).__name__ not in ATTITUDE_CODES:
        return f"attitude {type(scenario.reference.attitude).__name__}"
    if scenario.simulation.method not in METHOD_CODES:
        return f"method {scenario.simulation.method}"
    return None


def pack(scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The initial state and the law's parameters, ``(x0, ip, fp)``: float64 (6,), int64 (N_IP,), float64 (N_FP,).

    x0: the CG pose at t = 0 (m, rad).

    ip: path, attitude (3: the lecture program's reference as printed), k, m, has_pos, has_ang,
    controlled[6], unactuated[6], scatter[6], method, max_steps, kind (0: this kinematic loop), the
    lecture program's J2^T at ``_kernel_numba.PRINTED``.
    fp: gains[6], r_E[3], current[3], path[8], attitude[3], sim [59:64], the law's matrices [64:136]
    (:func:`auvtrack.kinematics.velocities.pack`); a waypoint spline (:func:`pack_path`) and moving water
    (:func:`pack_water`) appended.
    """
    from auvtrack.references import LectureProgramSpiral
    from auvtrack.sweeps._kernel_numba import LECTURE_PROGRAM, PRINTED

    a = scenario.actuation
    ctrl, act, unact = a.controlled, a.actuated, a.unactuated
    k, m = len(ctrl), len(unact)
    ip = np.zeros(N_IP, np.int64)
    fp = np.zeros(N_FP)
    ip[0] = PATH_CODES[type(scenario.reference.path).__name__]
    att = scenario.reference.attitude
    ip[1] = ATTITUDE_CODES[type(att).__name__]
    ip[2], ip[3], ip[4], ip[5] = k, m, int(a.he[0]), int(a.he[3])
    ip[6:6 + k] = ctrl
    ip[12:12 + m] = unact
    order = act + unact
    ip[18:24] = [order.index(j) for j in range(6)]
    fp[0:k] = scenario.gain if len(scenario.gain) == k else np.repeat(scenario.gain, k)
    fp[6:9] = a.control_point
    if ip[1] == 0:
        fp[20:23] = att.point
    elif ip[1] == 2:
        fp[20:23] = att.angles
    if isinstance(scenario.reference, LectureProgramSpiral):  # ref_traj as printed, looking at its point
        ip[1] = LECTURE_PROGRAM
    ip[PRINTED] = int(scenario.as_printed)  # J2^T for J2^-1 (errata, bug 1)
    velocities.pack(a, fp[0:k], fp)  # the law's gains, r_E and matrices (eq. 37)
    pack_simulation(scenario, ip, fp)
    # the spiral into fp[12:19] or a waypoint spline appended; a constant current into fp[9:12], moving water appended
    fp = pack_water(scenario, ip, pack_path(scenario, ip, fp))
    return np.array(scenario.initial_pose, dtype=float), ip, fp


def pack_path(scenario, ip: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """The path into the packed arrays: a spiral's numbers into fp[12:19], or a waypoint spline appended.

    Returns ``fp``, longer by the spline's numbers (:attr:`auvtrack.references.waypoints.Waypoints.packed`)
    for waypoints, whose start and number of pieces go into ip (``_kernel_numba.SPLINE_AT``, ``PIECES``).
    """
    from auvtrack.sweeps._kernel_numba import PIECES, SPLINE_AT

    p = scenario.reference.path
    ip[0] = PATH_CODES[type(p).__name__]
    if ip[0] == 0:
        fp[12:19] = (p.radius, p.omega, *p.center, p.climb_rate, 0.0)
        return fp
    ip[SPLINE_AT], ip[PIECES] = len(fp), p.pieces
    return np.concatenate([fp, p.packed])


def pack_stops(stops, ip: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """A plant's ``stops`` (``(index, lower, upper)`` of each bounded state, as ``integrate`` takes them) appended
    to ``fp``, their number and start in ``ip`` (:data:`~auvtrack.sweeps._stops_numba.STOPS`). Returns ``fp``."""
    from auvtrack.sweeps._stops_numba import STOPS

    table = np.array([v for stop in stops for v in stop], dtype=float)
    ip[STOPS], ip[STOPS + 1] = len(table) // 3, len(fp)
    return np.concatenate([fp, table])


def pack_water(scenario, ip: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """The plant's current and what the law knows of it (``controller.water``) into the packed arrays.

    A constant current the plant drifts in goes to fp[9:12] (``ip[PLANT_WATER] = 0``), as the kinematic
    kernel reads it and :data:`SLOTS` varies it; any other (MSS's change, a Gauss-Markov process, a depth
    profile, waves, their sums) is appended (:func:`auvtrack.ocean.packed.pack_current`), its start in
    ``ip[PLANT_WATER]``; the law's water likewise at ``ip[LAW_WATER]`` (the same start when the law knows
    the true water). ``ip[SURFACE]``: 1 with waves. Returns ``fp``, longer by what was appended.

    Raises
    ------
    auvtrack.ocean.packed.NotPacked
        For an expression of t (:func:`water_support` says so first).
    """
    from auvtrack.ocean.at_vehicle import known_water
    from auvtrack.ocean.currents import ConstantCurrent
    from auvtrack.ocean.packed import has_waves, pack_current
    from auvtrack.sweeps._water_numba import LAW_WATER, PLANT_WATER, SURFACE

    plant = scenario.current
    law = known_water(plant, getattr(scenario, "water", "true"))
    rows = [fp]
    size = len(fp)
    if isinstance(plant, ConstantCurrent):
        fp[9:12] = plant.velocity
        ip[PLANT_WATER] = 0
    else:
        packed = pack_current(plant)
        ip[PLANT_WATER], ip[SURFACE] = size, int(has_waves(packed))
        rows.append(packed)
        size += len(packed)
    if law is plant:
        ip[LAW_WATER] = ip[PLANT_WATER]
    else:
        ip[LAW_WATER] = size
        rows.append(pack_current(law))
    return np.concatenate(rows) if len(rows) > 1 else fp


def water_support(scenario) -> str | None:
    """Why the dynamic kernels cannot carry this scenario's water (an expression of t), or None."""
    from auvtrack.ocean.at_vehicle import known_water
    from auvtrack.ocean.packed import NotPacked, pack_current

    try:
        pack_current(scenario.current)
        pack_current(known_water(scenario.current, getattr(scenario, "water", "true")))
    except NotPacked as exc:
        return f"{exc} (not packed)"
    return None


def stack(packed: list[np.ndarray]) -> np.ndarray:
    """Packed rows of runs as one array (n, width), the shorter ones (a spline of fewer pieces) padded with 0."""
    width = max(len(row) for row in packed)
    out = np.zeros((len(packed), width), dtype=packed[0].dtype)
    for i, row in enumerate(packed):
        out[i, :len(row)] = row
    return out


def pack_simulation(scenario, ip: np.ndarray, fp: np.ndarray) -> None:
    """The integrator's settings into ``ip`` [24:26] (method, max_steps) and ``fp`` [59:64].

    fp: t_final (s), rtol, atol, max_step (s, ``effective_max_step``), sample interval (s).
    """
    from auvtrack.simulation.budget import effective_max_step

    sim = scenario.simulation
    fp[59:64] = (sim.t_final, sim.rtol, sim.atol, effective_max_step(scenario), sim.sample)
    ip[24] = METHOD_CODES[sim.method]
    ip[25] = sim.max_steps


#: Blocks of runs in a part of a batch handed to one thread.
PART_BLOCKS = 2
#: Where :mod:`.bulk` writes a varied key's components: ``("x0" or "fp", first index)``.
SLOTS = {"current.velocity": ("fp", 9), "initial.position": ("x0", 0), "initial.attitude": ("x0", 3)}


def set_gain(scenario, fp: np.ndarray, gain: np.ndarray) -> None:
    """Write one gain per run (shape (n,), 1/s) into packed ``fp`` (n, N_FP), with max_step = 1/gain."""
    fp[:, 0:len(scenario.actuation.controlled)] = gain[:, None]
    if scenario.simulation.max_step is None:
        fp[:, 62] = 1.0 / gain


def row_metrics(v: dict[str, float], he) -> dict[str, float]:
    """A run's columns from its :data:`OUTPUTS` ``v`` (those of ``simulate``'s row: ``t_end`` its last sample's time,
    below t_final when the interval does not divide it), for the outputs ``he`` controls."""
    row = {"t_end": v["t_sample"], "nfev": int(v["nfev"]), "steps": int(v["steps"]), "xe_end": v["xe_end"],
           "ye_end": v["ye_end"], "ze_end": v["ze_end"]}
    if any(he[:3]):
        row.update({"position_error_m.final": v["pos_final"], "position_error_m.max_last_90pct": v["pos_max"]})
    for i, name in enumerate(("phi", "theta", "psi")):
        if he[3 + i]:
            row.update({f"{name}_error_rad.final": v[f"{name}_final"],
                        f"{name}_error_rad.max_last_90pct": v[f"{name}_max"]})
    if math.isfinite(v["thrust_peak_fraction"]):  # a dynamic run (a thruster vehicle's never saturated here)
        row.update({"thrust.peak_fraction": v["thrust_peak_fraction"], "thrust.time_saturated_s": v["time_saturated"]})
    return row


def _compiled():
    """The Numba integrator (compiled, or loaded from the disk cache, on first use: one process at a time)."""
    import sys

    if "auvtrack.sweeps._integrator_numba" not in sys.modules:
        from auvtrack.simulation.compiled_cache import compiling

        with compiling("integrator"):
            from auvtrack.sweeps import _integrator_numba  # noqa: F401  (its import compiles it)
    return sys.modules["auvtrack.sweeps._integrator_numba"]


def warm() -> None:
    """Load the compiled kernel (from the disk cache, or compile it): one short run of exercise3."""
    from auvtrack.scenario.reader import load

    x0, ip, fp = pack(load("exercise3").with_simulation(t_final=0.2))
    integrate_batch(x0[None], ip[None], fp[None])


def cores() -> int:
    """The cores this process may run on."""
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def rhs(t, x: np.ndarray, ip: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """The compiled right-hand side: d/dt of the CG pose, shape (6,), or (n, 6) for n states at once.

    ``t`` (s) and ``x`` (m, rad) one time and pose (6,), or n <= ``BLOCK`` of each ((n,), (n, 6)),
    evaluated together as a block of the integrator does (on the vector lanes when only E's position is
    controlled); ``fp`` one run's parameters (N_FP,) for all.
    """
    from auvtrack.sweeps import _kernel_numba

    x = np.asarray(x, dtype=float)
    states = x.reshape(-1, 6)
    n, block = len(states), _kernel_numba.BLOCK
    if n > block:
        raise ValueError(f"at most {block} states at once, got {n}")
    times = np.broadcast_to(np.asarray(t, dtype=float), (n,)).copy()
    transposed = np.zeros((len(fp), block))
    transposed[:, :n] = np.asarray(fp, dtype=float)[:, None]
    out = np.empty((1, 6, n))
    _kernel_numba.kinematic_block(times, np.ascontiguousarray(states.T), ip, transposed.ravel(), out, 0,
                                  np.zeros(7 * block), np.zeros(6 * block), np.repeat(fp[None], n, 0))
    return out[0].T.reshape(x.shape)


def integrate_batch(x0: np.ndarray, ip: np.ndarray, fp: np.ndarray, threads: int | None = None,
                    record: np.ndarray | None = None) -> np.ndarray:
    """Integrate runs together, each with its own adaptive step (kinematic or dynamic: ``ip``'s kind).

    Parameters
    ----------
    x0 : ndarray, shape (n, nx)
        Initial states: CG poses (m, rad), or (eta, nu_r) of a dynamic run.
    ip, fp : ndarray, shape (n, N_IP), (n, N_FP)
        :func:`pack` (or :func:`~auvtrack.sweeps.dynamic_kernel.pack`) of each run.
    threads : int, optional
        Threads sharing the runs (default: one per core). The compiled code releases the GIL.
    record : ndarray, shape (n, samples, columns), optional
        Filled with each run's samples by a kind that records them (the autopilot kind's columns:
        :data:`auvtrack.sweeps._autopilot_numba.RECORD`; NaN past a run's last sample).

    Returns
    -------
    ndarray, shape (n, len(OUTPUTS))
        Per run: status (0 ok, 1 gimbal lock, 2 step limit, 3 step too small or
        not finite, 4 left what the kernel covers: a thrust limit), t_end (s),
        nfev, steps, final and max-over-the-last-90 % errors of E (position norm, m; each angle, rad; NaN when not
        controlled), E's position at the last sample (m), the last sample's time (s), and at gimbal lock
        the time theta reached the limit (s) and that limit, signed (rad; NaN otherwise), and for a dynamic
        run the largest thrust at the samples as a fraction of its limit (-inf for a kinematic run).
    """
    from concurrent.futures import ThreadPoolExecutor

    x0, ip = np.ascontiguousarray(x0, dtype=float), np.ascontiguousarray(ip, dtype=np.int64)
    fp = np.ascontiguousarray(fp, dtype=float)
    out = np.full((len(x0), len(OUTPUTS)), np.nan)
    compiled = _compiled()
    rk, dop = compiled.tableaux()
    # the compiled blocks advance runs of one structure (ip) together: group the runs by theirs, within a
    # group put runs of like length (t_final / max_step steps at least) side by side, as a block lasts as
    # long as its longest run, and hand the parts of PART_BLOCKS blocks to the threads as they come free
    _, group = np.unique(ip, axis=0, return_inverse=True)
    group = group.ravel()
    order = np.lexsort((fp[:, 59] / fp[:, 62], group))
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    workers = threads or cores()
    size = min(PART_BLOCKS * compiled.BLOCK, -(-len(x0) // workers))  # a few runs: at least one part a thread
    parts = [rows[i:i + size] for rows in np.split(order, bounds) for i in range(0, len(rows), size)]

    def integrate(rows: np.ndarray) -> None:
        part = np.empty((len(rows), len(OUTPUTS)))
        samples = None if record is None else np.full((len(rows), *record.shape[1:]), np.nan)
        compiled.integrate_batch(x0[rows], ip[rows], fp[rows], *rk, *dop, math.radians(89.9), part, samples)
        out[rows] = part
        if record is not None:
            record[rows] = samples

    workers = max(1, min(workers, len(parts)))
    if workers == 1:
        for rows in parts:
            integrate(rows)
    else:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(integrate, parts))
    return out
