"""``auvtrack sweep FILE.toml [--out DIR] [--workers N] [--scheduler ADDRESS]``."""

from __future__ import annotations

import sys
import time
from pathlib import Path

__all__ = ["add_parser", "main"]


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
    cmd.add_argument("--out", metavar="DIR", help="output folder (default out/NAME-sweep); a re-run resumes it")
    where = cmd.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_count, metavar="N", help="run on a local Dask cluster of N processes")
    where.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask cluster at ADDRESS (tcp://HOST:8786)")
    cmd.add_argument("--engine", choices=("auto", "scipy"), default="auto",
                     help="auto: the compiled batch integrator where it applies (default); scipy: simulate every run")
    cmd.add_argument("--force", action="store_true", help="also write into an existing folder auvtrack did not make "
                     "(only a sweep's own files are replaced there)")
    cmd.add_argument("--chunk-size", type=_count, metavar="N", help="runs per task (default: 4 tasks a worker, "
                     "at most 256)")


def main(args) -> int:
    """Run the sweep; exit 0 when it completed, 130 when interrupted (finished rows are kept)."""
    entered = time.perf_counter()
    from auvtrack.cli.progress import progress_bar
    from auvtrack.sweeps import load_sweep
    from auvtrack.sweeps.engine import run_sweep
    from auvtrack.sweeps.executors import executor_for
    from auvtrack.sweeps.outputs import sweep_summary, write_outputs
    from auvtrack.sweeps.runs import warm_up
    from auvtrack.sweeps.store import sweep_folder

    spec = load_sweep(args.scenario)
    out = Path(args.out) if args.out else Path("out") / f"{spec.name}-sweep"
    with sweep_folder(out, force=args.force) as folder:
        with executor_for(args.workers, args.scheduler) as executor:
            ready = warm_up(spec, _announce) if args.engine == "auto" and executor.workers == 1 \
                and executor.threads is None else None
            if ready is not None:
                print(f"compiled kernel ready in {ready:.2f} s (loaded from the disk cache, or compiled on first use)")
            start_up = time.perf_counter() - entered
            with progress_bar(spec.total, "sweep", unit="runs") as update:
                outcome = run_sweep(spec, out=out, executor=executor, chunk_size=args.chunk_size, progress=update,
                                     engine=args.engine, admitted=True)
        summary = sweep_summary(outcome.frame, spec, wall_time=outcome.wall_time, made=outcome.made,
                                skipped=outcome.skipped, workers=outcome.workers, interrupted=outcome.interrupted)
        summary["kernel_ready_s"] = ready
        summary["start_up_s"] = start_up  # from the command's start to its first run: imports, checks, kernel
        written = write_outputs(out, outcome.frame, spec, summary)
        for name in ("sweep.json", *written):
            folder.record(name)
    counts = ", ".join(f"{v} {k}" for k, v in summary["counts"].items()) or "no runs"
    rate = f", {summary['runs_per_second']:.4g} runs/s" if summary["runs_per_second"] else ""
    print(f"{spec.name}: {summary['runs_done']} of {spec.total} runs ({counts}); {outcome.made} made in "
          f"{outcome.wall_time:.3g} s on {outcome.workers} worker(s){rate}, {outcome.skipped} already done")
    print(f"wrote {out}/: {', '.join(written)}")
    if outcome.interrupted:
        print("interrupted: the finished runs are kept; the same command resumes", file=sys.stderr)
        return 130
    return 0


def _announce() -> None:
    print("making the compiled kernel ready: Numba compiles it once after an install (about a minute on this "
          "project's 2 cores), then loads it from the disk cache ...", flush=True)
