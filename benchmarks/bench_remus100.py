"""Speed of the REMUS 100 model: prints numbers, asserts nothing.

    python benchmarks/bench_remus100.py [REPEATS]

PythonVehicleSimulator's default REMUS 100 run (30 m, 50 deg, 1525 rpm, a
0.5 m/s current towards 170 deg, 200 s from rest), by Fossen's forward Euler at
50 Hz and by ``solve_ivp`` at rtol 1e-6 (RK45 and LSODA), with the number of
right-hand-side calls and the cost of one call: the vehicle's accelerations
alone, and the whole closed-loop right-hand side (22 states). The runs' final
states are printed against each other.
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time

import numpy as np

from auvtrack.remus100_runs import AutopilotLoop, adaptive_run, euler_run, published_setup


def measure(fn, repeats, *args, **kwargs):
    """Result, best wall time, median wall time and best CPU time of this process (s).

    The CPU time is what the run costs on an idle machine; the wall time is larger when other
    processes share the cores.
    """
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        out = fn(*args, **kwargs)
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return out, min(wall), statistics.median(wall), min(cpu)


def per_call(fn, n=20000) -> float:
    """CPU time of one call, s."""
    start = time.process_time()
    for _ in range(n):
        fn()
    return (time.process_time() - start) / n


def main(repeats: int = 5) -> None:
    model, autopilot, current, t_final = published_setup()
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}; wall best and median, CPU best, "
          f"of {repeats} runs; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    eta = np.array([10.0, 5.0, 12.0, 0.02, -0.05, 0.8])
    nu = np.array([2.3, 0.05, -0.02, 0.01, 0.005, 0.02])
    controls = np.array([0.01, -0.02, 1525.0])
    x = np.concatenate([eta, nu, controls, autopilot.initial_state()])
    rhs = AutopilotLoop(model, autopilot, current)
    acc = per_call(lambda: model.acceleration(eta, nu, controls, current))
    whole = per_call(lambda: rhs(0.0, x))
    print(f"one call (CPU): accelerations {acc * 1e6:.1f} us, whole closed-loop right-hand side {whole * 1e6:.1f} us")

    euler, best, med, cpu = measure(euler_run, repeats, model, autopilot, current, t_final)
    print(f"forward Euler 50 Hz, {t_final:.0f} s: wall {best:.3f} s (median {med:.3f}), CPU {cpu:.3f} s, "
          f"{euler.rhs_calls} acceleration calls")
    runs = {"euler": euler}
    for method in ("RK45", "LSODA"):
        run, best, med, cpu = measure(adaptive_run, repeats, model, autopilot, current, t_final, rtol=1e-6,
                                      method=method)
        runs[method] = run
        print(f"solve_ivp {method} rtol 1e-6, {t_final:.0f} s: wall {best:.3f} s (median {med:.3f}), "
              f"CPU {cpu:.3f} s, {run.rhs_calls} right-hand-side calls")
    for name, run in runs.items():
        e = run.eta[-1]
        print(f"  {name:6s} at {run.t[-1]:.0f} s: x {e[0]:.3f} m, y {e[1]:.3f} m, depth {e[2]:.3f} m, "
              f"heading {math.degrees(e[5]):.3f} deg, u {run.nu[-1, 0]:.4f} m/s")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
