"""What a kind of closed loop gives the compiled integrator: four functions, called through their addresses.

The integrator (:mod:`._integrator_numba`) is one for every kind of run; a kind plugs in

* ``block(ts, Z, ip, P, K, s, S, D, fp)``: K[s, :, b] = f(ts[b], Z[:, b]) for the whole block at once (the
  kinematic loop, :func:`._kernel_numba.kinematic_block`);
* ``run(t, Z, b, ip, fp, w, K, s, xb, kb)``: K[s, :, b] = f(t, Z[:, b]) for run b: the vehicles' closed loops,
  thrusters or fins (:func:`._run_numba.thruster_run`, :func:`._run_numba.fin_run`): the controller (``hold``),
  unless it is sampled, then the plant at the commands in w;
* ``hold(t, Z, b, ip, fp, w, xb, state)``: the controller at ``state`` (or Z[:, b] when it is empty), its
  commands into w: the cascade (:func:`._dynamic_numba.control`, :func:`._fin_numba.control`); w[-1] set when
  they leave what the kernel covers. The integrator calls it at each sample instant of a sampled controller
  (``controller.rate``: a zero-order hold); ``run`` and ``sample`` call it for a continuous one;
* ``sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb)``: the metrics of sample k (``_sample``, and a vehicle's
  peak fraction of its limits: ``thruster_sample``, ``fin_sample``; the kinematic kind's ``kinematic_sample``).

They are Numba first-class functions (:data:`BLOCK_FN` and the others): the integrator calls each through its
address, so its compiled code holds none of theirs. Numba would otherwise link the whole right-hand side into
every compiled function above it and optimise and emit it again at each level (the integrator has six), which
was most of the kernels' cold compile. Within a kind the same holds: every function that calls the controller
holds a copy of it, so only ``hold``, ``run`` and ``sample`` call it, and the plant (``dynamic_rhs``,
``fin_rhs``) and the metrics (``thrust_fraction``, ``saturated_time``) read its commands from w. (Calling
``hold`` through its address at each sample instead would save one more copy, about 2 s of the cold compile,
but costs 2 % of a survey sweep.) A kind is compiled when a sweep first needs it: a
kinematic sweep never compiles a vehicle's right-hand side, a thruster sweep never the fins'. A call through an
address costs about 0.1 us (measured: 0.56 ms a survey run over its 4,700 samples), against the 1-2 us of a
vehicle's right-hand side.
"""

from __future__ import annotations

from numba import njit, types

__all__ = ["BLOCK_FN", "RUN_FN", "HOLD_FN", "SAMPLE_FN", "INTEGRATE_BLOCK", "functions"]

_f, _i = types.float64, types.int64
A1, A2, A3 = (types.Array(_f, n, "C") for n in (1, 2, 3))
I1, I2 = types.Array(_i, 1, "C"), types.Array(_i, 2, "C")
#: ``block(ts, Z, ip, P, K, s, S, D, fp)``
BLOCK_FN = types.FunctionType(types.void(A1, A2, I1, A1, A3, _i, A1, A1, A2))
#: ``run(t, Z, b, ip, fp, w, K, s, xb, kb)``
RUN_FN = types.FunctionType(types.void(_f, A2, _i, I1, A1, A1, A3, _i, A1, A2))
#: ``hold(t, Z, b, ip, fp, w, xb, state)``
HOLD_FN = types.FunctionType(types.void(_f, A2, _i, I1, A1, A1, A1, A1))
#: ``sample(ts, k, ys, ip, fp, thr, acc, w, hist, kb)``
SAMPLE_FN = types.FunctionType(types.void(_f, _i, A1, I1, A1, _f, A1, A1, A2, A2))
#: :func:`._integrator_numba.integrate_block`'s signature: the kind's functions, the runs (x0, ip, fp), the
#: tableaux of RK45 (A, B, C, E, P) and DOP853 (A, B, C, E3, E5, D), the pitch limit, the outputs, the work arrays
#: (the last three: a vehicle's stages and dense output in SciPy's order, and scratch: :mod:`._exact_numba`)
INTEGRATE_BLOCK = types.void(BLOCK_FN, RUN_FN, HOLD_FN, SAMPLE_FN, A2, I2, A2, A2, A1, A1, A1, A2, A2, A1, A1, A1,
                             A1, A2, _f, A2, A3, A2, A2, A2, A3, A3, A2, I2, A2, A2, A1, A2, A1, A1, A3, A3, A3, A2)


@njit(cache=True)
def no_block(ts, Z, ip, P, K, s, S, D, fp):  # pragma: no cover - never called: the kind evaluates run by run
    """The ``block`` of a kind evaluated run by run: never called."""


@njit(cache=True)
def no_run(t, Z, b, ip, fp, w, K, s, xb, kb):  # pragma: no cover - never called: the kind evaluates by blocks
    """The ``run`` of the kinematic kind (it evaluates a whole block at once): never called."""


@njit(cache=True)
def no_hold(t, Z, b, ip, fp, w, xb, state):  # pragma: no cover - never called: no sampled kinematic controller
    """The ``hold`` of the kinematic kind: never called."""


def functions(kind: int) -> tuple:
    """``(block, run, hold, sample)`` of ``ip[KIND]`` = ``kind``: 0 kinematic, 1 thrusters, 2 fins, 3 the fin
    vehicle under the depth and heading autopilots, compiled.

    The first call of a kind in a process compiles its functions, or loads them from the disk cache,
    holding :func:`~auvtrack.simulation.compiled_cache.compiling`'s lock: a second process needing the
    kind at the same time waits and loads what the first compiled.
    """
    made = _functions(kind)
    if kind not in _READY:
        from auvtrack.simulation.compiled_cache import compiling

        with compiling(f"kind {kind}"):
            for function, of in zip(made, (BLOCK_FN, RUN_FN, HOLD_FN, SAMPLE_FN)):
                function.compile(of.signature.args)
        _READY.add(kind)
    return made


_READY: set[int] = set()


def _functions(kind: int) -> tuple:
    """The dispatchers of ``kind``'s four functions (not compiled yet)."""
    if kind == 0:
        from auvtrack.sweeps._kernel_numba import kinematic_block, kinematic_sample

        return kinematic_block, no_run, no_hold, kinematic_sample
    from auvtrack.sweeps import _run_numba as r

    if kind == 1:
        from auvtrack.sweeps._dynamic_numba import control

        return no_block, r.thruster_run, control, r.thruster_sample
    if kind == 2:
        from auvtrack.sweeps._fin_numba import control as fin_control

        return no_block, r.fin_run, fin_control, r.fin_sample
    from auvtrack.sweeps import _autopilot_numba as a

    return no_block, a.autopilot_run, a.control, a.autopilot_sample
