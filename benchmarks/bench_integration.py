"""Speed of the integration: prints numbers, asserts nothing.

    python benchmarks/bench_integration.py [REPEATS]

Times a 200-s run of ``lecture-program`` at its own tolerances (RK45, RelTol
1e-3, AbsTol 1e-6), the integration alone (what ``summary.json`` reports as
wall_time_s), against a plain NumPy right-hand side that builds 6x6 matrices
at every call (a line-by-line transliteration of the lecture's MATLAB program,
integrated by ``scipy.integrate.solve_ivp``); then the exercises.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import auvtrack
from auvtrack.simulation.integrate import integrate
from auvtrack.simulation.loop import ClosedLoop

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from matlab_transliteration import S0, kinematic_auv  # noqa: E402


def timed(fn, repeats, *args, **kwargs):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn(*args, **kwargs)
        times.append(time.perf_counter() - start)
    return out, min(times), statistics.median(times)


def main(repeats: int = 7) -> None:
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}; best and median of {repeats} runs")
    for name in ("lecture-program", "exercise1", "exercise2", "exercise3"):
        sc = auvtrack.load(name)
        sim = sc.simulation
        loop = ClosedLoop(sc.controller())
        x0 = np.asarray(sc.initial_pose, dtype=float)
        run, best, med = timed(integrate, repeats, loop, (0.0, sim.t_final), x0, method=sim.method,
                               rtol=sim.rtol, atol=sim.atol)
        n = 20000
        start = time.perf_counter()
        for i in range(n):
            loop(0.01 * i, x0)
        per_call = (time.perf_counter() - start) / n
        print(f"{name:16s} {sim.method:6s} rtol {sim.rtol:.0e}: integration best {best * 1e3:7.1f} ms, "
              f"median {med * 1e3:7.1f} ms, nfev {run.nfev:6d}, steps {run.steps:5d}, "
              f"rhs {per_call * 1e6:.2f} us/call")
    sol, best, med = timed(solve_ivp, max(1, repeats // 2), kinematic_auv, (0, 200), S0, rtol=1e-3, atol=1e-6,
                           dense_output=True)
    print(f"{'plain NumPy RHS':16s} RK45   rtol 1e-03: integration best {best * 1e3:7.1f} ms, "
          f"median {med * 1e3:7.1f} ms, nfev {sol.nfev:6d} (the lecture program transliterated)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
