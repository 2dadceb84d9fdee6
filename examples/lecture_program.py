"""The lecture's MATLAB program as printed, bugs included, next to the correct law.

Shows the two steady offsets the errata page predicts: E lags the spiral by
r |1 - wmin| / lambda = 0.18 m, and roll keeps about 0.062 rad of error.

    python examples/lecture_program.py
"""

import numpy as np

import auvtrack

for name in ("lecture-program", "exercise1"):
    result = auvtrack.simulate(auvtrack.load(name))
    lag = np.hypot(result["err_x"], result["err_y"])[-1]
    print(f"{name:16s} lag of E at t = 200 s: {lag:.3g} m, roll error: {result['err_phi'][-1]:+.3g} rad, "
          f"{result.nfev} evaluations")
