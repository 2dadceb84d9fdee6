"""Speed of the dynamic cascade: prints numbers, asserts nothing.

    python benchmarks/bench_dynamic.py [REPEATS]

A 200-s run of ``exercise3-dynamic`` (Figure 6 AUV on the REMUS hull: kinematic
law, computed-torque velocity loop, allocation, Fossen's model) integrated by
RK45 at rtol = atol = 1e-6, the integration alone (``core.solve``, what
``summary.json`` reports as wall_time_s); then the cost of one right-hand-side
call and of its parts. Also ``exercise1-dynamic`` (BlueROV2 Heavy, k = 6).
The machine's load changes these numbers: the float-operation line calibrates.
"""

from __future__ import annotations

import statistics
import sys
import timeit

import numpy as np

import auvtrack
from auvtrack.simulation.core import solve


def per_call(fn, n: int = 2000) -> float:
    """Best seconds per call of ``fn()`` over three batches of ``n``."""
    return min(timeit.repeat(fn, number=n, repeat=3)) / n


def costs(loop, t: float, x: np.ndarray) -> tuple[float, float, float, float]:
    """Seconds per call of the whole right-hand side and of its parts, at a state of the run."""
    velocity, allocation = loop.stages
    xs = x.tolist()
    cmd = velocity(t, xs)
    u = allocation(t, xs, cmd)
    return (per_call(lambda: loop(t, x)), per_call(lambda: velocity(t, xs)),
            per_call(lambda: allocation(t, xs, cmd)), per_call(lambda: loop.plant.rhs(t, xs, u)))


def main(repeats: int = 3) -> None:
    flop = min(timeit.repeat("a * b + c", setup="a, b, c = 1.1, 2.2, 3.3", number=200_000, repeat=5)) / 200_000
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}; one float multiply-add: {flop * 1e9:.0f} ns "
          f"(about 25 ns on an idle core); best and median of {repeats} runs")
    for name in ("exercise3-dynamic", "exercise1-dynamic"):
        sc = auvtrack.load(name).with_simulation(t_final=200.0, rtol=1e-6, atol=1e-6, method="RK45")
        sim = sc.simulation
        loop = sc.closed_loop()
        x0 = loop.initial_state(sc.initial_pose)
        max_step = 1.0 / max(sc.gain + sc.dynamics.velocity_gain)
        walls = []
        for _ in range(repeats):
            tr = solve(loop, x0, sim.t_final, sim.sample, method=sim.method, rtol=sim.rtol, atol=sim.atol,
                       max_step=max_step)
            walls.append(tr.wall_time)
        mid = len(tr.t) // 2
        one, law, alloc, plant = costs(loop, float(tr.t[mid]), np.asarray(tr.states[mid]))
        print(f"{name}: 200 s in {min(walls):.3f} s (median {statistics.median(walls):.3f} s), status {tr.status}, "
              f"{tr.nfev} right-hand-side calls, {tr.steps} steps")
        print(f"  one call {one * 1e6:.0f} us = velocity law (kinematic law, its rate, computed torque, model forces) "
              f"{law * 1e6:.0f} us + allocation {alloc * 1e6:.0f} us + plant {plant * 1e6:.0f} us + loop; "
              f"integrator overhead {(min(walls) / tr.nfev - one) * 1e6:.0f} us per call")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
