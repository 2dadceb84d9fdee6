"""``auvtrack sweep FILE.toml [--out DIR] [--workers N] [--scheduler ADDRESS]``."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from auvtrack.cli.options import path_option

__all__ = ["add_parser", "main", "BUDGET_WARNING_S", "CHECK_NOTE_TRIALS"]

#: A sweep whose runs could take longer than this in all, each at its ``simulation.max_wall_time``, is warned of.
BUDGET_WARNING_S = 3600.0
#: Checking more values than this is announced (about 15 ms a value), with a bar on a terminal.
CHECK_NOTE_TRIALS = 200


def _count(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return value


def add_parser(sub) -> None:
    """The ``sweep`` sub-command's options."""
    cmd = sub.add_parser("sweep", help="run a scenario's [sweep]: many runs, a table of their metrics")
    cmd.add_argument("scenario", metavar="FILE.toml", help="scenario file with a [sweep] table")
    cmd.add_argument("--out", type=path_option, metavar="DIR",
                     help="output folder (default out/NAME-sweep); a re-run resumes it")
    where = cmd.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_count, metavar="N", help="run on a local Dask cluster of N processes")
    where.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask cluster at ADDRESS (tcp://HOST:8786)")
    cmd.add_argument("--engine", choices=("auto", "scipy"), default="auto",
                     help="auto: the compiled batch integrator where it applies (default); scipy: simulate every run")
    cmd.add_argument("--force", action="store_true", help="also write into an existing folder auvtrack did not make "
                     "(only a sweep's own files are replaced there; never a run's folder)")
    cmd.add_argument("--chunk-size", type=_count, metavar="N", help="runs per task (default: 4 tasks a worker, "
                     "at most 256)")


def _load(path: str):
    """The sweep of ``path``, its values checked with a note and a bar when that takes long."""
    from auvtrack.cli.progress import progress_bar
    from auvtrack.scenario.reader import read_document
    from auvtrack.sweeps.spec import parse_sweep

    document, name = read_document(path)
    spec = parse_sweep(document, name, check=False)
    trials = len(spec.trials())
    if trials <= CHECK_NOTE_TRIALS:
        spec.check()
        return spec
    every = sum(len(v.trial_values()) for v in spec.vary)
    subset = f" (a spread subset of its {every:,}; the others are checked as their runs are built)" \
        if every > trials else ""
    print(f"checking the sweep: {trials:,} values{subset}, each loads a scenario ...", file=sys.stderr, flush=True)
    with progress_bar(trials, "checking", unit="values") as update:
        spec.check(lambda done, total: update(done))
    return spec


def budget_warning(spec) -> str | None:
    """A warning when the sweep's runs, each at its wall-time budget, could take more than an hour; else None."""
    from auvtrack.scenario.reader import from_document

    try:
        budget = float(from_document(spec.base, spec.name).simulation.max_wall_time)
    except (AttributeError, TypeError, ValueError):
        return None
    worst = spec.total * budget
    if not worst > BUDGET_WARNING_S:
        return None
    hours = "unbounded" if worst == float("inf") else f"{worst / 3600:.3g} h"
    return (f"warning: {spec.total:,} runs, each allowed {budget:g} s of integration (simulation.max_wall_time): "
            f"at worst {hours} in all (most runs take far less); Ctrl-C or SIGTERM stops it within a second with "
            "the finished runs kept, and the same command resumes")


def main(args) -> int:
    """Run the sweep; exit 0 when it completed, 130 when interrupted (finished rows are kept)."""
    entered = time.perf_counter()
    from auvtrack.cli.progress import progress_bar
    from auvtrack.simulation import interrupts
    from auvtrack.sweeps.engine import run_sweep
    from auvtrack.sweeps.executors import executor_for
    from auvtrack.sweeps.outputs import failure_reasons, sweep_summary, write_outputs
    from auvtrack.sweeps.runs import warm_up
    from auvtrack.sweeps.store import sweep_folder

    spec = _load(args.scenario)
    warning = budget_warning(spec)
    if warning:
        print(warning, file=sys.stderr)
    out = Path(args.out) if args.out else Path("out") / f"{spec.name}-sweep"
    with sweep_folder(out, force=args.force) as folder:
        with executor_for(args.workers, args.scheduler) as executor:
            interrupts.checkpoint()
            ready = warm_up(spec, _announce) if args.engine == "auto" and executor.workers == 1 \
                and executor.threads is None else None
            if ready is not None:
                print(ready.describe(), flush=True)
            start_up = time.perf_counter() - entered
            with progress_bar(spec.total, "sweep", unit="runs") as update:
                outcome = run_sweep(spec, out=out, executor=executor, chunk_size=args.chunk_size, progress=update,
                                    engine=args.engine, admitted=True)
        summary = sweep_summary(outcome.frame, spec, wall_time=outcome.wall_time, made=outcome.made,
                                skipped=outcome.skipped, workers=outcome.workers, interrupted=outcome.interrupted)
        summary["kernel_ready_s"] = ready.seconds if ready is not None else None
        summary["kernel_compiled_functions"] = ready.compiled if ready is not None else None
        summary["start_up_s"] = start_up  # from the command's start to its first run: imports, checks, kernel
        # interrupted: the tables at once, not the picture and the page (seconds of drawing after a Ctrl-C);
        # `auvtrack plot DIR` / `report DIR` make them from the kept chunks
        only = ("runs.parquet", "runs.csv", "summary.json") if outcome.interrupted else None
        written = write_outputs(out, outcome.frame, spec, summary, record=folder.record, only=only)
        folder.record("sweep.json")
    counts = ", ".join(f"{v} {k}" for k, v in summary["counts"].items()) or "no runs"
    rate = f", {summary['runs_per_second']:.4g} runs/s" if summary["runs_per_second"] else ""
    print(f"{spec.name}: {summary['runs_done']} of {spec.total} runs ({counts}); {outcome.made} made in "
          f"{outcome.wall_time:.3g} s on {outcome.workers} worker(s){rate}, {outcome.skipped} already done")
    for line in failure_reasons(outcome.frame):
        print(line)
    print(f"wrote {out}/: {', '.join(written)}")
    if outcome.interrupted:
        print(f"interrupted: the finished runs are kept; the same command resumes (auvtrack plot {out} draws "
              "sweep.png of what is done)", file=sys.stderr)
        return interrupts.exit_status(interrupts.received() or 2)  # 130 for Ctrl-C, 143 for SIGTERM
    return 0


def _announce() -> None:
    print("making the compiled kernel ready: from the disk cache, or compiled by Numba where there is none (once "
          "after an install: 20-35 s on this project's 2 cores when idle) ...", flush=True)
