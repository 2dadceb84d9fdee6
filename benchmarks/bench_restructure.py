"""The costs issue 17 is judged by: prints numbers, asserts nothing.

    python benchmarks/bench_restructure.py [--runs N] [--no-compile]

1. Cold compile of each sweep kernel alone and of all of them, in fresh processes with empty ``NUMBA_CACHE_DIR``
   (the autopilot's where the checkout has it).
2. The cost of one right-hand-side call of each built-in closed loop (best of 5 x 20,000 calls).
3. ``simulate`` of the lecture program and of the built-ins (best of 3, compiled code warm).
4. A sweep of N exercise3 runs (default 10,000) as ``benchmarks/bench_sweep.py`` makes it.

Only public names and names that exist before and after the restructuring are used, so the same
file measures an older checkout: ``PYTHONPATH=OLD/src python benchmarks/bench_restructure.py``.
Every line gives the load average: the 2 cores are shared, so wall times are of this load.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

import auvtrack

COLD = """
import sys, time
t0 = time.perf_counter()
from auvtrack.sweeps import dynamic_kernel, fin_kernel, kernel
kinds = dict(kinematic=kernel, thrusters=dynamic_kernel, fins=fin_kernel)
try:
    from auvtrack.sweeps import autopilot_kernel
    kinds["autopilot"] = autopilot_kernel
except ImportError:  # an older checkout
    pass
for name in sys.argv[1:]:
    if name in kinds:
        kinds[name].warm()
print(f"{time.perf_counter() - t0:.1f}")
"""


def load() -> str:
    return "load " + " ".join(f"{v:.1f}" for v in os.getloadavg())


def cold_compile() -> None:
    """Each kernel alone, then all of them, each in a new process with an empty ``NUMBA_CACHE_DIR``."""
    every = ["kinematic", "thrusters", "fins", "autopilot"]
    for kinds in [[k] for k in every] + [every]:
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            t0 = time.perf_counter()
            out = subprocess.run([sys.executable, "-c", COLD, *kinds], env=env, capture_output=True, text=True,
                                 check=True)
            wall = time.perf_counter() - t0
        print(f"cold compile of the {' + '.join(kinds)} kernel: {out.stdout.strip()} s (process {wall:.1f} s) "
              f"[{load()}]", flush=True)


def rhs_costs(names: list[str]) -> None:
    for name in names:
        scenario = auvtrack.load(name)
        loop = scenario.closed_loop()
        x = np.asarray(loop.initial_state(list(scenario.initial_pose)), dtype=float) + 0.01
        loop(0.5, x)
        best = min(timeit.repeat(lambda loop=loop, x=x: loop(0.5, x), number=20_000, repeat=5)) / 20_000
        print(f"{name}: {best * 1e6:.2f} us a right-hand-side call [{load()}]", flush=True)


def simulate_times(names: list[str]) -> None:
    for name in names:
        scenario = auvtrack.load(name)
        result = auvtrack.simulate(scenario)
        best = min(_timed(scenario) for _ in range(3))
        print(f"{name}: simulate {best * 1e3:.0f} ms ({result.nfev} evaluations, integration "
              f"{result.wall_time * 1e3:.0f} ms) [{load()}]", flush=True)


def _timed(scenario) -> float:
    t0 = time.perf_counter()
    auvtrack.simulate(scenario)
    return time.perf_counter() - t0


def sweep(runs: int) -> None:
    from auvtrack.sweeps.engine import run_sweep

    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    import bench_sweep

    text = bench_sweep.TEXT + bench_sweep.SWEEP.format(runs=runs, **bench_sweep.KINEMATIC)
    import tomllib

    from auvtrack.sweeps import kernel, parse_sweep

    kernel.warm()
    spec = parse_sweep(tomllib.loads(text), "exercise3")
    t0, c0 = time.perf_counter(), time.process_time()
    outcome = run_sweep(spec)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"sweep of {runs} exercise3 runs in this process: {wall:.1f} s, {cpu / runs * 1e3:.2f} ms CPU a run "
          f"({outcome.made} made) [{load()}]", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--no-compile", action="store_true")
    args = parser.parse_args()
    print(f"auvtrack from {os.path.dirname(auvtrack.__file__)} [{load()}]")
    if not args.no_compile:
        cold_compile()
    names = ["lecture-program", "exercise1", "exercise3", "exercise1-dynamic", "exercise3-dynamic", "remus100-helix"]
    rhs_costs(names)
    simulate_times(["lecture-program", "exercise3", "exercise3-dynamic"])
    if args.runs:
        sweep(args.runs)


if __name__ == "__main__":
    main()
