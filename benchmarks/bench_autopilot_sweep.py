"""A sweep of remus100-autopilot (200 s each, the current varied): compiled kernel against SciPy; prints only.

    python benchmarks/bench_autopilot_sweep.py [RUNS] [SCIPY_RUNS]

1. The compiled autopilot kernel made ready (loaded from the disk cache, or compiled).
2. RUNS runs (default 1,000) through ``run_sweep`` with ``engine="auto"``: wall and CPU time, the engines
   that made the rows, how many saturated a fin (the current varied by +-0.8 m/s in x and y).
3. SCIPY_RUNS of the same runs (default 10) with ``engine="scipy"`` (``simulate``, as every autopilot run of a
   sweep was made before), and the same runs with LSODA (the fin scenarios' default): seconds a run.
4. The largest difference between the rows of both engines over those runs, column by column.

Every line gives the load average: the 2 cores are shared, so wall times are of this load.
"""

from __future__ import annotations

import sys
import time
import tomllib

from bench_survey_sweep import load, timed_sweep

from auvtrack.scenario.reader import builtin_text
from auvtrack.sweeps import parse_sweep
from auvtrack.sweeps.runs import run_chunk

SWEEP = """
[sweep]
runs = {runs}
seed = 1
[sweep.vary]
"current.velocity" = {{ uniform = [[-0.8, -0.8, 0.0], [0.8, 0.8, 0.0]] }}  # m/s: strong ones saturate a fin
"""


def spec_of(runs: int, method: str = "RK45"):
    text = builtin_text("remus100-autopilot").replace('method = "RK45"', f'method = "{method}"')
    return parse_sweep(tomllib.loads(text + SWEEP.format(runs=runs)), "remus100-autopilot")


def main(runs: int = 1000, scipy_runs: int = 10) -> None:
    spec = spec_of(runs)
    timed_sweep(spec, runs)
    picked = list(range(scipy_runs))
    for method in ("RK45", "LSODA"):
        start = time.perf_counter()
        slow = run_chunk(spec_of(runs, method), picked, engine="scipy")
        each = (time.perf_counter() - start) / scipy_runs
        print(f"3. simulate, {method}: {each * 1e3:.0f} ms a run; {runs} runs would take {runs * each:.0f} s on one "
              f"core ({load()})")
        if method == "RK45":
            reference = slow
    fast = run_chunk(spec, picked, engine="auto")
    gaps: dict[str, float] = {}
    for a, b in zip(fast, reference):
        for key, value in b.items():
            if isinstance(value, float) and key != "wall_time_s":
                gaps[key] = max(gaps.get(key, 0.0), abs(a[key] - value))
    print(f"4. kernel rows against simulate's over {scipy_runs} runs, largest difference per column:")
    for key, gap in gaps.items():
        print(f"   {key:32s} {gap:.3g}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
