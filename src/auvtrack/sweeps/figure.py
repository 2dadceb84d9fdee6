"""``sweep.png``: the few metrics that say most, each as a distribution and against each varied parameter.

Panels are titled in words with their units (angles shown in degrees), runs
that are not ok are drawn as crosses explained in a legend, and when a sweep
has many metrics only the most telling are drawn (the tables keep them all):
the position error at the end and over the last 90 % of the run, the largest
attitude error, the use of the thrust or actuator limits; a metric that takes
one value in every ok run is left out (named under the title).
"""

from __future__ import annotations

import math
import re
import textwrap
from typing import Any

import numpy as np

from auvtrack.views.panel_types import literal

__all__ = ["sweep_figure", "metric_title", "parameter_label", "chosen_metrics", "MAX_METRIC_ROWS",
           "MAX_PARAMETER_COLUMNS"]

#: Rows (metrics) and parameter columns of sweep.png at most.
MAX_METRIC_ROWS = 4
MAX_PARAMETER_COLUMNS = 3
#: Points drawn per scatter panel at most (the runs not ok are always drawn).
MAX_POINTS = 20_000

_ANGLES = {"phi": "roll", "theta": "pitch", "psi": "yaw"}
_SUFFIX_UNITS = (("_m", "m"), ("_rad", "rad"), ("_s", "s"), ("_deg", "deg"), ("_pct", "%"))
_ENTRIES = {"final": "at the end", "max_last_90pct": "largest over the last 90%", "max": "largest",
            "rms": "RMS", "mean": "mean"}
_KEY_UNITS = {"controller.gain": "1/s", "controller.velocity_gain": "1/s", "controller.rate": "Hz",
              "current.velocity": "m/s", "initial.position": "m", "initial.attitude": "rad",
              "reference.radius": "m", "reference.pitch": "m", "reference.speed": "m/s", "simulation.t_final": "s",
              "simulation.max_step": "s", "max_thrust": "N", "time_constant": "s", "lag": "s",
              "look_ahead": "m", "look_ahead_h": "m", "look_ahead_v": "m", "switch_radius": "m",
              "controller.rpm": "rpm", "controller.depth": "m", "controller.heading": "deg",
              "controller.rudder_deg": "deg", "controller.heading_deg": "deg", "controller.execute_s": "s"}


def metric_title(column: str) -> tuple[str, float]:
    """A metric column's title in words with its unit, and the factor its values are shown with."""
    name, _, entry = column.partition(".")
    when = _ENTRIES.get(entry, entry.replace("_", " "))
    m = re.fullmatch(r"(phi|theta|psi)_error_rad", name)
    if m:
        return f"{_ANGLES[m.group(1)]} error, {when} (deg)", 180.0 / math.pi
    if name == "position_error_m":
        return f"position error, {when} (m)", 1.0
    if name in ("thrust", "actuators"):
        if entry == "peak_fraction":
            what = "thrust" if name == "thrust" else "actuator use"
            return f"peak {what} (fraction of its limit)", 1.0
        if entry == "time_saturated_s":
            return f"time at {'a thrust' if name == 'thrust' else 'an actuator'} limit (s)", 1.0
    if column == "nfev":
        return "right-hand-side evaluations", 1.0
    name, unit = _unit_of(name)
    entry, own = _unit_of(entry)  # an entry's own unit: a depth's (m) settling time (s) or overshoot (%)
    if own:
        when, unit = _ENTRIES.get(entry, entry.replace("_", " ")), own
    return f"{name.replace('_', ' ')}{', ' + when if when else ''}" + (f" ({unit})" if unit else ""), 1.0


def _unit_of(name: str) -> tuple[str, str]:
    """``(words, unit)`` of a column's part by its suffix (``depth_m``: ``("depth", "m")``); no unit: ``(name, "")``."""
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return name[: -len(suffix)], unit
    return name, ""


def parameter_label(column: str) -> str:
    """A varied column's axis label: its key, with a unit when the key is a known one."""
    key = re.sub(r"\[\d+\]$", "", column)
    unit = _KEY_UNITS.get(key) or _KEY_UNITS.get(key.rsplit(".", 1)[-1])
    return f"{column} ({unit})" if unit else column


def chosen_metrics(frame, metrics: list[str], ok: np.ndarray) -> tuple[list[str], list[str]]:
    """The metrics to draw (at most :data:`MAX_METRIC_ROWS`, most telling first) and those left out as constant."""
    varying: list[str] = []
    constant: list[str] = []
    for m in metrics:
        v = frame[m].to_numpy(dtype=float)[ok]
        v = v[np.isfinite(v)]
        spread = np.ptp(v) if v.size else 0.0
        (varying if v.size and spread > 1e-9 * max(np.abs(v).max(), 1e-300) else constant).append(m)
    angles = [m for m in varying if re.fullmatch(r"(phi|theta|psi)_error_rad\.max_last_90pct", m)]
    worst_angle = max(angles, key=lambda m: float(np.nanmedian(frame[m].to_numpy(dtype=float)[ok])), default=None)
    order: list[str | None] = ["position_error_m.final", "position_error_m.max_last_90pct", worst_angle,
                               # a setpoint autopilot's step responses
                               "depth_m.final_error", "heading_deg.final_error", "depth_m.settling_time_s",
                               "heading_deg.settling_time_s",
                               "thrust.peak_fraction", "actuators.peak_fraction", "thrust.time_saturated_s",
                               "actuators.time_saturated_s"]
    chosen = [m for m in order if m is not None and m in varying]

    def redundant(m: str) -> bool:  # a step's band (its size) and its end value beside the final error
        return m.endswith(".band") or (m.endswith(".final") and m[:-len("final")] + "final_error" in varying)

    chosen += [m for m in varying if m not in chosen and m != "nfev" and not m.startswith(("phi", "theta", "psi"))
               and not redundant(m)]
    if not chosen and "nfev" in varying:
        chosen = ["nfev"]
    return chosen[:MAX_METRIC_ROWS], [m for m in constant if m != "nfev"]


def _positions(column) -> tuple[np.ndarray, list[str] | None]:
    """A varied column's values as x positions: the numbers, or for words the index of each distinct value
    (in order of first appearance) with the words to name them."""
    from auvtrack.sweeps.store import numeric

    if numeric(column):
        return column.to_numpy(dtype=float), None
    words = column.astype(str)
    names = list(dict.fromkeys(words.tolist()))
    return words.map({n: float(k) for k, n in enumerate(names)}).to_numpy(dtype=float), names


def _log_scale(values: np.ndarray) -> bool:
    v = values[np.isfinite(values) & (values > 0)]
    return v.size > 1 and v.max() / v.min() > 100


def sweep_figure(frame, spec, metrics: list[str], params: list[str]):
    """Distribution of each chosen metric, and the metric against each varied parameter.

    Parameters
    ----------
    frame : pandas.DataFrame
        The sweep's rows (metrics of runs not ok are NaN).
    spec : SweepSpec
    metrics, params : list of str
        Metric columns and varied columns that take more than one value (numbers, or words: categories).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.transforms import blended_transform_factory

    status = frame["status"].to_numpy(dtype=str) if "status" in frame.columns else np.full(len(frame), "ok")
    ok = status == "ok"
    shown, constant = chosen_metrics(frame, metrics, ok)
    params = params[:MAX_PARAMETER_COLUMNS]
    rows, cols = max(1, len(shown)), 1 + len(params)
    fig = Figure(figsize=(min(11.0, 4.0 * cols), 0.9 + 2.8 * rows), layout="constrained")  # 1100 px: the page's width
    counts = {s: int((status == s).sum()) for s in ("ok", "failed", "invalid")}
    rng = np.random.default_rng(0)
    drawn = np.flatnonzero(ok)
    if drawn.size > MAX_POINTS:
        drawn = np.sort(rng.choice(drawn, MAX_POINTS, replace=False))
    marks = {"failed": ("x", "tab:red"), "invalid": ("+", "black")}
    for i, m in enumerate(shown):
        title, factor = metric_title(m)
        unit = title[title.rfind("(") + 1: -1] if title.endswith(")") else ""
        title = title[: title.rfind(" (")] if unit else title
        y = frame[m].to_numpy(dtype=float) * factor
        good = y[ok & np.isfinite(y)]
        log = _log_scale(good)
        ax = fig.add_subplot(rows, cols, i * cols + 1)
        bins: Any = 30
        if log:
            good = good[good > 0]
            bins = np.logspace(np.log10(good.min()), np.log10(good.max()), 30)
            bins[0], bins[-1] = good.min(), good.max()  # 10**log10(v) may miss v by an ulp: the extremes drop out
            ax.set_xscale("log")
        if good.size:
            ax.hist(good, bins=bins, color="tab:blue")
        ax.set_xlabel(unit or "value")
        ax.set_ylabel("ok runs")
        ax.set_title(textwrap.fill(f"{title} ({good.size:,} ok runs)", 30), fontsize=10, fontweight="bold")
        for j, p in enumerate(params):
            ax = fig.add_subplot(rows, cols, i * cols + 2 + j)
            x, names = _positions(frame[p])
            ax.scatter(x[drawn], y[drawn], s=8 if names is None else 30, alpha=0.6, color="tab:blue")
            if names is not None:  # a key of words: one column of points per value, named
                ax.set_xticks(range(len(names)), names)
            if log:
                ax.set_yscale("log")
            trans = blended_transform_factory(ax.transData, ax.transAxes)
            for s, (marker, color) in marks.items():
                which = status == s
                if which.any():  # no metrics (NaN): drawn along the bottom edge at their parameter value
                    ax.scatter(x[which], np.full(which.sum(), 0.03), s=30, marker=marker, color=color,
                               transform=trans, clip_on=False)
            finite = x[np.isfinite(x)]
            if finite.size:  # the crosses' values too (a transform in axes units does not widen the limits)
                lo, hi = float(finite.min()), float(finite.max())
                pad = 0.05 * (hi - lo) if hi > lo else 0.05 * max(abs(lo), 1.0)
                ax.set_xlim(lo - pad, hi + pad)
            ax.set_xlabel(parameter_label(p))
            ax.set_ylabel(unit if j == 0 else "")
            ax.set_title(f"against {p}", fontsize=10)
    if not shown:
        ax = fig.add_subplot(1, 1, 1)
        ax.set_axis_off()
        ax.text(0.5, 0.5, "no metric varies over the ok runs" if counts["ok"] else "no run ended ok",
                ha="center", va="center", fontsize=12)
    handles = [Line2D([], [], ls="", marker="o", color="tab:blue", label=f"ok ({counts['ok']})")]
    for s, (marker, color) in marks.items():
        if counts[s]:
            what = "stopped early" if s == "failed" else "values the scenario refuses"
            handles.append(Line2D([], [], ls="", marker=marker, color=color, markersize=8,
                                  label=f"{s} ({counts[s]}: {what}; no metrics, drawn at the bottom)"))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=10, frameon=False)
    head = f"sweep of {literal(spec.name)}: {len(frame):,} of {spec.total:,} runs"
    names = list(dict.fromkeys(metric_title(c)[0] for c in constant))
    note = "\n" + textwrap.fill(f"not drawn, one value in every ok run: {', '.join(names)}", 110) if names else ""
    fig.suptitle(head + note, fontsize=12)
    return fig
