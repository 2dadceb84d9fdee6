"""Figures of a dynamic run: each thruster's force against its limits, velocities commanded vs achieved.

Like :mod:`auvtrack.plotting`, every function takes a
:class:`~auvtrack.result.Result` and returns a :class:`matplotlib.figure.Figure`;
:data:`FIGURES` lists the files ``auvtrack run`` writes for a dynamic run.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from .result import Result

__all__ = ["thrusters_figure", "velocity_tracking_figure", "FIGURES", "is_dynamic"]

_NAMES = ("u", "v", "w", "p", "q", "r")


def is_dynamic(result: Result) -> bool:
    """True for a run with thrusters or commanded velocities (a dynamic scenario)."""
    return "u_cmd" in result.data


def thrusters_figure(result: Result) -> Figure:
    """Force of each thruster (N) against time, with its limits as dashed lines; saturation shaded."""
    t = result.t
    names = sorted((n for n in result.data if n.startswith("thrust_")), key=lambda n: int(n.split("_")[1]))
    limits = result.settings.get("dynamics", {}).get("thrust_limits", [])
    fig = Figure(figsize=(9, 1.5 * max(len(names), 1) + 1.0), dpi=100)
    axes = fig.subplots(max(len(names), 1), 1, sharex=True, squeeze=False)[:, 0]
    saturated = result.data.get("saturated")
    for i, (ax, name) in enumerate(zip(axes, names)):
        ax.plot(t, result[name], lw=1.2, color="tab:blue")
        if i < len(limits):
            for value in limits[i]:
                if np.isfinite(value):
                    ax.axhline(value, color="tab:red", ls="--", lw=0.9)
        if saturated is not None and saturated.any():
            ax.fill_between(t, 0, 1, where=saturated > 0, color="tab:red", alpha=0.15,
                            transform=ax.get_xaxis_transform())
        ax.set_ylabel(f"{name[7:]} (N)")
        ax.grid(alpha=0.3)
    axes[0].set_title("thrust of each thruster; dashed: its limits; shaded: allocation saturated", fontsize=10,
                      loc="left")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{result.scenario}: thrusters", fontsize=12)
    fig.tight_layout()
    return fig


def velocity_tracking_figure(result: Result) -> Figure:
    """Actuated velocities relative to the water: commanded V_adr (dashed) against achieved (solid)."""
    t = result.t
    act = [n for n in _NAMES if np.isfinite(result[f"{n}_cmd"]).any()]
    fig = Figure(figsize=(9, 1.6 * max(len(act), 1) + 1.0), dpi=100)
    axes = fig.subplots(max(len(act), 1), 1, sharex=True, squeeze=False)[:, 0]
    for ax, n in zip(axes, act):
        unit = "m/s" if n in "uvw" else "rad/s"
        ax.plot(t, result[f"{n}_cmd"], ls="--", color="k", lw=1.0, label=f"{n} commanded (V_adr)")
        ax.plot(t, result[n], color="tab:blue", lw=1.2, label=f"{n} achieved")
        ax.set_ylabel(f"{n} ({unit})")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_title("velocity loop: commanded against achieved, relative to the water", fontsize=10, loc="left")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{result.scenario}: velocities commanded and achieved", fontsize=12)
    fig.tight_layout()
    return fig


#: File name -> figure function, for dynamic runs.
FIGURES = {"thrusters.png": thrusters_figure, "velocity_tracking.png": velocity_tracking_figure}
