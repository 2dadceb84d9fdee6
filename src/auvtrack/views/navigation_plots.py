"""``navigation.png``: a run whose controller read the navigation filter's estimate (:mod:`auvtrack.navigation`).

Panels, from the run's columns (:mod:`auvtrack.navigation.columns`), so a saved run draws it again:

* the position errors (truth minus estimate, NED, m) with the filter's 2-sigma bounds;
* the attitude error (rotation vector, deg) with its 2-sigma bounds;
* the accelerometer and gyro biases, estimated (with 2 sigma) against true;
* the NEES (15 dof) with its 95 % interval of one run;
* when each aiding sensor's update came (a row per sensor).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from auvtrack.results.result import Result
from auvtrack.views.panel_types import literal

__all__ = ["navigation_figure", "has_navigation"]

_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c")
_AIDS = ("dvl", "depth", "compass", "usbl", "gnss")


def has_navigation(result: Result) -> bool:
    """True for a run whose controller read an estimate (the ``x_hat`` column)."""
    return "x_hat" in result.data


def _errors(ax, result: Result, names: tuple[str, ...], scale: float, unit: str, title: str) -> None:
    t = result.t
    for name, color in zip(names, _COLORS):
        e, sd = scale * result[f"nav_err_{name}"], scale * result[f"sd_{name}"]
        ax.plot(t, e, color=color, lw=1.0, label=f"{name[-1]} error")
        ax.fill_between(t, -2 * sd, 2 * sd, color=color, alpha=0.12, lw=0)
        ax.plot(t, 2 * sd, color=color, lw=0.6, ls="--")
        ax.plot(t, -2 * sd, color=color, lw=0.6, ls="--")
    ax.set_ylabel(unit)
    ax.set_title(title + " (dashed: 2 sigma)", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", ncol=3)
    ax.grid(alpha=0.3)


def _biases(ax, result: Result, kind: str, scale: float, unit: str, title: str) -> None:
    t = result.t
    for axis, color in zip("xyz", _COLORS):
        name = f"{kind}_{axis}"
        est, sd = scale * result[f"{name}_hat"], scale * result[f"sd_{name}"]
        ax.plot(t, est, color=color, lw=1.0, label=f"{axis} estimated")
        ax.fill_between(t, est - 2 * sd, est + 2 * sd, color=color, alpha=0.12, lw=0)
        ax.plot(t, scale * result[name], color=color, lw=1.2, ls=":", label=f"{axis} true")
    ax.set_ylabel(unit)
    ax.set_title(title + " (band: 2 sigma; dotted: true)", fontsize=10)
    ax.legend(fontsize=7, loc="upper right", ncol=3)
    ax.grid(alpha=0.3)


def _nees(ax, result: Result) -> None:
    from auvtrack.navigation.consistency import chi2_interval

    low, high = chi2_interval(15, 1)
    nees = result["nees"]
    ax.semilogy(result.t, np.maximum(nees, 1e-3), color="k", lw=0.8, label="NEES")
    ax.axhline(low, color="#d62728", ls="--", lw=0.8)
    ax.axhline(high, color="#d62728", ls="--", lw=0.8)
    inside = float(np.mean((nees >= low) & (nees <= high))) if nees.size else float("nan")
    ax.set_title(f"NEES, 15 dof: 95 % interval of one run [{low:.1f}, {high:.1f}] (red); "
                 f"{100 * inside:.0f} % of samples inside", fontsize=10)
    ax.grid(alpha=0.3, which="both")


def _aids(ax, result: Result) -> None:
    present = [a for a in _AIDS if f"nis_{a}" in result.data]
    for row, name in enumerate(present):
        when = result.t[np.isfinite(result[f"nis_{name}"])]
        ax.plot(when, np.full(when.size, row), "|", ms=8, color=_COLORS[row % 3])
    ax.set_yticks(range(len(present)), present)
    ax.set_ylim(-0.7, len(present) - 0.3)
    ax.set_title("aiding updates (a mark per sample interval with one)", fontsize=10)
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3, axis="x")


def navigation_figure(result: Result) -> Figure:
    """Errors with their 2-sigma bounds, biases estimated against true, NEES, the aids' updates (module notes)."""
    fig = Figure(figsize=(13, 11), dpi=100)
    grid = fig.add_gridspec(3, 2)
    _errors(fig.add_subplot(grid[0, 0]), result, ("x", "y", "z"), 1.0, "m", "position error, truth - estimate, NED")
    _errors(fig.add_subplot(grid[1, 0]), result, ("rx", "ry", "rz"), 180.0 / np.pi, "deg",
            "attitude error (rotation vector, body)")
    _biases(fig.add_subplot(grid[0, 1]), result, "ba", 1.0, "m/s^2", "accelerometer bias")
    _biases(fig.add_subplot(grid[1, 1]), result, "bg", 180.0 / np.pi * 3600.0, "deg/h", "gyro bias")
    _nees(fig.add_subplot(grid[2, 0]), result)
    _aids(fig.add_subplot(grid[2, 1]), result)
    summary = result.navigation()
    fig.suptitle(f"{literal(result.scenario)}: navigation in the loop; position error RMS "
                 f"{summary['position_rms_m']:.3g} m, "
                 f"final {summary['position_final_m']:.3g} m after {summary['distance_m']:.0f} m travelled",
                 fontsize=11)
    fig.tight_layout()
    return fig
