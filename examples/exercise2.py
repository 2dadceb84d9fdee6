"""Exercise 2: the same spiral, the AUV always looking straight ahead.

The attitude follows the path tangent (psi, theta along the velocity, phi = 0);
its feedforward uses the exact second derivative of the path. Built here from
the library's parts rather than a scenario file:

    python examples/exercise2.py [OUT_DIR]
"""

import math
import sys
from pathlib import Path

import auvtrack
from auvtrack.plotting import save_all

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples/exercise2")
out.mkdir(parents=True, exist_ok=True)

spiral = auvtrack.Spiral(radius=2.0, omega=0.1, center=(0.0, 0.0, -3.0), climb_rate=0.025)
scenario = auvtrack.Scenario(
    name="exercise2-example",
    description="fully actuated, looking straight ahead",
    actuation=auvtrack.Actuation.from_names("u v w p q r", "x y z phi theta psi", control_point=(0.5, 0, 0)),
    gain=(10.0,) * 6,
    reference=auvtrack.Reference(spiral, auvtrack.Tangent()),
    current=auvtrack.ConstantCurrent((0.0, 0.0, 0.0)),
    initial_pose=(-0.5, 0.0, 0.0, 0.0, 0.0, 0.0),
    simulation=auvtrack.SimulationSettings(t_final=200.0, rtol=1e-10, atol=1e-10, method="DOP853"),
)
result = auvtrack.simulate(scenario)
save_all(result, out)

m = result.metrics()
print(f"exercise2: {result.status}; pitch on the path {math.degrees(result['theta'][-1]):.3f} deg "
      f"(expected {-math.degrees(math.atan2(0.025, 0.2)):.3f})")
print(f"  position error of E: final {m['position_error_m']['final']:.2e} m")
print(f"  theta error: max over the last 90 % {m['theta_error_rad']['max_last_90pct']:.2e} rad")
print(f"wrote {out}")
