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
import sys
import time
from pathlib import Path

import numpy as np

from auvtrack.remus100_runs import adaptive_run, euler_run, pose_rate, published_setup

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_integration import timed  # noqa: E402


def per_call(fn, n=20000) -> float:
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - start) / n


def main(repeats: int = 5) -> None:
    model, autopilot, current, t_final = published_setup()
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}; best and median of {repeats} runs")
    eta = np.array([10.0, 5.0, 12.0, 0.02, -0.05, 0.8])
    nu = np.array([2.3, 0.05, -0.02, 0.01, 0.005, 0.02])
    controls = np.array([0.01, -0.02, 1525.0])
    x = np.concatenate([eta, nu, controls, autopilot.initial_state()])
    acc = per_call(lambda: model.acceleration(eta, nu, controls, current))
    kin = per_call(lambda: pose_rate(eta, nu))
    ctl = per_call(lambda: autopilot.continuous(eta, nu, x[15:]))
    print(f"one call: accelerations {acc * 1e6:.1f} us, pose rate {kin * 1e6:.1f} us, "
          f"continuous autopilot {ctl * 1e6:.1f} us")

    euler, best, med = timed(euler_run, repeats, model, autopilot, current, t_final)
    print(f"forward Euler 50 Hz, {t_final:.0f} s: {best:.3f} s (median {med:.3f}), "
          f"{euler.rhs_calls} acceleration calls")
    runs = {"euler": euler}
    for method in ("RK45", "LSODA"):
        run, best, med = timed(adaptive_run, repeats, model, autopilot, current, t_final, rtol=1e-6, method=method)
        runs[method] = run
        print(f"solve_ivp {method} rtol 1e-6, {t_final:.0f} s: {best:.3f} s (median {med:.3f}), "
              f"{run.rhs_calls} right-hand-side calls, {best / run.rhs_calls * 1e6:.1f} us per call in the run")
    for name, run in runs.items():
        e = run.eta[-1]
        print(f"  {name:6s} at {run.t[-1]:.0f} s: x {e[0]:.3f} m, y {e[1]:.3f} m, depth {e[2]:.3f} m, "
              f"heading {math.degrees(e[5]):.3f} deg, u {run.nu[-1, 0]:.4f} m/s")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
