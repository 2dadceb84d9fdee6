"""Exercise 3: the four-thruster under-actuated AUV in a sea current.

Actuated u, q, r (Figure 6); controlled x, y, z of the head E. The script
first shows the realizability check (E at the CG is refused), then tracks the
spiral and reports the free drift of the uncontrolled roll:

    python examples/exercise3.py [OUT_DIR]
"""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

import auvtrack
from auvtrack.plotting import save_all

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples/exercise3")
out.mkdir(parents=True, exist_ok=True)

try:
    auvtrack.Actuation.from_names("u q r", "x y z", control_point=(0.0, 0.0, 0.0))
except auvtrack.NotRealizableError as exc:
    print(f"E at the CG: {exc}")

vehicle = auvtrack.Actuation.from_names("u q r", "x y z", control_point=(0.5, 0.0, 0.0))
print(vehicle.describe())

scenario = replace(auvtrack.load("exercise3"), actuation=vehicle)
result = auvtrack.simulate(scenario)
result.to_csv(out / "trajectory.csv")
save_all(result, out)

m = result.metrics()["position_error_m"]
print(f"exercise3: {result.status}; position error of E: final {m['final']:.2e} m, "
      f"max over the last 90 % {m['max_last_90pct']:.2e} m")
phi = result["phi"]
print(f"  roll (free): from {phi[0]:.3f} to {phi[-1]:.3f} rad, range {np.ptp(phi):.3f} rad")
print(f"wrote {out}")
