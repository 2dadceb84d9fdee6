"""Sweeps in moving water (issue 20): the compiled kernels against ``simulate``. Prints numbers, asserts nothing.

    python benchmarks/bench_ocean_sweep.py [RUNS]

1. ``exercise3-dynamic`` (200 s, the thruster cascade) in a Gauss-Markov current (its own current as the mean,
   sigma 0.01 m/s, T = 20 s), its seed varied over RUNS runs (default 10): the chunk through the compiled
   kernel, then through ``simulate``; the largest difference of E's final position between the two.
2. ``exercise3-dynamic-profile`` (200 s, a depth profile) under JONSWAP waves (Hs = 0.1 m, Tp = 8 s), the
   wave seed varied: the same.
3. ``remus100-survey`` (470 s, the fin cascade) under the same waves, the wave seed varied: the same.

Each line gives the load average (2 cores shared: wall times are of this load).
"""

from __future__ import annotations

import os
import sys
import time
import tomllib

from auvtrack.scenario.reader import builtin_text
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep

RUNS = int(sys.argv[1]) if len(sys.argv) > 1 else 10

GUST = """[current]
kind = "gauss-markov"
mean = [0.1, 0.05, 0.0]
sigma = 0.01
time_constant = 20.0
seed = 1
"""
WAVES = """
[waves]
spectrum = "jonswap"
hs = 0.1
tp = 8.0
direction = 210.0
components = 150
seed = 1
"""


def _current(text: str, current: str) -> str:
    start = text.index("[current]")
    end = text.index("\n[", start + 1) + 1
    return text[:start] + current + text[end:]


def bench(name: str, text: str, key: str) -> None:
    doc = tomllib.loads(text + f'\n[sweep]\n[sweep.vary]\n"{key}" = {list(range(1, RUNS + 1))}\n')
    spec = parse_sweep(doc, name)
    rows = {}
    for engine in ("auto", "scipy"):
        t0 = time.perf_counter()
        rows[engine] = run_chunk(spec, range(spec.total), engine=engine)
        wall = time.perf_counter() - t0
        made = {e: sum(r["engine"] == e for r in rows[engine]) for e in ("compiled", "scipy")}
        print(f"{name}: {RUNS} runs, engine {engine}: {wall:.1f} s ({wall / RUNS:.3f} s a run), made by {made}, "
              f"load {os.getloadavg()[0]:.1f}", flush=True)
    worst = max(abs(a[c] - b[c]) for a, b in zip(rows["auto"], rows["scipy"]) for c in ("xe_end", "ye_end", "ze_end"))
    print(f"{name}: largest difference of E's final position, compiled against simulate: {worst:.2e} m")


if __name__ == "__main__":
    bench("exercise3-dynamic, gust", _current(builtin_text("exercise3-dynamic"), GUST), "current.seed")
    bench("exercise3-dynamic-profile, waves", builtin_text("exercise3-dynamic-profile") + WAVES, "waves.seed")
    bench("remus100-survey, waves", builtin_text("remus100-survey") + WAVES, "waves.seed")
