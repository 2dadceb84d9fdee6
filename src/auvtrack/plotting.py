"""Static figures of a run (Matplotlib): paths in 3D, errors, velocities.

Every function takes a :class:`~auvtrack.result.Result` and returns a
:class:`matplotlib.figure.Figure`, so that a notebook can show it; ``save_all``
writes the PNG files of ``auvtrack run``. Figures are made without pyplot, so
nothing here touches a global backend or needs closing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .result import Result

__all__ = ["trajectory_figure", "save_all", "equal_box"]


def equal_box(*clouds: np.ndarray, pad: float = 0.05) -> tuple[np.ndarray, float]:
    """Centre and half-width of a cube holding every point of ``clouds`` ((n, 3) each)."""
    pts = np.vstack([np.asarray(c).reshape(-1, 3) for c in clouds])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = (lo + hi) / 2
    half = max(float((hi - lo).max()) / 2 * (1 + pad), 1e-3)
    return centre, half


def _set_ned_axes(ax, centre: np.ndarray, half: float) -> None:
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    # NED: z points down, so draw larger z lower.
    ax.set_zlim(centre[2] + half, centre[2] - half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x north (m)")
    ax.set_ylabel("y east (m)")
    ax.set_zlabel("z down (m)")


def trajectory_figure(result: Result) -> Figure:
    """3D paths of the reference (dashed), of E and of the CG, start and end marked.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ref = result.columns(["xe_ref", "ye_ref", "ze_ref"])
    head = result.columns(["xe", "ye", "ze"])
    cg = result.columns(["x", "y", "z"])
    fig = Figure(figsize=(8, 7.5), dpi=100)
    ax = fig.add_subplot(projection="3d")
    ax.plot(*ref.T, "--", color="tab:red", lw=1.4, label="reference of E")
    ax.plot(*head.T, color="tab:blue", lw=1.6, label="head E")
    ax.plot(*cg.T, color="0.35", lw=1.0, alpha=0.8, label="centre of gravity")
    ax.scatter(*head[0], color="tab:green", s=40, marker="o", label="start", depthshade=False)
    ax.scatter(*head[-1], color="black", s=50, marker="X", label="end", depthshade=False)
    centre, half = equal_box(ref, head, cg)
    _set_ned_axes(ax, centre, half)
    ax.set_title(f"{result.scenario}: paths in the inertial frame (NED)")
    ax.legend(loc="upper left", fontsize=9)
    fig.tight_layout()
    return fig


def save_all(result: Result, folder: str | Path) -> list[Path]:
    """Write the PNG figures of a run into ``folder``; return their paths."""
    folder = Path(folder)
    written = []
    for name, make in (("trajectory.png", trajectory_figure),):
        fig = make(result)
        path = folder / name
        fig.savefig(path)
        written.append(path)
    return written
