"""How a vehicle flew a change of depth and heading: time to settle, overshoot, fin activity.

The numbers of ``summary.json``'s ``manoeuvre`` table for a setpoint run, and
of the comparison of the two control philosophies on the REMUS 100
(``benchmarks/bench_remus100_compare.py``, docs/remus100.md); they read only
columns, so any run with ``z``, ``psi`` and the fin columns (``delta_r``,
``delta_s``, actual, rad; ``delta_r_cmd``, ``delta_s_cmd``, commanded after
clipping, rad) is measured the same way.

Definitions, for a step of an output from ``y0`` (its value at t = 0) to the
target ``y1``:

- **settling time**: the first time after which ``|y - y1|`` stays within the
  band, ``band`` (default 2 %) of the step ``|y1 - y0|``, to the end of the run;
  None when the run ends outside it;
- **overshoot**: the largest excursion beyond ``y1`` in the direction of the
  step, as a percentage of the step (0 when it never passes the target);
- **final error**: ``y1 - y`` at the end (heading wrapped to [-180, 180) deg);
- **fin activity**, per fin: RMS angle (deg), total travel ``int |d delta / dt| dt``
  from the samples (deg), the largest angle (deg) and the time its command
  sits at the limit (s).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

__all__ = ["step_response", "fin_activity", "manoeuvre_metrics", "manoeuvre_lines", "limit_lines", "time_where",
           "at_limit"]


def step_response(t: NDArray, y: NDArray, target: float, band: float = 0.02) -> dict:
    """Settling time (s or None), overshoot (% of the step) and final error of one output.

    Parameters
    ----------
    t, y : ndarray, shape (n,)
        Times (s) and the output (its unit), with the step starting from ``y[0]``.
    target : float
        Where the output is sent.
    band : float
        Half-width of the settling band as a fraction of the step.
    """
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    step = target - y[0]
    width = band * abs(step)
    outside = np.abs(y - target) > width
    if outside[-1]:
        settle = None
    elif not outside.any():
        settle = float(t[0])
    else:
        settle = float(t[int(np.nonzero(outside)[0][-1]) + 1])
    beyond = (y - target) * math.copysign(1.0, step) if step else np.zeros_like(y)
    overshoot = float(max(0.0, beyond.max()) / abs(step) * 100.0) if step else 0.0
    return {"settling_time_s": settle, "overshoot_pct": overshoot, "final_error": float(target - y[-1]),
            "final": float(y[-1]), "band": width}


def time_where(t: NDArray, mask: NDArray) -> float:
    """Seconds during which ``mask`` holds, each sample (t, mask: shape (n,)) held until the next one.

    At most ``t[-1] - t[0]``: the last sample starts no interval.
    """
    t, mask = np.asarray(t, dtype=float), np.asarray(mask, dtype=bool)
    return float(np.diff(t)[mask[:-1]].sum()) if t.size > 1 else 0.0


def at_limit(command: NDArray, limit: float) -> NDArray:
    """Mask of the samples at which an actuator is commanded to its limit (|command| within 1e-9 of it)."""
    return np.abs(np.asarray(command, dtype=float)) >= limit * (1.0 - 1e-9)


def fin_activity(t: NDArray, actual: NDArray, commanded: NDArray | None, limit: float) -> dict:
    """RMS angle, total travel, peak (deg) and time at the limit (s) of one fin (angles in rad)."""
    t, a = np.asarray(t, dtype=float), np.asarray(actual, dtype=float)
    dt = np.diff(t)
    rms = math.sqrt(float(np.sum(0.5 * (a[1:] ** 2 + a[:-1] ** 2) * dt)) / (t[-1] - t[0])) if t.size > 1 else 0.0
    held = time_where(t, at_limit(commanded, limit)) if commanded is not None else 0.0
    return {"rms_deg": math.degrees(rms), "travel_deg": math.degrees(float(np.sum(np.abs(np.diff(a))))),
            "peak_deg": math.degrees(float(np.abs(a).max())), "time_at_limit_s": held}


def manoeuvre_metrics(data: Mapping[str, NDArray], depth: float, heading: float, *, band: float = 0.02,
                      fin_limit: float = math.radians(15.0)) -> dict:
    """The ``manoeuvre`` table of a run sent to ``depth`` (m) and ``heading`` (rad).

    Parameters
    ----------
    data : mapping of str to ndarray, shape (n,)
        Columns of a run: ``t``, ``z``, ``psi``, and the fin columns when present.
    depth, heading : float
        Targets, m (NED) and rad.
    band : float
        Settling band, fraction of each step.
    fin_limit : float
        The fins' limit, rad.

    Returns
    -------
    dict
        ``depth`` (m) and ``heading`` (deg): settling time, overshoot, final error;
        ``fins``: per fin, :func:`fin_activity`; ``band_pct``.
    """
    t = np.asarray(data["t"], dtype=float)
    psi = np.degrees(np.unwrap(np.asarray(data["psi"], dtype=float)))
    target = math.degrees(heading)
    target = psi[0] + ((target - psi[0] + 180.0) % 360.0 - 180.0)  # the nearest turn
    out: dict = {"band_pct": band * 100.0,
                 "depth_m": step_response(t, data["z"], depth, band),
                 "heading_deg": step_response(t, psi, target, band)}
    out["heading_deg"]["final"] = math.degrees(heading) - out["heading_deg"]["final_error"]  # on the setpoint's turn
    fins = {}
    for name in ("delta_r", "delta_s"):
        if name in data:
            fins[name] = fin_activity(t, data[name], data.get(f"{name}_cmd"), fin_limit)
    if fins:
        out["fins"] = fins
    return out


def manoeuvre_lines(table: Mapping) -> list[tuple[str, str]]:
    """``(label, text)`` lines of a :func:`manoeuvre_metrics` table, for the command line and the report."""
    lines = []
    for key, what, unit in (("depth_m", "depth", "m"), ("heading_deg", "heading", "deg")):
        m = table.get(key)
        if not m:
            continue
        settle = f"{m['settling_time_s']:.1f} s" if m["settling_time_s"] is not None else "not settled"
        at = f" (at {m['final']:.5g} {unit})" if "final" in m else ""
        final = f"final error {m['final_error']:.3g} {unit}{at}"
        lines.append((f"{what}", f"{final}, settles within {table['band_pct']:g} % "
                      f"of the step (+-{m['band']:.3g} {unit}) at {settle}, overshoot {m['overshoot_pct']:.2g} %"))
    for name, f in table.get("fins", {}).items():
        lines.append((f"fin {name}", f"RMS {f['rms_deg']:.2f} deg, peak {f['peak_deg']:.2f} deg, travel "
                      f"{f['travel_deg']:.1f} deg, at the limit {f['time_at_limit_s']:.2f} s"))
    return lines


_ACTUATOR_NAMES = {"delta_r": "rudder", "delta_s": "stern planes", "n_rpm": "propeller"}


def _peak_value(name: str, value: float) -> str:
    return f"{value:.4g} rpm" if name == "n_rpm" else f"{math.degrees(value):.3g} deg"


def _held(name: str, at: float, saturated: float) -> str:
    """One actuator's time at its limit: saturated (asked for more), asked for exactly, or both."""
    label = _ACTUATOR_NAMES.get(name, name)
    if saturated >= at:
        return f"{label} {at:.3g} s"
    if saturated <= 0:
        return f"{label} {at:.3g} s as commanded (asked for the limit exactly: not saturated)"
    return f"{label} {at:.3g} s ({saturated:.3g} s of it saturated)"


def limit_lines(summary: Mapping) -> list[tuple[str, str]]:
    """``(label, text)`` lines of a run's thrust or actuator use against the limits (``summary.json``'s tables).

    For the command line and the report: a run that spent time at its limits says so where it says "ok".
    Saturated means asked for more than the limit (the command clipped); a command exactly at its limit is said
    to be so, not saturated. The peaks are given in their units (N, deg, rpm) when the tables hold them.
    """
    lines = []
    duration = float(summary.get("t_end") or 0.0)
    thrust = summary.get("thrust") or {}
    fractions = {k: v for k, v in (thrust.get("peak_fraction_of_limit") or {}).items() if v is not None}
    newtons = thrust.get("peak_N") or {}
    if fractions:
        worst = max(fractions, key=fractions.__getitem__)
        peak = f"; largest |thrust| {max(newtons.values()):.3g} N" if newtons else ""
        lines.append(("thrusters", f"peak {100 * fractions[worst]:.0f} % of a limit ({worst}){peak}; saturated "
                      f"{thrust.get('time_saturated_s', 0.0):.3g} s of {duration:g} s"))
    elif newtons:
        lines.append(("thrusters", f"peak {max(newtons.values()):.3g} N (largest |thrust|; no finite limits)"))
    elif thrust.get("ideal"):
        tau = ", ".join(f"{k} {v:.3g} {'N' if k[-1] in 'XYZ' else 'N m'}"
                        for k, v in thrust.get("peak_tau", {}).items())
        lines.append(("thrusters", f"none: {thrust.get('meaning', 'an ideal vehicle')}"
                      + (f"; peak |tau|: {tau}" if tau else "")))
    act = summary.get("actuators") or {}
    if act:
        values = act.get("peak") or {}
        peaks = ", ".join(f"{_ACTUATOR_NAMES.get(k, k)} {100 * v:.0f} %"
                          + (f" ({_peak_value(k, values[k])})" if k in values else "")
                          for k, v in act.get("peak_fraction_of_limit", {}).items())
        sat = act.get("time_saturated_s", {})
        at_limit = act.get("time_at_limit_s") or {k: v for k, v in sat.items() if k != "any"}
        at = ", ".join(_held(k, v, sat.get(k, 0.0)) for k, v in at_limit.items() if v > 0)
        any_time = sat.get("any") or 0.0
        if any_time and not any(sat.get(k, 0.0) > 0 for k in at_limit):
            tail = (f"{at + '; ' if at else 'no command at a limit'} (the allocation was short of the force asked "
                    f"for {any_time:.3g} s of {duration:g} s)")
        else:
            # the time any one of them was at its limit: not the sum of theirs, which overlap
            tail = (at or "never") + (f" (any one {any_time:.3g} s of {duration:g} s)" if any_time else "")
        lines.append(("actuators", f"peaks {peaks} of their limits; at a limit: {tail}"))
    return lines
