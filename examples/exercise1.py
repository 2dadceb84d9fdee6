"""Exercise 1: a fully actuated AUV tracks the lecture's spiral, looking at a point.

The correct mathematics (exact feedforward, J^-1), from the library API:

    python examples/exercise1.py [OUT_DIR]
"""

import sys
from pathlib import Path

import auvtrack
from auvtrack.plotting import save_all

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples/exercise1")
out.mkdir(parents=True, exist_ok=True)

scenario = auvtrack.load("exercise1")
result = auvtrack.simulate(scenario)
result.to_csv(out / "trajectory.csv")
save_all(result, out)

m = result.metrics()
print(f"exercise1: {result.status}, {result.nfev} evaluations")
print(f"  position error of E: final {m['position_error_m']['final']:.2e} m")
for angle in ("phi", "theta", "psi"):
    print(f"  {angle} error: final {m[f'{angle}_error_rad']['final']:.2e} rad")
print(f"wrote {out}")
