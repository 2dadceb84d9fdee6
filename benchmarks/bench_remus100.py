"""Speed of the REMUS 100 under its autopilots: prints numbers, asserts nothing.

    python benchmarks/bench_remus100.py [REPEATS]

PythonVehicleSimulator's default REMUS 100 run (30 m, 50 deg, 1525 rpm, a
0.5 m/s current towards 170 deg, 200 s from rest) as the built-in scenario
``remus100-autopilot``, run through :func:`auvtrack.simulate` (the code
``auvtrack run`` uses: the plant, the controller stage, the integrator, the
summary step), against Fossen's own discretisation of the same model,
forward Euler at 50 Hz (:func:`auvtrack.vehicles.remus.runs.euler_run`):

- the scenario as shipped: continuous-time autopilot, RK45 at rtol 1e-6 (held back by the 0.1-s fin lag:
  stability, not accuracy; shipped because a sweep's compiled kernel takes RK45's steps);
- the same with LSODA (the fin scenarios' default: it switches to its stiff method);
- the scenario sampled at 50 Hz with a zero-order hold, as published
  (``controller.rate = 50``: one RK4 step per sample, :mod:`auvtrack.simulation.held`);
- Fossen's forward Euler at 50 Hz.

"integration" is the integrator's wall time (``Result.wall_time``, what
``summary.json`` reports), "whole" adds building the loop and the summary step;
CPU is this process's. Also the cost of one right-hand side, and each run's
final state.
"""

from __future__ import annotations

import dataclasses
import math
import os
import statistics
import sys
import time

import numpy as np

import auvtrack
from auvtrack.vehicles.remus.runs import euler_run, published_setup


def measure(fn, repeats):
    """The results of every repeat, best and median wall time, and best CPU time of this process (s)."""
    wall, cpu, outs = [], [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        outs.append(fn())
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return outs, min(wall), statistics.median(wall), min(cpu)


def per_call(fn, n=20000) -> float:
    """CPU time of one call, s."""
    start = time.process_time()
    for _ in range(n):
        fn()
    return (time.process_time() - start) / n


def variants():
    """``{label: scenario}``: the shipped scenario (RK45), LSODA, and sampled at 50 Hz."""
    shipped = auvtrack.load("remus100-autopilot")
    sampled = dataclasses.replace(shipped, controller=dataclasses.replace(shipped.controller, rate=50.0))
    return {"continuous, RK45 rtol 1e-6 (shipped)": shipped,
            "continuous, LSODA rtol 1e-6": shipped.with_simulation(method="LSODA"),
            "sampled 50 Hz, RK4 per sample": sampled}


def main(repeats: int = 5) -> None:
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}; best and median wall, best CPU, of {repeats} "
          f"runs; load average {' '.join(f'{v:.1f}' for v in os.getloadavg())} on {os.cpu_count()} cores")
    shipped = auvtrack.load("remus100-autopilot")
    loop = shipped.closed_loop()
    x = np.array(loop.initial_state(shipped.initial_pose), dtype=float)
    x[6], x[14] = 2.0, 1500.0
    plant_x = x[:15].tolist()
    plant = per_call(lambda: loop.plant.rhs(0.0, plant_x, [0.0, 0.0, 1525.0]))
    print(f"one call (CPU): the plant's rhs {plant * 1e6:.1f} us, the whole 22-state closed loop "
          f"{per_call(lambda: loop(0.0, x)) * 1e6:.1f} us")
    finals = {}
    for label, scenario in variants().items():
        results, best, med, cpu = measure(lambda s=scenario: auvtrack.simulate(s), repeats)
        result = results[-1]
        print(f"{label:40s} integration {min(r.wall_time for r in results):.3f} s (wall, best), whole "
              f"{best:.3f} s (median {med:.3f}), CPU {cpu:.3f} s; {result.nfev} right-hand sides, {result.steps} steps")
        finals[label] = np.array([result[k][-1] for k in ("x", "y", "z", "psi")])
    model, autopilot, current, t_final = published_setup()
    runs, best, med, cpu = measure(lambda: euler_run(model, autopilot, current, t_final), repeats)
    euler = runs[-1]
    print(f"{'Fossen forward Euler 50 Hz':40s} whole {best:.3f} s (median {med:.3f}), CPU {cpu:.3f} s; "
          f"{euler.rhs_calls} acceleration calls")
    finals["Fossen forward Euler 50 Hz"] = np.array([*euler.eta[-1][:3], euler.eta[-1][5]])
    for label, (xe, ye, ze, psi) in finals.items():
        print(f"  {label:40s} at 200 s: x {xe:.3f} m, y {ye:.3f} m, depth {ze:.3f} m, heading "
              f"{math.degrees(psi):.4f} deg")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
