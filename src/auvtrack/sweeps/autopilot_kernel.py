"""Compiled batch integration of a fin vehicle under the depth and heading autopilots (``remus100-autopilot``).

The closed loop of a :class:`~auvtrack.scenario.setpoint.SetpointScenario` in continuous time (the plant's 15
states and the autopilot's seven), in :mod:`._autopilot_numba` on the library's statements (the fin plant of
:mod:`._fin_numba`, the law of :mod:`auvtrack.autopilots.depth_heading`), integrated by the stepping of
:mod:`.kernel`. Its metrics are the library's own: each run records its samples of the columns they read
(:data:`~auvtrack.sweeps._autopilot_numba.RECORD`), and :meth:`Result.manoeuvre
<auvtrack.results.result.Result.manoeuvre>` and :meth:`~auvtrack.results.result.Result.actuators` make them from
those columns after the run, as they do for ``simulate``'s. Tests hold its right-hand side to
``ClosedLoop.__call__`` bit for bit on random states and whole runs to ``simulate``: the same steps, the same
row.

Coverage (:func:`supports`): the continuous autopilot with RK45 or DOP853, the sampled one
(``controller.rate``: the published controller, RK4 sub-steps of the plant per sample, as ``solve_held``), the
packed currents, no navigation in the loop. LSODA, the fin scenarios' default, is made by
:func:`~auvtrack.simulation.simulate.simulate`; so is every run that ends here other than "ok" or at gimbal
lock (and every sampled run that does not end "ok").
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from auvtrack.sweeps import _autopilot_numba as layout
from auvtrack.sweeps._kernel_numba import HOLD
from auvtrack.sweeps.columns import guided_metrics, limit_metrics
from auvtrack.sweeps.kernel import METHOD_CODES, N_IP, available, pack_simulation, pack_stops, pack_water, water_support
from auvtrack.sweeps.kernel import OUTPUTS as KERNEL_OUTPUTS
from auvtrack.sweeps.kernel import integrate_batch as _integrate
from auvtrack.sweeps.kernel import row_metrics as kernel_row_metrics

__all__ = ["supports", "pack", "integrate_batch", "row_metrics", "rhs", "warm", "available", "OUTPUTS", "SLOTS",
           "COLUMNS", "KIND_AUTOPILOT"]

KIND_AUTOPILOT = 3
#: No varied key is written into the packed arrays in bulk: each run is packed from its own scenario.
SLOTS: dict[str, tuple[str, int]] = {}
#: The row's columns made from the recorded samples: those ``simulate``'s row has for a setpoint run (its
#: ``manoeuvre`` table's one-level entries, its ``actuators`` use). A settling time the run never reaches is
#: NaN here and left out of the row, as ``simulate``'s row leaves out its None.
COLUMNS = ("band_pct", *(f"{output}.{entry}" for output in ("depth_m", "heading_deg")
                         for entry in ("settling_time_s", "overshoot_pct", "final_error", "final", "band")),
           "actuators.peak_fraction", "actuators.time_saturated_s")
#: Per run: the kernel's outputs, then :data:`COLUMNS`.
OUTPUTS = KERNEL_OUTPUTS + COLUMNS


def supports(scenario) -> str | None:
    """Why the compiled autopilot path cannot make this scenario, or None when it can."""
    from auvtrack.autopilots.loop import DepthHeadingStage
    from auvtrack.scenario.setpoint import SetpointScenario
    from auvtrack.vehicles import torpedo

    if not isinstance(scenario, SetpointScenario):
        return f"{type(scenario).__name__}: not the depth and heading autopilots"
    if scenario.navigation is not None:
        return "navigation in the loop"
    if scenario.controller.rate is None and scenario.simulation.method not in METHOD_CODES:
        return f"method {scenario.simulation.method}"
    why = water_support(scenario)
    if why:
        return why
    loop = scenario.closed_loop()
    if loop.driver != ("continuous" if scenario.controller.rate is None else "held") \
            or [type(s) for s in loop.stages] != [DepthHeadingStage]:
        return f"loop of {type(loop.plant).__name__}, {loop.driver}"
    packed = getattr(getattr(loop.plant, "model", None), "packed", None)
    if packed is None or len(packed) != torpedo.SIZE:
        return f"model {type(loop.plant.model).__name__} without the torpedo statements' numbers"
    return None


def pack(scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x0, ip, fp)`` of a run: float64 (22,), int64 (N_IP,), float64 (N_FP_AUTOPILOT + the water and stops,)."""
    loop = scenario.closed_loop()
    plant, stage = loop.plant, loop.stages[0]
    ip = np.zeros(N_IP, np.int64)
    fp = np.zeros(layout.N_FP_AUTOPILOT)
    ip[26] = KIND_AUTOPILOT
    fp[layout.MODEL:layout.MODEL + len(plant.model.packed)] = plant.model.packed
    fp[layout.AUTOPILOT:layout.SAMPLE_TIME] = stage.autopilot.packed
    pack_simulation(scenario, ip, fp)
    x0 = np.array(loop.initial_state(scenario.initial_pose), dtype=float)
    fp[HOLD] = 0.0
    if loop.driver == "held":  # solve_held's rate, the controller's sample time, the RK4 steps it chooses
        from auvtrack.simulation.held import fastest_rate, substeps

        fp[HOLD], fp[layout.SAMPLE_TIME] = loop.hold_rate, stage.autopilot.sample_time
        state = x0.tolist()
        fp[layout.SUBSTEPS] = substeps(1.0 / loop.hold_rate, fastest_rate(plant.rhs, 0.0, state,
                                                                         loop.control(0.0, state)))
    fp = pack_stops(plant.stops, ip, pack_water(scenario, ip, fp))
    return x0, ip, fp


def samples(fp: np.ndarray) -> int:
    """The most samples a run of the packed rows ``fp`` (n, width) takes (``integrate``'s sample times)."""
    from auvtrack.simulation.sampling import sample_count

    return max(sample_count(t, dt) for t, dt in zip(fp[:, 59].tolist(), fp[:, 63].tolist()))


#: Most bytes of recorded samples held at once: a batch is integrated in pieces that fit (a 200-s run sampled
#: every 0.1 s records 0.14 MB; one sampled every 2 ms, 7 MB).
RECORD_BYTES = 64 * 2**20


def integrate_batch(x0: np.ndarray, ip: np.ndarray, fp: np.ndarray, threads: int | None = None) -> np.ndarray:
    """Integrate runs together (:func:`auvtrack.sweeps.kernel.integrate_batch`, or the sampled autopilot's
    :func:`._autopilot_numba.integrate_held`), then make each run's :data:`COLUMNS` from its samples as
    ``simulate``'s summary does, a run stopped at gimbal lock from its samples up to there. The runs go in pieces
    whose recorded samples fit in :data:`RECORD_BYTES`. Returns (n, len(OUTPUTS))."""
    from auvtrack.sweeps.kernel import cores

    out = np.full((len(x0), len(OUTPUTS)), np.nan)
    per_run = samples(fp) * len(layout.RECORD) * 8
    size = max(threads or cores(), RECORD_BYTES // per_run)
    for lo in range(0, len(x0), size):
        rows = slice(lo, min(len(x0), lo + size))
        out[rows] = _piece(x0[rows], ip[rows], fp[rows], threads)
    return out


def _piece(x0: np.ndarray, ip: np.ndarray, fp: np.ndarray, threads: int | None) -> np.ndarray:
    """:func:`integrate_batch` of runs whose recorded samples are held at once."""
    record = np.full((len(x0), samples(fp), len(layout.RECORD)), np.nan)
    held = fp[:, HOLD] != 0.0
    out = np.full((len(x0), len(KERNEL_OUTPUTS)), np.nan)
    if not held.any():  # continuous only (a sweep that does not vary controller.rate): no copies
        out = _integrate(x0, ip, fp, threads=threads, record=record)
    elif not held.all():
        rows = np.flatnonzero(~held)
        part = record[rows]
        out[rows] = _integrate(x0[rows], ip[rows], fp[rows], threads=threads, record=part)
        record[rows] = part
    if held.any():
        out[held], record[held] = _held(x0[held], ip[held], fp[held], record[held], threads)
    made = np.full((len(x0), len(COLUMNS)), np.nan)
    for b in range(len(x0)):
        if out[b, 0] in (0, 1):  # ok, or stopped at gimbal lock; the others are re-made by simulate
            made[b] = _columns(record[b], fp[b])
    return np.concatenate([out, made], axis=1)


def _held(x0: np.ndarray, ip: np.ndarray, fp: np.ndarray, record: np.ndarray, threads: int | None):
    """Runs of a sampled autopilot (:func:`._autopilot_numba.integrate_held`), shared among threads: their outputs
    and recorded samples."""
    from concurrent.futures import ThreadPoolExecutor

    from auvtrack.sweeps.kernel import cores

    out = np.full((len(x0), len(KERNEL_OUTPUTS)), np.nan)
    x0, ip, fp = (np.ascontiguousarray(a) for a in (x0[:, :layout.PLANT], ip, fp))
    _ready_held()
    parts = np.array_split(np.arange(len(x0)), max(1, min(threads or cores(), len(x0))))

    def integrate(rows: np.ndarray) -> None:
        o, r = out[rows], record[rows]
        layout.integrate_held(x0[rows], ip[rows], fp[rows], o, r, math.radians(89.9))
        out[rows], record[rows] = o, r

    with ThreadPoolExecutor(len(parts)) as pool:
        list(pool.map(integrate, parts))
    return out, record


def _ready_held() -> None:
    """Compile :func:`._autopilot_numba.integrate_held` (or load it from the disk cache) once a process, holding
    :func:`~auvtrack.simulation.compiled_cache.compiling`'s lock: a second process waits and loads it."""
    function = layout.integrate_held
    if not function.signatures:
        from numba import types

        from auvtrack.simulation.compiled_cache import compiling

        f2, i2 = types.Array(types.float64, 2, "C"), types.Array(types.int64, 2, "C")
        with compiling("the sampled autopilot"):
            function.compile((f2, i2, f2, f2, types.Array(types.float64, 3, "C"), types.float64))


def _columns(record: np.ndarray, fp: np.ndarray) -> list[float]:
    """:data:`COLUMNS` of one run from its recorded samples (NaN rows past its last sample left out)."""
    from auvtrack.autopilots import depth_heading as ap
    from auvtrack.results.result import Result
    from auvtrack.vehicles import torpedo

    taken = record[~np.isnan(record[:, 0])]
    data = {name: taken[:, j].copy() for j, name in enumerate(layout.RECORD)}
    autopilot = fp[layout.AUTOPILOT:layout.SAMPLE_TIME]
    controller = {"type": "depth-heading", "depth_m": float(autopilot[ap.DEPTH]),
                  "heading_deg": math.degrees(float(autopilot[ap.HEADING])), "rpm": float(autopilot[ap.RPM])}
    limits = fp[layout.MODEL + torpedo.LIMITS:layout.MODEL + torpedo.LIMITS + 3]  # the packed model's own
    given = {"actuator_limits": dict(zip(("delta_r", "delta_s", "n_rpm"), limits.tolist()))}
    result = Result("sweep", data, ("z", "psi"), settings={"vehicle": "remus100", "controller": controller,
                                                           "dynamics": given})
    row = {**guided_metrics({"manoeuvre": result.manoeuvre()}), **limit_metrics({"actuators": result.actuators()})}
    return [row.get(name, math.nan) for name in COLUMNS]


def row_metrics(v: dict[str, float], he=None) -> dict[str, float]:
    """A run's columns from its :data:`OUTPUTS` ``v``, as ``simulate``'s row of a setpoint run: the kernel's
    (:func:`auvtrack.sweeps.kernel.row_metrics`, no output of E controlled) and :data:`COLUMNS`."""
    row = kernel_row_metrics(v, (False,) * 6)
    row.update({name: v[name] for name in COLUMNS if not math.isnan(v[name])})
    return row


def rhs(t: float, x: np.ndarray, ip: np.ndarray, fp: np.ndarray) -> tuple[np.ndarray, bool]:
    """The compiled closed loop at one state: (d/dt of the 22 states, within its cover)."""
    from auvtrack.sweeps.dynamic_kernel import rhs as dynamic_rhs

    return dynamic_rhs(t, x, ip, fp, kind=KIND_AUTOPILOT)


def warm() -> None:
    """Load the compiled kernel (from the disk cache, or compile it): one short run of remus100-autopilot, in
    continuous time and sampled."""
    from dataclasses import replace

    from auvtrack.scenario.reader import load

    base: Any = load("remus100-autopilot").with_simulation(t_final=0.5, method="RK45")
    for scenario in (base, replace(base, controller=replace(base.controller, rate=50.0))):
        x0, ip, fp = pack(scenario)
        integrate_batch(x0[None], ip[None], fp[None])
