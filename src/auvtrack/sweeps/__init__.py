"""Sweeps and Monte Carlo: many runs of one scenario with some keys varied.

    import auvtrack
    frame = auvtrack.sweep("exercise3", {"controller.gain": [2.0, 5.0],
                                         "current.velocity": {"uniform": [[-0.2, -0.2, 0], [0.2, 0.2, 0]]}},
                           runs=100, seed=1)

The parts: :mod:`.spec` (the ``[sweep]`` table, values of run K), :mod:`.runs`
(one run, one chunk), :mod:`.executors` (in-process or Dask), :mod:`.store`
(chunk files, resume), :mod:`.engine` (chunks on an executor) and
:mod:`.outputs` (tables, summary, figure, report). See ``docs/sweeps.md``.
"""

from __future__ import annotations

import contextlib
import numbers
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from auvtrack.sweeps.spec import SweepSpec

__all__ = ["sweep", "load_sweep", "SweepSpec", "Vary", "parse_sweep"]


def __getattr__(name: str):
    if name in ("SweepSpec", "Vary", "parse_sweep"):  # imported on first use (the CLI imports this package)
        from auvtrack.sweeps import spec

        return getattr(spec, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def load_sweep(name_or_path: str, progress=None) -> SweepSpec:
    """Read a scenario file with a ``[sweep]`` table and validate both.

    Parameters
    ----------
    name_or_path : str
        A built-in name or a file path.
    progress : callable, optional
        ``progress(done, total)`` while the values are checked (:meth:`SweepSpec.check`).

    Raises
    ------
    ConfigError
        The file, the scenario or the ``[sweep]`` table is invalid.
    """
    from auvtrack.scenario.reader import read_document
    from auvtrack.sweeps.spec import parse_sweep

    document, name = read_document(name_or_path)
    return parse_sweep(document, name, progress=progress)


def _document(scenario) -> tuple[dict, str]:
    from auvtrack.errors import ConfigError
    from auvtrack.scenario.reader import Scenario, read_document

    if isinstance(scenario, Scenario):
        if not scenario.document:
            raise ConfigError("", "a scenario to sweep needs its TOML document (load it with auvtrack.load)")
        return scenario.document, scenario.name
    if isinstance(scenario, dict):
        return scenario, "scenario"
    return read_document(str(scenario))


def sweep(
    scenario,
    vary: dict[str, Any],
    *,
    runs: int | None = None,
    seed: int = 0,
    workers: int | None = None,
    scheduler: str | None = None,
    out: str | Path | None = None,
    chunk_size: int | None = None,
    engine: str = "auto",
):
    """Run a scenario many times with some of its keys varied; one row per run.

    Parameters
    ----------
    scenario : Scenario, str or dict
        A loaded scenario, a built-in name or file path, or a TOML document.
    vary : dict
        Dotted scenario key to a list of values (grid) or ``{"uniform": [lo, hi]}``
        / ``{"normal": [mean, sd]}`` (lists per component for vectors): the
        ``[sweep.vary]`` table of a file.
    runs : int, optional
        Samples of the distributions per grid point; omit for a pure grid.
    seed : int
        Root of the random streams (run K is the same in any chunk, on any worker).
    workers : int, optional
        Run on a Dask ``LocalCluster`` of this many processes.
    scheduler : str, optional
        Run on the Dask cluster at this address (``tcp://HOST:8786``).
    out : path, optional
        Write there what ``auvtrack sweep --out`` writes (runs.parquet, runs.csv,
        summary.json, sweep.png, report.html, the chunk files), and skip runs
        already there (a foreign non-empty folder is refused; the folder is
        locked while the sweep runs).
    chunk_size : int, optional
        Runs per task.
    engine : {"auto", "scipy"}
        (Any other value, a ``chunk_size`` or ``workers`` that is not a whole
        number >= 1, is refused, as on the command line.)
        ``auto``: the compiled batch integrator for the runs it covers
        (:mod:`auvtrack.sweeps.kernel`), :func:`~auvtrack.simulation.simulate` for the
        others; ``scipy``: :func:`~auvtrack.simulate` for every run.

    Returns
    -------
    pandas.DataFrame
        Columns ``run``, ``grid``, ``sample``, the varied values (``key[i]``
        per component), ``status`` ("ok", "failed", "invalid"), ``message``,
        ``t_end`` (s), ``nfev``, ``steps``, ``wall_time_s`` (s) and the metrics
        of each run's summary, flattened (``position_error_m.final``, m, ...).
        Ordered by run. The metrics of runs that are not ok are NaN (a run
        stopped at gimbal lock has metrics of a shorter run), so that
        ``frame.mean()`` and the like are over the ok runs.

    Raises
    ------
    ConfigError
        An invalid scenario or sweep, before anything runs.
    """
    from auvtrack.errors import ConfigError
    from auvtrack.sweeps.engine import check_options, run_sweep
    from auvtrack.sweeps.executors import executor_for
    from auvtrack.sweeps.spec import parse_sweep
    from auvtrack.sweeps.store import sweep_folder

    check_options(chunk_size=chunk_size, engine=engine)  # what the command line refuses, refused here alike
    if workers is not None and (not isinstance(workers, numbers.Integral) or isinstance(workers, bool)
                                  or workers < 1):
        raise ConfigError("workers", f"must be a whole number >= 1 (local processes), got {workers!r}")
    workers = None if workers is None else int(workers)
    chunk_size = None if chunk_size is None else int(chunk_size)
    if not isinstance(vary, dict):
        raise ConfigError("sweep.vary", f"expected a dict of dotted keys to grids or distributions, got "
                          f"{type(vary).__name__}")
    document, name = _document(scenario)
    table: dict[str, Any] = {"vary": vary, "seed": seed}
    if runs is not None:
        table["runs"] = runs
    spec = parse_sweep({**{k: v for k, v in document.items() if k != "sweep"}, "sweep": table}, name)
    with contextlib.ExitStack() as stack:
        folder = stack.enter_context(sweep_folder(out)) if out is not None else None
        with executor_for(workers, scheduler) as executor:
            outcome = run_sweep(spec, out=out, executor=executor, chunk_size=chunk_size, engine=engine,
                                admitted=folder is not None)
        if folder is not None:
            from auvtrack.sweeps.outputs import sweep_summary, write_outputs

            summary = sweep_summary(outcome.frame, spec, wall_time=outcome.wall_time, made=outcome.made,
                                    skipped=outcome.skipped, workers=outcome.workers,
                                    interrupted=outcome.interrupted)
            write_outputs(folder.path, outcome.frame, spec, summary, record=folder.record)
            folder.record("sweep.json")
    if outcome.interrupted:
        raise KeyboardInterrupt
    return outcome.frame
