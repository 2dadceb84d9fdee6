"""How a run used its thrusters or actuators, and what it did beyond its controlled outputs.

The tables of ``summary.json`` that :class:`~auvtrack.results.result.Result`
adds to the error of E: ``thrust`` (each thruster's peak in N and as a fraction
of its limit, the time saturated; or, for an ideal vehicle without thrusters,
what that means), ``actuators`` (fins and propeller), ``cross_track`` (the part
of the position error of E across the path) and ``free`` (the outputs nobody
controls, such as the roll of Exercise 3). They read columns and settings only.

Saturation is the controller asking for more than it got: a command beyond
its limit, clipped. A command exactly at a limit (the propeller of Fossen's
autopilot is asked for 1525 rpm by design) is at the limit, not saturated.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from auvtrack.autopilots.manoeuvre import at_limit, time_where
from auvtrack.signals import ANGLES, POSITIONS

__all__ = ["summary_lines", "thrust_use", "saturated_mask", "actuator_use", "cross_track", "free_outputs",
           "controlled_angles", "vehicle_actuators"]


def vehicle_actuators(settings: Mapping) -> tuple[dict[str, float], dict[str, float]]:
    """``(limits, lags)`` of the fin vehicle a run's settings name (``dynamics.vehicle`` or ``vehicle``), from its
    built-in model (:func:`auvtrack.vehicles.fin_actuators`); a run that names none gets the first built-in's."""
    from auvtrack.vehicles import fin_actuators

    dyn = settings.get("dynamics") if isinstance(settings, Mapping) else None
    name = dyn.get("vehicle") if isinstance(dyn, Mapping) else None
    name = name if isinstance(name, str) else settings.get("vehicle") if isinstance(settings, Mapping) else None
    found = fin_actuators(name) if isinstance(name, str) and name else None
    found = found or fin_actuators("")
    return (dict(found[0]), dict(found[1])) if found else ({}, {})


#: The generalised force on each velocity.
_FORCE = {n: f"tau_{k}" for n, k in zip("uvwpqr", "XYZKMN")}


def _thrust_names(data: Mapping[str, NDArray]) -> list[str]:
    return sorted((n for n in data if n.startswith("thrust_") and n[7:].isdigit()), key=lambda n: int(n[7:]))


def _limit(value, default: float) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else default


def thrust_use(t: NDArray, data: Mapping[str, NDArray], settings: Mapping) -> dict:
    """The ``thrust`` table of a dynamic run (empty for a kinematic run or a fin vehicle).

    With thrusters: ``peak_N`` (largest ``|f|``), ``peak_fraction_of_limit``
    (``max(f / max_thrust, f / min_thrust)``, None without finite limits),
    ``time_saturated_s`` (samples flagged ``saturated``: the limits kept the
    allocation from the tau asked for). A dynamic run without thrusters is an
    ideal vehicle: ``ideal`` is True, with ``meaning`` and the peak of tau on
    each actuated velocity (``peak_tau``, N or N m).
    """
    dyn = settings.get("dynamics") if isinstance(settings, Mapping) else None
    names = _thrust_names(data)
    if not names:
        if not isinstance(dyn, Mapping) or "u_cmd" not in data or "delta_r" in data:
            return {}
        actuated = [n for n in settings.get("actuated") or [] if isinstance(n, str) and n in _FORCE]
        tau = {_FORCE[n]: float(np.abs(data[_FORCE[n]]).max()) for n in actuated if _FORCE[n] in data}
        vehicle = dyn.get("vehicle") or "vehicle"
        own = dyn.get("builtin_thrusters")
        unused = (f"the {vehicle}'s {own} built-in thrusters unused" if isinstance(own, int) and own > 0 else
                  f"the {vehicle} without thrusters" if own == 0 else
                  f"the {vehicle}'s own thrusters, if it has any, unused")
        return {"ideal": True, "thrusters": 0,
                "meaning": f"an ideal vehicle making tau on {', '.join(actuated)} directly ([vehicle] actuated), "
                           f"without thrusters or thrust limits; {unused}",
                "peak_tau": tau}
    limits = dyn.get("thrust_limits") if isinstance(dyn, Mapping) else None
    limits = limits if isinstance(limits, list) else []
    peak, fraction = {}, {}
    for i, name in enumerate(names):
        f = np.asarray(data[name], dtype=float)
        pair = limits[i] if i < len(limits) and isinstance(limits[i], (list, tuple)) and len(limits[i]) == 2 else ()
        lo, hi = (_limit(pair[0], -math.inf), _limit(pair[1], math.inf)) if pair else (-math.inf, math.inf)
        peak[name] = float(np.abs(f).max())
        ratios = [f.max() / hi if hi else 0.0, f.min() / lo if lo else 0.0]
        fraction[name] = float(max(ratios)) if math.isfinite(lo) and math.isfinite(hi) else None
    saturated = np.asarray(data.get("saturated", np.zeros(t.size)), dtype=float)
    return {"peak_N": peak, "peak_fraction_of_limit": fraction, "time_saturated_s": time_where(t, saturated > 0)}


def saturated_mask(data: Mapping[str, NDArray], settings: Mapping, name: str, limit: float) -> NDArray:
    """Samples (n,) at which actuator ``name`` got less than its controller asked for.

    Its command sits at the limit *and* was clipped there: the allocation
    flagged ``saturated`` (a limit kept it from the force asked for), or, for a
    run without that flag, the controller's own demand is beyond the limit. A
    setpoint autopilot asks its propeller for the speed of its settings
    (``controller.rpm``), so the propeller is saturated only when that speed is
    beyond the limit, and a manoeuvre its rudder for ``controller.rudder_deg``; the
    other fins' commands are clipped by the plant.
    """
    command = data[f"{name}_cmd"] if f"{name}_cmd" in data else data[name]
    mask = at_limit(command, limit)
    if "saturated" in data:
        return mask & (np.asarray(data["saturated"]) > 0)
    ctl = settings.get("controller") if isinstance(settings, Mapping) else None
    if name == "n_rpm" and isinstance(ctl, Mapping) and isinstance(ctl.get("rpm"), (int, float)):
        return mask & (abs(float(ctl["rpm"])) > limit)
    if name == "delta_r" and isinstance(ctl, Mapping) and ctl.get("type") == "manoeuvre" \
            and isinstance(ctl.get("rudder_deg"), (int, float)):  # the rudder of a manoeuvre is open loop
        return mask & (math.radians(abs(float(ctl["rudder_deg"]))) > limit * (1.0 + 1e-12))
    return mask


def actuator_use(t: NDArray, data: Mapping[str, NDArray], settings: Mapping, limits: Mapping[str, float]) -> dict:
    """The ``actuators`` table of a fin vehicle's run (empty without ``delta_r``).

    ``peak`` (rad, rad, rpm) and ``peak_fraction_of_limit`` (``max |actual| /
    limit``); ``time_saturated_s`` per actuator (:func:`saturated_mask`) and,
    under ``"any"``, the time the allocation flagged ``saturated`` (or any
    actuator saturated, without that flag); ``time_at_limit_s``: the time each
    command sits at its limit, saturated or asked for exactly.
    """
    if "delta_r" not in data:
        return {}
    names = [n for n in limits if n in data]
    peak = {n: float(np.abs(data[n]).max()) for n in names}
    fraction = {n: peak[n] / limits[n] for n in names}
    sat = {n: saturated_mask(data, settings, n, limits[n]) for n in names}
    at = {n: at_limit(data[f"{n}_cmd"] if f"{n}_cmd" in data else data[n], limits[n]) for n in names}
    flag = np.asarray(data["saturated"]) > 0 if "saturated" in data else np.any(list(sat.values()), axis=0)
    seconds = {n: time_where(t, m) for n, m in sat.items()}
    seconds["any"] = time_where(t, flag)
    return {"limits": dict(limits), "peak": peak, "peak_fraction_of_limit": fraction, "time_saturated_s": seconds,
            "time_at_limit_s": {n: time_where(t, m) for n, m in at.items()}}


def cross_track(t: NDArray, data: Mapping[str, NDArray], controlled) -> NDArray | None:
    """The position error of E across the reference path, ``|e - (e . T) T|`` (m, shape (n,)).

    T is the unit tangent of the reference of E, from its samples (second-order
    differences: exact enough for the sampled paths, whose turns take many
    samples). None unless x, y and z of E are controlled and the reference
    moves at every sample.
    """
    if any(n not in controlled for n in POSITIONS) or t.size < 3:
        return None
    ref = np.column_stack([data[c] for c in ("xe_ref", "ye_ref", "ze_ref")])
    tangent = np.gradient(ref, t, axis=0, edge_order=2)
    speed = np.linalg.norm(tangent, axis=1)
    if not np.all(speed > 1e-6):
        return None
    tangent /= speed[:, None]
    e = np.column_stack([data[f"err_{n}"] for n in POSITIONS])
    return np.linalg.norm(e - (e * tangent).sum(axis=1)[:, None] * tangent, axis=1)


def controlled_angles(t: NDArray, data: Mapping[str, NDArray], controlled) -> dict:
    """The controlled angles of the vehicle, deg (continuous): final, min and max over the last 90 % of the run."""
    if t.size == 0:
        return {}
    tail = t >= t[0] + 0.1 * (t[-1] - t[0])
    out = {}
    for n in ANGLES:
        if n in controlled and n in data:
            y = np.degrees(np.unwrap(np.asarray(data[n], dtype=float)))
            out[n] = {"final_deg": float(y[-1]), "min_last_90pct_deg": float(y[tail].min()),
                      "max_last_90pct_deg": float(y[tail].max())}
    return out


def free_outputs(t: NDArray, data: Mapping[str, NDArray], controlled) -> dict:
    """The angles nobody controls, rad (continuous, unwrapped): final value, the largest magnitude and when, and
    min and max over the last 90 % of the run."""
    if t.size == 0:
        return {}
    tail = t >= t[0] + 0.1 * (t[-1] - t[0])
    out = {}
    for n in ANGLES:
        if n in controlled or n not in data:
            continue
        y = np.unwrap(np.asarray(data[n], dtype=float))
        k = int(np.argmax(np.abs(y)))
        out[n] = {"final_rad": float(y[-1]), "max_abs_rad": float(abs(y[k])), "max_abs_at_s": float(t[k]),
                  "min_last_90pct_rad": float(y[tail].min()),
                  "max_last_90pct_rad": float(y[tail].max()), "max_abs_last_90pct_rad": float(np.abs(y[tail]).max())}
    return out


def _deg(value: float) -> str:
    return f"{value:.4g}" if abs(value) >= 1e-9 else "0"


def summary_lines(summary: Mapping) -> list[tuple[str, str]]:
    """``(label, text)`` lines of the ``cross_track`` and ``free`` tables, for the command line and the report."""
    lines = []
    ct = summary.get("cross_track") or {}
    if ct:
        lines.append(("cross-track error of E (across the path)", f"final {ct['final_m']:.3g} m, max over the last "
                      f"90 %: {ct['max_last_90pct_m']:.3g} m"))
    names = {"phi": "roll φ", "theta": "pitch θ", "psi": "heading ψ"}
    for name, a in (summary.get("attitude") or {}).items():
        lo, hi, final = (_deg(a[k]) for k in ("min_last_90pct_deg", "max_last_90pct_deg", "final_deg"))
        lines.append((f"{names.get(name, name)} (controlled)",
                      f"over the last 90 %: {lo} .. {hi} deg, final {final} deg"))
    for name, f in (summary.get("free") or {}).items():
        lines.append((f"free {names.get(name, name)} (not controlled)",
                      f"final {f['final_rad']:.3g} rad ({math.degrees(f['final_rad']):.4g} deg), largest "
                      f"|{name}| {f['max_abs_rad']:.3g} rad at t = {f['max_abs_at_s']:.3g} s, over the last 90 %: "
                      f"{f['min_last_90pct_rad']:.3g} .. {f['max_last_90pct_rad']:.3g} rad"))
    return lines
