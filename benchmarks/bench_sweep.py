"""Throughput of sweeps against the targets of issue 12: prints numbers, asserts nothing.

    python benchmarks/bench_sweep.py [RUNS] [DYNAMIC_RUNS]

1. One run of ``exercise3`` (200 s, DOP853, rtol = atol = 1e-6) through
   ``simulate``: integration, evaluations, the cost of one in Python.
2. The compiled kernel: its first call in this process (loading it from the
   disk cache, or compiling it), then the integration alone, on one thread
   (CPU time per run and per evaluation) and on every core (a thread each).
3. A sweep of RUNS runs (default 10,000; target: at most 20 s on 2 cores) with
   the current and the start varied, in this process (the kernel's threads on
   every core), then on a LocalCluster of 2 single-threaded workers (start-up
   apart).
4. ``exercise3-dynamic``: one run through ``simulate``, then a sweep of
   DYNAMIC_RUNS runs (default 1,000; target: at most 20 s), current and start
   varied.
5. ``auvtrack sweep`` twice on a small sweep file, as a user types it: the wall
   time of each invocation minus its runs' (start-up: imports, loading the
   kernel from the disk cache; target: under 2 s on the second).

Every line gives the load average: the 2 cores are shared, so wall times are
of this load; CPU times (``process_time``) are less sensitive to it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.simulation.budget import effective_max_step
from auvtrack.sweeps import dynamic_kernel, kernel, parse_sweep
from auvtrack.sweeps.engine import run_sweep
from auvtrack.sweeps.executors import DaskExecutor

TEXT = builtin_text("exercise3").replace("rtol = 1e-10", "rtol = 1e-6").replace("atol = 1e-10", "atol = 1e-6")
SWEEP = """
[sweep]
runs = {runs}
seed = 1
[sweep.vary]
"current.velocity" = {{ uniform = {current} }}
"initial.position" = {{ normal = {start} }}
"""
KINEMATIC = dict(current="[[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]]", start="[[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]]")
DYNAMIC = builtin_text("exercise3-dynamic")
# E starts near the reference (0.02 m), as exercise3-dynamic's own start, so that no thruster saturates
DYNAMIC_VARY = dict(current="[[-0.05, -0.05, 0.0], [0.15, 0.1, 0.0]]", start="[[-0.5, -2.0, -3.0], [0.02, 0.02, 0.02]]")


def load() -> str:
    return f"[load {os.getloadavg()[0]:.1f}]"


def kernel_alone(sc, pack, runs: int) -> None:
    """First call, then one thread (CPU time) and every core (wall time) on ``runs`` copies of one run."""
    x0, ip, fp = pack(sc)
    start = time.perf_counter()
    first = kernel.integrate_batch(x0[None], ip[None], fp[None])[0]
    warm = time.perf_counter() - start
    batch = [np.repeat(a[None], runs, 0) for a in (x0, ip, fp)]
    nfev = first[kernel.OUTPUTS.index("nfev")]
    cpu = time.process_time()
    kernel.integrate_batch(*batch, threads=1)
    one = (time.process_time() - cpu) / runs
    start = time.perf_counter()
    kernel.integrate_batch(*batch)
    every = (time.perf_counter() - start) / runs
    print(f"  kernel: first call {warm:.2f} s (loaded from the disk cache, or compiled); one thread {one * 1e3:.2f} "
          f"ms CPU a run ({one / nfev * 1e9:.0f} ns an evaluation, {int(nfev)} evaluations); "
          f"{kernel.cores()} threads {every * 1e3:.2f} ms wall a run {load()}")


def sweep_here(text: str, name: str) -> None:
    spec = parse_sweep(tomllib.loads(text), name)
    cpu = time.process_time()
    outcome = run_sweep(spec)
    cpu = time.process_time() - cpu
    frame = outcome.frame
    remade = frame[frame["engine"] == "scipy"]
    print(f"  sweep in this process, {outcome.made} runs: {outcome.wall_time:.1f} s, {outcome.runs_per_second:.0f} "
          f"runs/s, {1e3 / outcome.runs_per_second:.2f} ms a run ({cpu / outcome.made * 1e3:.2f} ms CPU a run, "
          f"building the runs included) {load()}")
    print(f"    status {frame['status'].value_counts().to_dict()}; {len(remade)} runs re-made by simulate "
          f"(gimbal lock or a thrust limit), {remade['wall_time_s'].sum():.1f} s of their integration")


def sweep_on_cluster(text: str, name: str) -> float:
    spec = parse_sweep(tomllib.loads(text), name)
    start = time.perf_counter()
    with DaskExecutor.local(2) as executor:
        executor.client.run(kernel.warm)
        up = time.perf_counter() - start
        outcome = run_sweep(spec, executor=executor)
    rate = outcome.runs_per_second
    print(f"  sweep on a LocalCluster of 2 single-threaded workers, {outcome.made} runs: {outcome.wall_time:.1f} s, "
          f"{rate:.0f} runs/s, {rate / 2:.0f} runs/s per core (start-up and kernel load {up:.1f} s) {load()}")
    return rate


def command_start_up(runs: int = 20) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "ex3.toml"
        path.write_text(TEXT + SWEEP.format(runs=runs, **KINEMATIC))
        for attempt in ("first", "second"):
            out = Path(tmp) / f"out-{attempt}"
            start = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "auvtrack", "sweep", str(path), "--out", str(out)],
                                  capture_output=True, text=True)
            wall = time.perf_counter() - start
            if done.returncode != 0:
                print(f"  auvtrack sweep failed: {done.stderr.strip()}")
                return
            summary = json.loads((out / "summary.json").read_text())
            runs_s, start_s = summary["wall_time_s"], summary["start_up_s"]
            print(f"  auvtrack sweep, {attempt} invocation ({runs} runs): {wall:.2f} s in all; "
                  f"start-up {start_s:.2f} s "
                  f"(imports, checks, kernel ready in {summary['kernel_ready_s']:.2f} s), runs {runs_s:.2f} s, "
                  f"tables, figure and report {wall - start_s - runs_s:.2f} s {load()}")


def one_scenario(text: str, name: str, pack, sweep: str) -> None:
    """One run through simulate, the kernel alone, then the sweep in this process."""
    sc = from_document(tomllib.loads(text), name)
    res = auvtrack.simulate(sc)
    print(f"{name}, {sc.simulation.method} rtol {sc.simulation.rtol:g}, {sc.simulation.t_final:g} s: simulate "
          f"{res.wall_time * 1e3:.0f} ms of integration, {res.nfev} evaluations in {res.steps} steps "
          f"(max_step {effective_max_step(sc):g} s), {res.wall_time / res.nfev * 1e6:.1f} us an evaluation {load()}")
    kernel_alone(sc, pack, 200)
    sweep_here(text + sweep, name)


def main(runs: int = 10_000, dynamic_runs: int = 1_000) -> None:
    import numba

    print(f"auvtrack {auvtrack.__version__}, python {sys.version.split()[0]}, numba {numba.__version__}, "
          f"{os.cpu_count()} cores {load()}")
    one_scenario(TEXT, "exercise3", kernel.pack, SWEEP.format(runs=runs, **KINEMATIC))
    rate = sweep_on_cluster(TEXT + SWEEP.format(runs=runs, **KINEMATIC), "exercise3")
    one_scenario(DYNAMIC, "exercise3-dynamic", dynamic_kernel.pack, SWEEP.format(runs=dynamic_runs, **DYNAMIC_VARY))
    command_start_up()
    print(f"projection, 100 cores at {rate / 2:.0f} exercise3 runs/s each: {50 * rate:.0f} runs/s, 10,000 runs in "
          f"{10_000 / (50 * rate):.2f} s plus start-up")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
