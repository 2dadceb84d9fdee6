"""Running a sweep: pending runs cut into chunks, chunks on an executor, rows kept as they come."""

from __future__ import annotations

import functools
import math
import numbers
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from auvtrack.errors import ConfigError
from auvtrack.simulation import interrupts
from auvtrack.sweeps.executors import InProcess
from auvtrack.sweeps.runs import ENGINES, run_chunk
from auvtrack.sweeps.spec import SweepSpec
from auvtrack.sweeps.store import ChunkStore, fingerprint, numeric

__all__ = ["SweepRun", "run_sweep", "chunks_of", "default_chunk_size", "check_options", "ok_metrics_only", "identity",
           "spec_from_identity"]


@dataclass
class SweepRun:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    frame : pandas.DataFrame
        One row per finished run (those of earlier invocations in ``out`` too), ordered by run.
    made, skipped : int
        Runs made now; runs found already done in ``out``.
    wall_time : float
        Seconds spent making the runs of this invocation.
    interrupted : bool
        Ctrl-C stopped it; the rows of the finished chunks are kept.
    workers : int
    """

    frame: object
    made: int
    skipped: int
    wall_time: float
    interrupted: bool
    workers: int

    @property
    def runs_per_second(self) -> float:
        return self.made / self.wall_time if self.wall_time > 0 else math.nan


def default_chunk_size(pending: int, workers: int) -> int:
    """At least four chunks per worker, at most 256 runs a chunk."""
    return max(1, min(256, math.ceil(pending / (4 * workers))))


def chunks_of(indices: list[int], size: int) -> list[list[int]]:
    """Consecutive pieces of at most ``size`` indices."""
    return [indices[i: i + size] for i in range(0, len(indices), size)]


def run_sweep(
    spec: SweepSpec,
    *,
    out: str | Path | None = None,
    executor=None,
    chunk_size: int | None = None,
    progress: Callable[[float], None] | None = None,
    chunk_fn: Callable | None = None,
    engine: str = "auto",
    admitted: bool = False,
) -> SweepRun:
    """Make every run of ``spec`` not already in ``out``.

    Parameters
    ----------
    spec : SweepSpec
    out : path, optional
        Folder for the chunk files (resume); rows are only kept in memory without it.
    executor : InProcess or DaskExecutor, optional
        Where chunks run (default: in this process).
    chunk_size : int, optional
        Runs per chunk (default :func:`default_chunk_size`).
    progress : callable, optional
        Called with the number of finished runs (skipped ones included).
    chunk_fn : callable, optional
        ``chunk_fn(spec, indices) -> rows``; default :func:`~auvtrack.sweeps.runs.run_chunk`.
    engine : {"auto", "scipy"}
        Passed to :func:`~auvtrack.sweeps.runs.run_chunk`: the compiled kernel where it applies, or never.
    admitted : bool
        ``out`` is a :func:`~auvtrack.sweeps.store.sweep_folder` the caller holds (refusals and lock done).
    """
    import pandas as pd

    check_options(chunk_size=chunk_size, engine=engine)
    executor = executor or InProcess()
    store = None
    done: set[int] = set()
    if out is not None:
        store = ChunkStore(out, identity(spec), admitted=admitted, columns=spec.columns())
        done = store.done()
    pending = [k for k in range(spec.total) if k not in done]
    size = int(chunk_size) if chunk_size else default_chunk_size(len(pending), executor.workers)
    threads = getattr(executor, "threads", None)
    fn = functools.partial(chunk_fn, spec) if chunk_fn else functools.partial(run_chunk, spec, engine=engine,
                                                                            threads=threads)
    rows: list[dict] = []
    finished = len(done)
    interrupted = False
    start = time.perf_counter()
    if progress is not None:
        progress(finished)
    try:
        for chunk_rows in executor.map_unordered(fn, chunks_of(pending, size)):
            if store is not None:
                store.write(chunk_rows)
            rows.extend(chunk_rows)
            finished += len(chunk_rows)
            if progress is not None:
                progress(finished)
            interrupts.checkpoint()  # a Ctrl-C or SIGTERM during the chunk stops the sweep here, rows kept
    except KeyboardInterrupt:
        interrupted = True
        interrupts.consume()  # acted on: a second signal stops the writing of the tables (each file whole)
    wall = time.perf_counter() - start
    made = finished - len(done)
    if store is not None:
        frame = store.read()
    else:
        frame = pd.DataFrame(rows).sort_values("run", ignore_index=True) if rows else pd.DataFrame({"run": []})
    return SweepRun(ok_metrics_only(frame, spec), made, len(done), wall, interrupted, executor.workers)


def check_options(*, chunk_size=None, engine: str = "auto") -> None:
    """Refuse a ``chunk_size`` or ``engine`` the command line would refuse.

    Raises
    ------
    ConfigError
        Naming the parameter (``chunk_size``, ``engine``).
    """
    if chunk_size is not None and (not isinstance(chunk_size, numbers.Integral) or isinstance(chunk_size, bool)
                                   or chunk_size < 1):
        raise ConfigError("chunk_size", f"must be a whole number >= 1 (runs per task), got {chunk_size!r}")
    if engine not in ENGINES:
        raise ConfigError("engine", f"must be one of {', '.join(repr(e) for e in ENGINES)}, got {engine!r}")


def ok_metrics_only(frame, spec: SweepSpec):
    """The frame with the metrics of runs not ok blanked (NaN), so that no mean mixes them in.

    A run stopped at gimbal lock has metrics over the part it ran, which are
    not comparable with a whole run's; its ``status``, ``message`` and
    ``t_end`` say where and why it stopped (``auvtrack run FILE --sweep-run K``
    makes it again in full). The chunk files keep the rows as made.
    """
    import numpy as np

    if "status" not in frame.columns or frame.empty:
        return frame
    keep = {"run", "grid", "sample", "status", "message", "engine", "t_end", "nfev", "steps", "wall_time_s", "xe_end",
            "ye_end", "ze_end",
            *spec.columns()}
    metrics = [c for c in frame.columns if c not in keep and numeric(frame[c])]
    bad = frame["status"] != "ok"
    if metrics and bad.any():
        frame = frame.copy()
        frame.loc[bad, metrics] = np.nan
    return frame


def identity(spec: SweepSpec) -> dict:
    """What ``sweep.json`` holds: the sweep's fingerprint (each chunk carries it too), name, size and the sweep."""
    return {"fingerprint": fingerprint({"sweep": _identity(spec)}), "scenario": spec.name, "runs_total": spec.total,
            "sweep": _identity(spec)}


def spec_from_identity(held: dict, name: str) -> SweepSpec:
    """The :class:`SweepSpec` a ``sweep.json`` was written for, checked against its fingerprint.

    Raises
    ------
    ConfigError
        The record holds no sweep, or not the one of its fingerprint.
    """
    from auvtrack.sweeps.vary import Vary

    record = held.get("sweep") if isinstance(held, dict) else None
    unreadable = ConfigError("", "sweep.json holds no sweep this version of auvtrack can read")
    if not isinstance(record, dict):
        raise unreadable
    try:
        vary = []
        for key, kind, params in record["vary"]:
            vector = any(isinstance(p, list) for p in params)
            values = tuple(tuple(p) if isinstance(p, list) else p for p in params)
            size = len(values[0]) if vector else None
            vary.append(Vary(key, kind, values, size))
        spec = SweepSpec(base=record["base"], name=name, vary=tuple(vary), runs=record["runs"], seed=record["seed"])
    except (KeyError, TypeError, ValueError, IndexError):
        raise unreadable from None
    if identity(spec)["fingerprint"] != held.get("fingerprint"):
        raise ConfigError("", "sweep.json: its sweep does not match its fingerprint (edited by hand?)")
    return spec


def _identity(spec: SweepSpec) -> dict:
    """What makes two sweeps the same: the base document, the varied keys, runs and seed."""
    return {"base": spec.base, "vary": [(v.key, v.kind, v.params) for v in spec.vary], "runs": spec.runs,
            "seed": spec.seed}
