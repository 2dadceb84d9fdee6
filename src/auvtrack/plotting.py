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
from .signals import ANGLES, ANGULAR, LINEAR, POSITIONS, SYMBOL

__all__ = ["trajectory_figure", "errors_figure", "velocities_figure", "save_all", "equal_box", "FIGURES"]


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


COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green", "phi": "tab:purple", "theta": "tab:brown",
          "psi": "tab:pink", "u": "tab:blue", "v": "tab:orange", "w": "tab:green", "p": "tab:purple",
          "q": "tab:brown", "r": "tab:pink"}


def trajectory_figure(result: Result) -> Figure:
    """3D paths of the reference (dashed), of E and of the CG, start and end marked.

    Equal scale on all axes; NED made visible: z (down) is drawn downwards.

    Returns
    -------
    matplotlib.figure.Figure
        800 x 750 pixels at its dpi of 100.
    """
    ref = result.columns(["xe_ref", "ye_ref", "ze_ref"])
    head = result.columns(["xe", "ye", "ze"])
    cg = result.columns(["x", "y", "z"])
    fig = Figure(figsize=(8, 7.5), dpi=100)
    ax = fig.add_subplot(projection="3d")
    ax.plot(*cg.T, color="0.55", lw=1.0, label="centre of gravity")
    ax.plot(*head.T, color="tab:blue", lw=2.2, alpha=0.85, label="head E")
    ax.plot(*ref.T, "--", color="tab:red", lw=1.3, dashes=(4, 3), label="reference of E")
    ax.scatter(*head[0], color="tab:green", s=45, marker="o", label="start of E", depthshade=False)
    ax.scatter(*head[-1], color="black", s=55, marker="X", label="end of E", depthshade=False)
    centre, half = equal_box(ref, head, cg)
    _set_ned_axes(ax, centre, half)
    status = "" if result.ok else f" [{result.status}]"
    ax.set_title(f"{result.scenario}{status}: paths, inertial frame (NED, z down)")
    ax.legend(loc="upper left", fontsize=9)
    fig.subplots_adjust(left=0.02, right=0.95, bottom=0.04, top=0.95)
    return fig


def _transient_end(result: Result) -> float:
    """A few time constants of the slowest gain, or the whole run if shorter."""
    gains = result.settings.get("gain") or [1.0]
    return float(min(result.t[-1], 8.0 / min(gains))) if result.t.size > 1 else 1.0


def errors_figure(result: Result) -> Figure:
    """Tracking error of E against time: components and norm, and the norm on a log scale.

    The linear panels show the transient (8 time constants); the log panel the
    whole run, where exponential convergence is a straight line of slope
    -lambda (drawn dashed for reference when all gains are equal).
    """
    t = result.t
    pos = [n for n in result.controlled if n in POSITIONS]
    ang = [n for n in result.controlled if n in ANGLES]
    rows = (1 if pos else 0) + (1 if ang else 0) + 1
    fig = Figure(figsize=(9, 2.6 * rows + 0.6), dpi=100)
    grid = fig.add_gridspec(rows, 2)
    axes = [fig.add_subplot(grid[i, :]) for i in range(rows - 1)]
    axes += [fig.add_subplot(grid[rows - 1, 0]), fig.add_subplot(grid[rows - 1, 1])]
    t_tr = _transient_end(result)
    fine = result.at(np.linspace(0.0, t_tr, 600))  # the dense output where there is one
    k = 0
    norms = {}
    for group, unit, label in ((pos, "m", "position"), (ang, "rad", "angle")):
        if not group:
            continue
        ax = axes[k]
        k += 1
        names = [f"err_{n}" for n in group]
        norms[label] = (np.linalg.norm(result.columns(names), axis=1), unit)
        errs = np.column_stack([fine[c] for c in names])
        for n, e in zip(group, errs.T):
            ax.plot(fine["t"], e, color=COLORS[n], lw=1.3, label=f"{SYMBOL.get(n, n)}")
        ax.plot(fine["t"], np.linalg.norm(errs, axis=1), color="black", lw=1.6, alpha=0.8, label="norm")
        ax.axhline(0, color="0.6", lw=0.7)
        ax.set_ylabel(f"{label} error ({unit})")
        ax.set_title(f"{label} error of E, eta_d - eta_E (first {t_tr:.3g} s)", fontsize=10, loc="left")
        ax.legend(loc="upper right", fontsize=8, ncol=len(group) + 1)
        ax.grid(alpha=0.3)
    floor = 1e-16
    gains = result.settings.get("gain") or []
    t_conv = float(min(t[-1], 30.0 / min(gains))) if gains else t[-1]
    early = result.at(np.linspace(0.0, t_conv, 600))
    for ax, tt, span, title in ((axes[k], early["t"], early, f"convergence (first {t_conv:.3g} s)"),
                                (axes[k + 1], t, result.data, "whole run")):
        for label, (_, unit) in norms.items():
            group = pos if label == "position" else ang
            norm = np.linalg.norm(np.column_stack([span[f"err_{n}"] for n in group]), axis=1)
            ax.semilogy(tt, np.maximum(norm, floor), lw=1.5, color="black" if label == "position" else "tab:purple",
                        label=f"|{label} error| ({unit})")
        if gains and len(set(gains)) == 1 and norms and title.startswith("convergence"):
            norm0 = max(n[0][0] for n in norms.values())
            if norm0 > 0:
                ax.semilogy(tt, np.maximum(norm0 * np.exp(-gains[0] * tt), floor), ls="--", color="tab:red", lw=1,
                            label=f"e0 exp(-{gains[0]:g} t)")
        ax.set_ylim(bottom=max(floor, ax.get_ylim()[0]))
        ax.set_xlabel("t (s)")
        ax.set_title(f"error norm, log scale: {title}", fontsize=10, loc="left")
        ax.grid(alpha=0.3, which="both")
    axes[k].set_ylabel("error norm")
    axes[k].legend(loc="upper right", fontsize=8)
    fig.suptitle(f"{result.scenario}: tracking error of E", fontsize=12)
    fig.tight_layout()
    return fig


def velocities_figure(result: Result) -> Figure:
    """Commanded velocities (V_adr on the actuated entries) and the states nobody controls.

    Y ranges are set by the signals after the transient; an initial peak that
    would flatten the rest is noted in the legend instead.
    """
    t = result.t
    actuated = [n for n in LINEAR + ANGULAR if n in _actuated(result)]
    free = [n for n in POSITIONS + ANGLES if n not in result.controlled]
    groups = [(g, u) for g, u in (([n for n in actuated if n in LINEAR], "m/s"),
                                   ([n for n in actuated if n in ANGULAR], "rad/s")) if g]
    panels = len(groups) + (1 if free else 0)
    fig = Figure(figsize=(9, 2.6 * max(panels, 1) + 0.6), dpi=100)
    axes = fig.subplots(max(panels, 1), 1, squeeze=False)[:, 0]
    late = t >= min(_transient_end(result), 0.5 * t[-1])
    for ax, (group, unit) in zip(axes, groups):
        for n in group:
            v = result[n]
            ax.plot(t, v, color=COLORS[n], lw=1.3, label=n)
        _robust_ylim(ax, result.columns(group), late, unit)
        ax.set_ylabel(f"V_adr ({unit})")
        ax.set_title(f"commanded {'linear' if unit == 'm/s' else 'angular'} velocities relative to the water "
                     "(eq. 38)", fontsize=10, loc="left")
        ax.legend(loc="best", fontsize=8, ncol=4)
        ax.grid(alpha=0.3)
    if free:
        ax = axes[len(groups)]
        for n in free:
            if n in ANGLES:
                ax.plot(t, _wrapped_degrees(result[n]), color=COLORS[n], lw=1.4, label=f"{SYMBOL[n]} (deg)")
                ax.set_ylim(-185, 185)
                ax.set_yticks(range(-180, 181, 90))
            else:
                ax.plot(t, result[f"{n}e"], color=COLORS[n], lw=1.4, label=f"{n} of E (m)")
        ax.set_title("uncontrolled outputs, free to drift: " + ", ".join(free), fontsize=10, loc="left")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(f"{result.scenario}: commands and free states", fontsize=12)
    fig.tight_layout()
    return fig


def _wrapped_degrees(angle: np.ndarray) -> np.ndarray:
    """Degrees in [-180, 180), with NaN breaks where the wrap jumps (no vertical lines)."""
    deg = np.remainder(np.degrees(angle) + 180.0, 360.0) - 180.0
    jumps = np.abs(np.diff(deg)) > 180.0
    deg[1:][jumps] = np.nan
    return deg


def _actuated(result: Result) -> list[str]:
    names = result.settings.get("actuated")
    if names:
        return list(names)
    return [n for n in LINEAR + ANGULAR if np.any(result[n] != 0)]


def _robust_ylim(ax, values: np.ndarray, late: np.ndarray, unit: str) -> None:
    """Fit the y range to the signals after the transient; note a peak left off the scale."""
    if not late.any():
        return
    lo, hi = float(values[late].min()), float(values[late].max())
    pad = 0.1 * max(hi - lo, 1e-3)
    lo, hi = lo - pad, hi + pad
    peak = float(np.abs(values).max())
    if peak > 3 * max(abs(lo), abs(hi)):
        ax.set_ylim(lo, hi)
        ax.plot([], [], " ", label=f"initial peak {peak:.3g} {unit} off scale")


FIGURES = {
    "trajectory.png": trajectory_figure,
    "errors.png": errors_figure,
    "velocities.png": velocities_figure,
}


def save_all(result: Result, folder: str | Path) -> list[Path]:
    """Write the PNG figures of a run into ``folder``; return their paths."""
    from .dynamic_plots import FIGURES as DYNAMIC
    from .dynamic_plots import is_dynamic

    folder = Path(folder)
    written = []
    for name, make in {**FIGURES, **(DYNAMIC if is_dynamic(result) else {})}.items():
        path = folder / name
        make(result).savefig(path)
        written.append(path)
    return written
