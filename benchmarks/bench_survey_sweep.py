"""A sweep of remus100-survey (470 s each, the current varied): compiled kernel against SciPy. Prints, asserts nothing.

    python benchmarks/bench_survey_sweep.py [RUNS] [SCIPY_RUNS]

1. The compiled fin kernel made ready (loaded from the disk cache, or compiled).
2. RUNS runs (default 1,000; issue 17's target: at most 60 s here) through ``run_sweep`` with
   ``engine="auto"``: wall and CPU time, the engines that made the rows, how many saturated (the
   current varied by +-0.2 m/s in x and y: most runs clip the rudder at their start, for up to 6 s).
3. SCIPY_RUNS of the same runs (default 4) with ``engine="scipy"`` (``simulate``, as every run of this
   sweep was made before the kernel covered the REMUS 100): seconds a run, and RUNS of them extrapolated.
4. The rows of both engines side by side for those runs: E's final position and the metrics.

Every line gives the load average: the 2 cores are shared, so wall times are of this load; CPU times
(``process_time`` of this process, whose threads make the compiled runs) are less sensitive to it.
"""

from __future__ import annotations

import os
import sys
import time
import tomllib

from auvtrack.scenario.reader import builtin_text
from auvtrack.sweeps import parse_sweep
from auvtrack.sweeps.engine import run_sweep
from auvtrack.sweeps.runs import run_chunk, warm_up

SWEEP = """
[sweep]
runs = {runs}
seed = 1
[sweep.vary]
"current.velocity" = {{ uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }}  # m/s: most runs clip a fin at first
"""


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def timed_sweep(spec, runs: int) -> None:
    """Steps 1 and 2: the kernel made ready, then the sweep in this process, timed."""
    ready = warm_up(spec)
    print(f"1. {ready.describe() if ready else 'no compiled kernel'} ({load()})")
    wall, cpu = time.perf_counter(), time.process_time()
    result = run_sweep(spec)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    frame = result.frame
    saturated = int((frame["actuators.time_saturated_s"] > 0).sum())
    print(f"2. {runs} runs: {wall:.1f} s wall, {cpu:.1f} s CPU, {wall / runs * 1e3:.1f} ms a run; engines "
          f"{frame['engine'].value_counts().to_dict()}, status {frame['status'].value_counts().to_dict()}, "
          f"{saturated} saturated at some sample ({load()})")


def main(runs: int = 1000, scipy_runs: int = 4) -> None:
    spec = parse_sweep(tomllib.loads(builtin_text("remus100-survey") + SWEEP.format(runs=runs)), "remus100-survey")
    timed_sweep(spec, runs)
    picked = list(range(scipy_runs))
    start = time.perf_counter()
    slow = run_chunk(spec, picked, engine="scipy")
    each = (time.perf_counter() - start) / scipy_runs
    print(f"3. simulate: {each:.2f} s a run; {runs} runs would take {runs * each / 60:.1f} min on one core ({load()})")
    fast = run_chunk(spec, picked, engine="auto")
    print("4. run  engine    |E final - simulate's| (m)  position_error_m.max_last_90pct  actuators.peak_fraction")
    for a, b in zip(fast, slow):
        gap = max(abs(a[c] - b[c]) for c in ("xe_end", "ye_end", "ze_end"))
        print(f"   {a['run']:3d}  {a['engine']:8s}  {gap:.2e}                   "
              f"{a['position_error_m.max_last_90pct']:.6f} / {b['position_error_m.max_last_90pct']:.6f}          "
              f"{a['actuators.peak_fraction']:.6f} / {b['actuators.peak_fraction']:.6f}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
