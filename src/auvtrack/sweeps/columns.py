"""A run's summary as a sweep's columns: the metrics, an autopilot's own numbers, the use of the limits.

One statement of what a row holds, for the rows ``simulate`` makes (:func:`auvtrack.sweeps.runs.run_one`)
and those a kernel makes from its recorded samples (:mod:`auvtrack.sweeps.autopilot_kernel`).
"""

from __future__ import annotations

import math

__all__ = ["flatten_metrics", "navigation_metrics", "guided_metrics", "limit_metrics"]


def flatten_metrics(metrics: dict) -> dict[str, float]:
    """Numeric entries of a result's ``summary()["metrics"]`` as ``"name.entry"`` columns.

    ``{"position_error_m": {"final": 1e-9, ...}}`` gives ``{"position_error_m.final": 1e-9, ...}``;
    non-numeric entries (the names of components) are left out.
    """
    out: dict[str, float] = {}
    for name, value in metrics.items():
        if isinstance(value, dict):
            for entry, v in value.items():
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    out[f"{name}.{entry}"] = float(v)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            out[name] = float(value)
    return out


def navigation_metrics(summary: dict) -> dict[str, float]:
    """A run with navigation in the loop: its summary's ``navigation`` numbers as ``navigation.*`` columns
    (:func:`auvtrack.navigation.outcomes.sweep_columns`); none otherwise."""
    from auvtrack.navigation.outcomes import sweep_columns

    return sweep_columns(summary.get("navigation") or {})


def guided_metrics(summary: dict) -> dict[str, float]:
    """An autopilot run's own numbers, from its summary: a path-following run's track errors (the largest
    |y_e| and |z_e| over its legs after each leg's first look-ahead distance, and their values at the end
    of the run, m), a manoeuvre's ITTC measures (``advance_m`` ...) or a setpoint run's step responses."""
    out: dict[str, float] = {}
    legs = (summary.get("path_following") or {}).get("legs") or []
    for axis in ("y", "z"):
        peaks = [leg[f"max_abs_{axis}_e_after_look_ahead_m"] for leg in legs]
        peaks = [v for v in peaks if v is not None and math.isfinite(v)]
        name = "cross_track_error_m" if axis == "y" else "vertical_track_error_m"
        if peaks:
            out[f"{name}.max"] = float(max(peaks))
        if legs and legs[-1].get(f"{axis}_e_at_end_m") is not None:
            out[f"{name}.final"] = abs(float(legs[-1][f"{axis}_e_at_end_m"]))
    out.update(flatten_metrics(summary.get("manoeuvre") or {}))
    return out


def limit_metrics(summary: dict) -> dict[str, float]:
    """A dynamic run's use of its limits, from its summary: the largest peak fraction of a thruster's or
    actuator's limit (1 = at it), and the time saturated (s), as ``thrust.*`` or ``actuators.*`` columns."""
    out: dict[str, float] = {}
    for table, any_key in (("thrust", None), ("actuators", "any")):
        use = summary.get(table) or {}
        fractions = [v for v in (use.get("peak_fraction_of_limit") or {}).values() if v is not None]
        if not fractions:
            continue
        held = use.get("time_saturated_s", 0.0)
        out[f"{table}.peak_fraction"] = float(max(fractions))
        out[f"{table}.time_saturated_s"] = float(held[any_key] if any_key else held)
    return out
