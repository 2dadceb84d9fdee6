"""What a guided run's summary says: the track errors per leg, the ITTC measures of a manoeuvre.

Read from the columns of a run (``trajectory.csv``) and its settings
(``summary.json``'s ``settings.controller``), so that a saved run gives the
same numbers. Lengths in m, angles in deg, times in s.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from auvtrack.guidance.manoeuvres import turning_circle, zigzag
from auvtrack.guidance.track import leg_errors_array, path_angles

__all__ = ["leg_table", "manoeuvre_measures"]


def leg_table(data: Mapping[str, NDArray], controller: Mapping) -> list[dict]:
    """One entry per leg the run flew: its times, the largest |y_e| and |z_e| after its first look-ahead
    distance along it, and their values at the leg's end.

    "After the first look-ahead distance": the samples whose along-track distance from the leg's start
    exceeds ``look_ahead_h_m`` (the LOS law's own length scale: before it the vehicle is still turning onto
    the leg). ``None`` where the leg is shorter than that or the run left it before.

    Parameters
    ----------
    data : mapping of str to ndarray
        Columns ``t, x, y, z, leg, y_e, z_e``.
    controller : mapping
        ``settings.controller`` of a path-following run (``waypoints``, ``look_ahead_h_m``, ``law``).
    """
    points = np.asarray(controller["waypoints"], dtype=float).reshape(-1, 3)
    delta = float(controller["look_ahead_h_m"])
    t, leg = np.asarray(data["t"]), np.asarray(data["leg"]).astype(int)
    out = []
    for k in np.unique(leg).tolist():
        m = leg == k
        end = points[min(k + 1, len(points) - 1)]
        hold = k == len(points) - 1
        pi_h, pi_v = path_angles(*points[k - 1 if hold else k], *(points[k] if hold else end))
        if controller.get("law") != "alos3d" or hold:
            pi_v = 0.0
        pos = np.column_stack([data["x"][m], data["y"][m], data["z"][m]])
        along = leg_errors_array(pos, points[k], pi_h, pi_v)[:, 0]
        after = along > delta
        y_e, z_e = np.abs(data["y_e"][m]), np.abs(data["z_e"][m])
        out.append({
            "leg": k, "from_waypoint": k, "to_waypoint": None if hold else k + 1, "start_s": float(t[m][0]),
            "end_s": float(t[m][-1]),
            "max_abs_y_e_after_look_ahead_m": float(y_e[after].max()) if after.any() else None,
            "max_abs_z_e_after_look_ahead_m": float(z_e[after].max()) if after.any() else None,
            "y_e_at_end_m": float(data["y_e"][m][-1]), "z_e_at_end_m": float(data["z_e"][m][-1]),
        })
    return out


def manoeuvre_measures(data: Mapping[str, NDArray], controller: Mapping) -> dict:
    """The ITTC measures of a turning circle or a zigzag run (:mod:`auvtrack.guidance.manoeuvres`).

    ``kind``, the commands and the measures: a turning circle's ``advance_m``, ``transfer_m``,
    ``tactical_diameter_m``, ``steady_turning_diameter_m``, ``steady_speed_m_s``,
    ``steady_yaw_rate_deg_s``, ``drift_angle_deg`` (and the diameter from ``2 U / |r|``); a zigzag's
    ``initial_turning_time_s``, ``first_overshoot_deg``, ``second_overshoot_deg``,
    ``time_to_check_yaw_s``, ``period_s``. A measure the run does not reach is None.
    """
    t, execute = np.asarray(data["t"]), float(controller["execute_s"])
    base = {"kind": controller["kind"], "rudder_deg": controller["rudder_deg"], "execute_s": execute}
    if not t.size or not t[0] <= execute < t[-1]:
        return base
    if controller["kind"] == "zigzag":
        b = float(controller["heading_change_deg"])
        return {**base, "heading_change_deg": b,
                **zigzag(t, data["psi"], execute_s=execute, heading_deg=b)}
    measures = turning_circle(t, data["x"], data["y"], data["psi"], data["u"], data["v"], data["r"],
                              execute_s=execute)
    radius = measures.get("steady_turning_diameter_rate_m")
    return {**base, **measures, **({"steady_radius_u_over_r_m": radius / 2.0} if radius else {}),
            "execute_heading_deg": math.degrees(float(np.interp(execute, t, np.unwrap(data["psi"]))))}


def _fmt(value, unit: str, digits: str = ".3g") -> str:
    return "not reached" if value is None else f"{value:{digits}} {unit}"


def outcome_lines(summary: Mapping) -> list[tuple[str, str]]:
    """``(label, text)`` lines of a guided run's summary (per leg; ITTC measures), for the command line and report."""
    lines = []
    for leg in summary.get("path_following", {}).get("legs", []):
        to = "hold" if leg["to_waypoint"] is None else f"to waypoint {leg['to_waypoint']}"
        lines.append((f"leg {leg['leg']}", f"{leg['start_s']:.1f}-{leg['end_s']:.1f} s ({to}): largest |y_e| "
                      f"{_fmt(leg['max_abs_y_e_after_look_ahead_m'], 'm')}, |z_e| "
                      f"{_fmt(leg['max_abs_z_e_after_look_ahead_m'], 'm')} after the first look-ahead; at its end "
                      f"y_e {leg['y_e_at_end_m']:.3g} m, z_e {leg['z_e_at_end_m']:.3g} m"))
    m = summary.get("manoeuvre", {})
    if m.get("kind") == "turning-circle":
        lines.append(("turning circle", f"advance {_fmt(m.get('advance_m'), 'm', '.4g')}, transfer "
                      f"{_fmt(m.get('transfer_m'), 'm', '.4g')}, tactical diameter "
                      f"{_fmt(m.get('tactical_diameter_m'), 'm', '.4g')}, steady diameter "
                      f"{_fmt(m.get('steady_turning_diameter_m'), 'm', '.4g')}"))
        lines.append(("steady turn", f"speed {_fmt(m.get('steady_speed_m_s'), 'm/s', '.4g')}, yaw rate "
                      f"{_fmt(m.get('steady_yaw_rate_deg_s'), 'deg/s', '.4g')}, drift angle "
                      f"{_fmt(m.get('drift_angle_deg'), 'deg', '.3g')}"))
    elif m.get("kind") == "zigzag":
        first, second = m.get("first_overshoot_deg"), m.get("second_overshoot_deg")
        overshoots = (f"overshoots {_fmt(first, 'deg')} and {_fmt(second, 'deg')}" if first is not None else
                      f"overshoots {_fmt(first, 'deg')}")  # "not reached" once, not twice
        lines.append(("zigzag", f"initial turning time {_fmt(m.get('initial_turning_time_s'), 's', '.4g')}, "
                      f"{overshoots}, time to check yaw "
                      f"{_fmt(m.get('time_to_check_yaw_s'), 's', '.4g')}, period "
                      f"{_fmt(m.get('period_s'), 's', '.4g')}"))
    return lines
