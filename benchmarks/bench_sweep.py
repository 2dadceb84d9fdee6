"""Throughput of sweeps: prints numbers, asserts nothing.

    python benchmarks/bench_sweep.py [RUNS]

1. The cost of one run of ``exercise3`` (200 s, rtol = atol = 1e-6) through
   ``simulate``: integration and whole call, right-hand-side evaluations and the
   cost of one in Python.
2. The compiled kernel: first-call time in this process (compilation, or
   loading it from the on-disk cache), then the integration alone per run.
3. A sweep of RUNS runs (default 10,000) with the current and the start varied,
   ``engine="auto"``: in this process, then on a LocalCluster of 2 workers
   (cluster start-up reported apart), runs per second and per core.
"""

from __future__ import annotations

import os
import sys
import time
import tomllib

import numpy as np

import auvtrack
from auvtrack.scenario import builtin_text, from_document
from auvtrack.sweeps import kernel, parse_sweep
from auvtrack.sweeps.engine import run_sweep
from auvtrack.sweeps.executors import DaskExecutor

TEXT = builtin_text("exercise3").replace("rtol = 1e-10", "rtol = 1e-6").replace("atol = 1e-10", "atol = 1e-6")
SWEEP = """
[sweep]
runs = {runs}
seed = 1
[sweep.vary]
"current.velocity" = {{ uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }}
"initial.position" = {{ normal = [[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]] }}
"""


def main(runs: int = 10_000) -> None:
    print(f"auvtrack {auvtrack.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.1f}")
    sc = from_document(tomllib.loads(TEXT), "exercise3")
    start = time.perf_counter()
    res = auvtrack.simulate(sc)
    whole = time.perf_counter() - start
    loop = sc.closed_loop()
    x0 = np.asarray(sc.initial_pose, dtype=float)
    n = 20_000
    start = time.perf_counter()
    for i in range(n):
        loop(0.01 * i, x0)
    per_rhs = (time.perf_counter() - start) / n
    print(f"simulate, exercise3 {sc.simulation.method} rtol 1e-6: integration {res.wall_time * 1e3:.0f} ms, whole call "
          f"{whole * 1e3:.0f} ms, {res.nfev} evaluations ({res.steps} steps, max_step 1/gain = 0.1 s), "
          f"{per_rhs * 1e6:.1f} us per Python evaluation")

    _, ip, fp = kernel.pack(sc)
    start = time.perf_counter()
    kernel.integrate_batch(x0[None], ip[None], fp[None])
    warm = time.perf_counter() - start
    batch = 200
    start = time.perf_counter()
    kernel.integrate_batch(np.repeat(x0[None], batch, 0), np.repeat(ip[None], batch, 0), np.repeat(fp[None], batch, 0))
    per_run = (time.perf_counter() - start) / batch
    print(f"kernel: first call {warm:.2f} s (compilation, or loading from the disk cache); integration alone "
          f"{per_run * 1e3:.2f} ms a run ({res.nfev / per_run / 1e6:.1f} M evaluations/s), "
          f"{whole / per_run:.0f} x simulate")

    spec = parse_sweep(tomllib.loads(TEXT + SWEEP.format(runs=runs)), "exercise3")
    outcome = run_sweep(spec)
    rate = outcome.made / outcome.wall_time
    print(f"sweep in-process: {outcome.made} runs in {outcome.wall_time:.1f} s, {rate:.0f} runs/s "
          f"({1e3 / rate:.2f} ms a run, with building and validating each run's scenario), "
          f"{(outcome.frame['status'] == 'ok').sum()} ok")
    start = time.perf_counter()
    with DaskExecutor.local(2) as executor:
        executor.client.run(lambda: kernel.integrate_batch(x0[None], ip[None], fp[None]) is not None)
        up = time.perf_counter() - start
        outcome2 = run_sweep(spec, executor=executor)
    rate2 = outcome2.made / outcome2.wall_time
    print(f"sweep on a LocalCluster of 2 workers: {outcome2.made} runs in {outcome2.wall_time:.1f} s, "
          f"{rate2:.0f} runs/s, {rate2 / 2:.0f} runs/s per core (cluster start-up and kernel load {up:.1f} s)")
    print(f"projection, 100 cores at {rate2 / 2:.0f} runs/s each: {50 * rate2:.0f} runs/s, 10,000 runs in "
          f"{10_000 / (50 * rate2):.2f} s plus start-up")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10_000)
