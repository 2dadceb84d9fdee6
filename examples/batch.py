"""A sweep in worker processes: Exercise 3 from N random initial poses, metrics only.

Each scenario is a copy of the built-in with another initial pose and a short
run; the scenarios travel to the workers by pickling, the metrics come back:

    python examples/batch.py [N] [WORKERS]      (default N = 1000, one worker per CPU)
"""

import sys
import time
from dataclasses import replace

import numpy as np

import auvtrack
from auvtrack.simulation.batch import metrics_of, simulate_many

if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    workers = int(sys.argv[2]) if len(sys.argv) > 2 else None
    base = auvtrack.load("exercise3").with_simulation(t_final=5.0, sample=0.5)
    rng = np.random.default_rng(0)
    # Start within a metre of the spiral's start (E at (0, -2, -3)), heading anywhere.
    starts = rng.uniform(-1.0, 1.0, (n, 3)) + (-0.5, -2.0, -3.0)
    headings = rng.uniform(-np.pi, np.pi, n)
    scenarios = [replace(base, initial_pose=(*p, 0.0, 0.0, psi)) for p, psi in zip(starts, headings)]
    start = time.perf_counter()
    out = simulate_many(scenarios, workers=workers, reduce=metrics_of, chunksize=max(1, n // 50))
    wall = time.perf_counter() - start
    errors = np.array([m["metrics"]["position_error_m"]["final"] for m in out])
    ok = sum(m["status"] == "ok" for m in out)
    print(f"batch: {n} runs, {ok} ok, in {wall:.1f} s; final position error of E: "
          f"median {np.median(errors):.2e} m, worst {errors.max():.2e} m")
