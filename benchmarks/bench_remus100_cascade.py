"""Speed and accuracy of the cascade on the REMUS 100: prints numbers, asserts nothing.

    python benchmarks/bench_remus100_cascade.py [REPEATS]

For ``remus100-helix`` and ``remus100-survey`` (docs/remus100.md): the cost of
one right-hand side of the plant (``Remus100Plant.rhs``) and of the whole closed
loop (kinematic law, computed torque through the fins, allocation, plant), the
integration's wall and CPU time through :func:`auvtrack.simulate`, the error of
E after the first turn and its cross-track part, and the actuators' use.
"""

from __future__ import annotations

import math
import os
import sys
import time
import timeit

import numpy as np

import auvtrack
from auvtrack.references import cross_track as path_cross_track

#: When each scenario's first turn ends, s.
FIRST_TURN = {"remus100-helix": 2 * math.pi / 0.05, "remus100-survey": (160 + 40 * math.pi) / 1.5}


def per_call(fn, number: int = 5000) -> float:
    """Best of five, microseconds per call."""
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e6


def cross_track(scenario, result) -> np.ndarray:
    """|error of E across the reference's tangent|, m, at each sample."""
    error = np.stack([result["err_x"], result["err_y"], result["err_z"]], axis=1)
    return path_cross_track(scenario.reference.path, result.t, error)


def main(repeats: int = 3) -> None:
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores shared)")
    for name, turn in FIRST_TURN.items():
        s = auvtrack.load(name)
        loop = s.closed_loop()
        x = np.array(loop.initial_state(s.initial_pose))
        xs, u = x.tolist(), loop.control(0.0, x.tolist())
        plant_us = per_call(lambda p=loop.plant, xs=xs, u=u: p.rhs(0.0, xs, u))
        loop_us = per_call(lambda f=loop, x=x: f(0.0, x), 2000)
        best = None
        for _ in range(repeats):
            cpu = time.process_time()
            r = auvtrack.simulate(s)
            cpu = time.process_time() - cpu
            if best is None or r.wall_time < best[0].wall_time:
                best = (r, cpu)
        r, cpu = best
        after = r.t >= turn
        error = np.linalg.norm(np.stack([r["err_x"], r["err_y"], r["err_z"]], axis=1), axis=1)
        use = r.actuators()
        print(f"{name}: plant rhs {plant_us:.1f} us, closed loop {loop_us:.1f} us; {s.simulation.t_final:g} s in "
              f"{r.wall_time:.2f} s integration ({r.nfev} evaluations), {cpu:.2f} s CPU with the summary step")
        print(f"  error of E after the first turn ({turn:.0f} s): {100 * error[after].max():.2f} cm, cross-track "
              f"{1000 * cross_track(s, r)[after].max():.1f} mm; peak fractions "
              + ", ".join(f"{k} {v:.2f}" for k, v in use["peak_fraction_of_limit"].items())
              + f"; saturated {use['time_saturated_s']['any']:g} s")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
