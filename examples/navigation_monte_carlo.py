"""Consistency of navigation in the loop over seeds: the averaged NEES and NIS against their chi-square intervals.

Each run is the built-in exercise3-dynamic-ins with every underwater aid (its IMU, DVL, depth and compass,
plus USBL fixes every second, delivered 0.5 s late) and another ``sensors.seed``: other sensor noise,
another initial estimate drawn from P0. The controller reads the estimate, so each run's truth differs
too. Over N runs the averaged NEES (15 dof) should lie in
``[chi2.ppf(0.025, 15 N) / N, chi2.ppf(0.975, 15 N) / N]`` for about 95 % of the samples (Bar-Shalom et
al. 2001, sec. 5.4.2); the same for each sensor's NIS with its dimension:

    python examples/navigation_monte_carlo.py [N] [T_FINAL] [WORKERS]   (default 100 runs of 60 s, one worker
                                                                           per CPU; about 10 s of CPU per run)
"""

import sys
import time
from dataclasses import replace

import numpy as np

import auvtrack
from auvtrack.navigation.consistency import check_runs
from auvtrack.navigation.sensors import UsblSpec
from auvtrack.simulation.batch import simulate_many

AIDS = {"dvl": 3, "depth": 1, "compass": 1, "usbl": 3}
SKIP = 10.0  #: s: the samples tested start here


def statistics(scenario):
    """The NEES and NIS columns of one run (picklable: runs in a worker)."""
    result = auvtrack.simulate(scenario)
    return result.status, result.t, result["nees"], {name: result[f"nis_{name}"] for name in AIDS}


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    t_final = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
    workers = int(sys.argv[3]) if len(sys.argv) > 3 else None
    base = auvtrack.load("exercise3-dynamic-ins").with_simulation(t_final=t_final, max_wall_time=3600.0)
    suite = replace(base.navigation.sensors, usbl=UsblSpec(sigma_0=0.2, k_r=0.01, delay=0.5))
    scenarios = [replace(base, navigation=replace(base.navigation, sensors=replace(suite, seed=seed)))
                 for seed in range(n)]
    start = time.perf_counter()
    out = simulate_many(scenarios, workers=workers, reduce=statistics, chunksize=1)
    wall = time.perf_counter() - start
    ok = [o for o in out if o[0] == "ok"]
    t = ok[0][1]
    late = t >= SKIP
    nees = check_runs(np.array([o[2] for o in ok])[:, late], 15)
    print(f"navigation Monte Carlo: {n} runs of {t_final:g} s, {len(ok)} ok, in {wall:.0f} s")
    print(f"NEES (15 dof) averaged over {len(ok)} runs, after {SKIP:g} s: {100 * nees.inside:.1f} % of the samples "
          f"inside [{nees.low:.2f}, {nees.high:.2f}], {100 * nees.above:.1f} % above; mean {nees.mean.mean():.2f}")
    for name, dim in AIDS.items():
        values = np.array([o[3][name] for o in ok])[:, late]
        rows = np.all(np.isfinite(values), axis=0)  # the rows where every run had an update
        nis = check_runs(values[:, rows], dim)
        print(f"NIS {name} ({dim} dof): {100 * nis.inside:.1f} % of {int(rows.sum())} rows inside "
              f"[{nis.low:.2f}, {nis.high:.2f}], mean {nis.mean.mean():.2f}")
