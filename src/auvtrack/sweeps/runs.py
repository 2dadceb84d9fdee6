"""Runs of a sweep, a chunk at a time: scenarios in, one row of numbers per run out.

A chunk is the unit of work sent to a worker (in this process or on Dask): it
needs only the :class:`~auvtrack.sweeps.spec.SweepSpec` (a plain document and
numbers, picklable) and run indices, and returns plain rows. Runs the compiled
kernel covers are integrated there together (``engine="auto"``); the others,
and any run that does not end "ok" there, by :func:`~auvtrack.simulation.simulate.simulate`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.simulation import interrupts
from auvtrack.simulation.guard import gimbal_lock_message
from auvtrack.sweeps.columns import flatten_metrics, guided_metrics, limit_metrics, navigation_metrics
from auvtrack.sweeps.spec import SweepSpec

__all__ = ["run_one", "run_chunk", "warm_up", "KernelReady", "flatten_metrics", "STATUSES", "END_COLUMNS", "ENGINES"]

#: Status of a run in ``runs.parquet``: "invalid" when its values make a scenario the loader refuses.
STATUSES = ("ok", "failed", "invalid")
#: Position of E (inertial, m) at the end of the run, kept as ``xe_end``, ``ye_end``, ``ze_end``.
END_COLUMNS = ("xe", "ye", "ze")
#: Runs of one thread's part of a kernel batch (two lockstep blocks): a slice lasting about SLICE_SECONDS is a
#: whole number of them for every thread, or fewer runs a thread where that many would last longer (the first
#: slice is one run a thread, to measure a run's cost).
SLICE_RUNS = 64
SLICE_SECONDS = 0.6
#: Seconds a run of each kernel (by module name) cost in its last slice in this process: the next slice's size.
_RUN_COST: dict[str, float] = {}
#: ``auto``: the compiled kernel where it applies, else simulate; ``scipy``: simulate for every run.
ENGINES = ("auto", "scipy")


def _row(spec: SweepSpec, k: int, values: dict[str, Any] | None = None) -> dict[str, Any]:
    grid, sample = divmod(k, spec.runs)
    return {"run": k, "grid": grid, "sample": sample, **spec.row_values(k, values)}


def _simulated(row: dict[str, Any], scenario) -> dict[str, Any]:
    from auvtrack.simulation.simulate import simulate

    try:
        result = simulate(scenario)
    except ConfigError as exc:  # what simulate refuses before it starts (a step or row budget): the run's values
        return _invalid(row, exc)
    if result.status == "interrupted":
        raise KeyboardInterrupt
    summary = result.summary()
    row.update(status=result.status, message=result.message, engine="scipy", t_end=summary["t_end"],
               nfev=result.nfev, steps=result.steps, wall_time_s=result.wall_time)
    row.update({f"{c}_end": float(result[c][-1]) for c in END_COLUMNS})
    row.update(flatten_metrics(summary["metrics"]))
    row.update(limit_metrics(summary))
    row.update(guided_metrics(summary))
    row.update(navigation_metrics(summary))
    return row


def _invalid(row: dict[str, Any], exc: ConfigError) -> dict[str, Any]:
    row.update(status="invalid", message=" ".join(str(exc).split()))
    return row


def run_one(spec: SweepSpec, k: int) -> dict[str, Any]:
    """Run ``k`` of the sweep, made through :func:`~auvtrack.simulation.simulate.simulate`.

    Returns
    -------
    dict
        ``run``, ``grid``, ``sample``, the varied values (vectors by
        component), ``status``, ``message``, ``engine``, ``t_end`` (s),
        ``nfev``, ``steps``, ``wall_time_s``, E's final position ``xe_end``,
        ``ye_end``, ``ze_end`` (m, inertial) and the flattened metrics.

    Raises
    ------
    KeyboardInterrupt
        The run was interrupted: it has no row (a re-run makes it again).
    """
    row = _row(spec, k)
    try:
        scenario = spec.scenario(k)
    except ConfigError as exc:
        return _invalid(row, exc)
    return _simulated(row, scenario)


def run_chunk(spec: SweepSpec, indices: Sequence[int], engine: str = "auto",
              threads: int | None = None) -> list[dict[str, Any]]:
    """Rows of the runs ``indices``, in that order (the task a worker runs).

    Parameters
    ----------
    spec : SweepSpec
    indices : sequence of int
    engine : {"auto", "scipy"}
        See :data:`ENGINES`. Both give the same rows to the integrator's
        rounding (the kernels take SciPy's steps); ``engine`` says which made each.
    threads : int, optional
        Threads of a compiled kernel (default: one per core; 1 on a Dask worker).

    Notes
    -----
    With ``engine="auto"`` and only :data:`~auvtrack.sweeps.bulk.BULK_KEYS`
    varied, the runs are packed in bulk (:mod:`.bulk`: one scenario built);
    otherwise each run's scenario is built through the loader.
    """
    from auvtrack.sweeps import bulk

    indices = [int(k) for k in indices]
    values = [spec.values(k) for k in indices]
    rows = [_row(spec, k, v) for k, v in zip(indices, values)]
    plan = bulk.plan(spec) if engine == "auto" else None
    if plan is None:
        _per_run(spec, rows, engine, threads)
        return rows
    x0, ip, fp, ok = bulk.packed_runs(plan, spec, indices, values)
    fast = [i for i in range(len(rows)) if ok[i]]
    he = plan.scenario.actuation.he
    _kernel_rows(plan.kernel, spec, [rows[i] for i in fast], [he] * len(fast), x0[fast], ip[fast], fp[fast], threads)
    _per_run(spec, [rows[i] for i in range(len(rows)) if not ok[i]], engine, threads)
    return rows


@dataclass(frozen=True)
class KernelReady:
    """How the compiled kernel of a sweep was made ready.

    Attributes
    ----------
    seconds : float
        Wall time to load or compile it.
    compiled : int
        Functions Numba compiled (0: every one was loaded from the disk cache).
    """

    seconds: float
    compiled: int

    def describe(self) -> str:
        """One line for the command: loaded from the disk cache, or compiled."""
        if self.compiled:
            return (f"compiled kernel: compiled in {self.seconds:.1f} s ({self.compiled} functions; cached on disk "
                    "for the next sweeps)")
        return f"compiled kernel: loaded from the disk cache in {self.seconds:.2f} s"


def warm_up(spec: SweepSpec, before: Callable[[], None] | None = None) -> KernelReady | None:
    """Make the compiled kernel of this sweep ready (loaded from disk or compiled); None without one.

    ``before`` is called just before, when there is a kernel to make ready (to tell the user what the wait is).
    """
    from auvtrack.scenario.reader import from_document
    from auvtrack.sweeps import bulk

    try:
        scenario = from_document(spec.base, spec.name)
    except ConfigError:
        return None
    module = bulk.kernel_for(scenario)
    if module is None:
        return None
    if before is not None:
        before()
    from numba.core import event

    start = time.perf_counter()
    with event.install_recorder("numba:compile") as recorder:
        _heeding_signals(module.warm)
    compiled = sum(1 for _, ev in recorder.buffer if ev.is_start)
    return KernelReady(time.perf_counter() - start, compiled)


def _heeding_signals(work: Callable[[], object], poll: float = 0.2) -> None:
    """Run ``work`` in a helper thread, acting on Ctrl-C and SIGTERM every ``poll`` seconds meanwhile.

    Compiling the kernel takes half a minute and cannot stop at a safe point
    of its own; the helper is a daemon thread, so an interrupted command exits
    without waiting for it (Numba writes its cache files whole, or not at all).
    """
    import threading

    failure: list[BaseException] = []
    finished = threading.Event()

    def target() -> None:
        try:
            work()
        except BaseException as exc:  # handed to the caller's thread
            failure.append(exc)
        finally:
            finished.set()

    threading.Thread(target=target, name="auvtrack-kernel-ready", daemon=True).start()
    while not finished.wait(poll):
        interrupts.checkpoint()
    interrupts.checkpoint()
    if failure:
        raise failure[0]


def _per_run(spec: SweepSpec, rows: list[dict[str, Any]], engine: str, threads: int | None) -> None:
    """Each run's scenario through the loader; the runs a kernel covers made there, together."""

    from auvtrack.sweeps.bulk import kernel_for

    batches: dict[Any, list] = {}
    for row in rows:
        interrupts.checkpoint()
        try:
            scenario = spec.scenario(row["run"])
        except ConfigError as exc:
            _invalid(row, exc)
            continue
        module = kernel_for(scenario) if engine == "auto" else None
        if module is None:
            _simulated(row, scenario)
        else:
            batches.setdefault(module, []).append((row, scenario, module.pack(scenario)))
    from auvtrack.sweeps.kernel import stack

    for module, batch in batches.items():
        x0, ip, fp = (stack([b[2][i] for b in batch]) for i in range(3))
        _kernel_rows(module, spec, [b[0] for b in batch], [_mask(b[1]) for b in batch], x0, ip, fp, threads)


def _mask(scenario) -> Any:
    """The outputs a run's row reports errors of (``actuation.he``); None for an autopilot's (it has no E)."""
    actuation = getattr(scenario, "actuation", None)
    return None if actuation is None else actuation.he


def _kernel_rows(module, spec: SweepSpec, rows: list[dict[str, Any]], he: list, x0, ip, fp,
                 threads: int | None) -> None:
    """Integrate packed runs in ``module``'s kernel and fill their rows.

    A run that ends "ok" or at gimbal lock there has the row ``simulate`` gives it (same steps, same
    samples); any other is re-made by simulate, for SciPy's exact message.
    """
    if not rows:
        return
    # runs of one structure and like length side by side across the slices, as the kernel would put them
    # within one batch (a block lasts as long as its longest run; a slice as long as its slowest block)
    _, group = np.unique(ip, axis=0, return_inverse=True)
    order = np.lexsort((fp[:, 59] / fp[:, 62], group.ravel()))
    rows, he = [rows[i] for i in order], [he[i] for i in order]
    x0, ip, fp = x0[order], ip[order], fp[order]
    from auvtrack.sweeps.kernel import cores as kernel_cores

    # slices of about SLICE_SECONDS at what a run of this kernel last cost in this process: a whole number of every
    # thread's parts, so that no core idles while another ends a slice, or fewer runs a thread where runs are long;
    # the process's first slice is one run a thread, to measure that cost
    workers = max(1, threads or kernel_cores())
    whole = SLICE_RUNS * workers

    def slice_for(per_run: float) -> int:
        fit = int(SLICE_SECONDS / max(per_run, 1e-9))
        return fit // whole * whole if fit >= whole else max(workers, fit // workers * workers)

    cost = _RUN_COST.get(module.__name__)
    done, size = 0, workers if cost is None else slice_for(cost)
    while done < len(rows):  # Ctrl-C and SIGTERM are acted on between two slices
        interrupts.checkpoint()
        began, end = time.perf_counter(), min(len(rows), done + size)
        _fill(module, spec, rows[done:end], he[done:end], module.integrate_batch(
            x0[done:end], ip[done:end], fp[done:end], threads=threads), (time.perf_counter() - began) / (end - done))
        per_run = (time.perf_counter() - began) / (end - done)  # the rows simulate re-made included
        _RUN_COST[module.__name__] = per_run
        size = slice_for(per_run)
        done = end


def _fill(module, spec: SweepSpec, rows: list[dict[str, Any]], he: list, out, each: float) -> None:
    for row, mask, values in zip(rows, he, out):
        v = dict(zip(module.OUTPUTS, values.tolist()))
        if v["status"] == 0:
            row.update(status="ok", message="completed")
        elif v["status"] == 1:  # stopped at gimbal lock, as integrate stops it: the samples up to there
            row.update(status="failed", message=gimbal_lock_message(v["theta_lock"], v["t_lock"]))
        else:  # step limit, step too small, a thrust limit: SciPy's run gives the exact time and message
            _simulated(row, spec.scenario(row["run"]))
            continue
        row.update(engine="compiled", wall_time_s=each)
        row.update(module.row_metrics(v, mask))
