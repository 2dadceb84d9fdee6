"""The REMUS 100's two control philosophies on one manoeuvre: prints the table, asserts nothing.

    python benchmarks/bench_remus100_compare.py [T_FINAL]

Cruising at the surface at 2.0 m/s through the water, heading 0, in a 0.5 m/s
current towards 170 deg: dive to 30 m and turn to 50 deg. Fossen's depth and
heading autopilots against the lecture's cascade (kinematic law on E 1 m ahead,
computed torque, fin and propeller allocation) tracking the path of the same
reference models (:mod:`auvtrack.vehicles.remus.compare`). Both measured on the hull
centre: time to settle within 2 % of each step, overshoot, final error, fin
activity (RMS angle, total travel, peak, time at the limit), and the run's cost.
"""

from __future__ import annotations

import os
import sys

from auvtrack.vehicles.remus.compare import T_FINAL, compare


def rows(result, m: dict) -> list[tuple[str, str]]:
    out = []
    for key, name, unit in (("depth_m", "depth", "m"), ("heading_deg", "heading", "deg")):
        s = m[key]
        settle = f"{s['settling_time_s']:.1f} s" if s["settling_time_s"] is not None else "not settled"
        out += [(f"{name}: settles (2 %, +-{s['band']:.2g} {unit})", settle),
                (f"{name}: overshoot", f"{s['overshoot_pct']:.2f} %"),
                (f"{name}: final error", f"{s['final_error']:.3g} {unit}")]
    for fin, f in m.get("fins", {}).items():
        out += [(f"{fin}: RMS / peak", f"{f['rms_deg']:.2f} / {f['peak_deg']:.2f} deg"),
                (f"{fin}: travel", f"{f['travel_deg']:.1f} deg"),
                (f"{fin}: time at the limit", f"{f['time_at_limit_s']:.1f} s")]
    out.append(("integration", f"{result.wall_time:.3f} s wall, {result.nfev} right-hand sides"))
    return out


def main(t_final: float = T_FINAL) -> None:
    print(f"load average {' '.join(f'{v:.1f}' for v in os.getloadavg())} on {os.cpu_count()} cores; "
          f"{t_final:g} s from cruise")
    runs = compare(t_final)
    columns = {name: dict(rows(*r)) if not isinstance(r, str) else {} for name, r in runs.items()}
    labels = list(columns["autopilot"])
    width = max(map(len, labels))
    print(f"| {'':{width}s} | autopilot (Fossen) | cascade (lecture) |")
    print(f"| {'-' * width} | --- | --- |")
    for label in labels:
        print(f"| {label:{width}s} | {columns['autopilot'][label]} | {columns['cascade'].get(label, '-')} |")
    for name, r in runs.items():
        if isinstance(r, str):
            print(f"{name}: {r}")
        elif not r[0].ok:
            print(f"{name}: {r[0].status}: {r[0].message}")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else T_FINAL)
