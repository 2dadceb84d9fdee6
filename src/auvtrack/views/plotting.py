"""Static figures of a run (Matplotlib): paths in 3D, errors, velocities.

Every function takes a :class:`~auvtrack.results.result.Result` and returns a
:class:`matplotlib.figure.Figure`, so that a notebook can show it; ``save_all``
writes the PNG files of ``auvtrack run``. Figures are made without pyplot, so
nothing here touches a global backend or needs closing. The time-series
panels come from :mod:`auvtrack.views.panels`, which the report draws too.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from auvtrack.results.result import Result
from auvtrack.views.panel_types import literal
from auvtrack.views.panels import PATH_COLORS, Panel, error_panels, is_setpoint, path_labels, velocity_panels, waypoints
from auvtrack.views.run_kind import error_story

__all__ = ["trajectory_figure", "errors_figure", "velocities_figure", "depth_heading_figure", "save_all", "view_box",
           "flat_box", "has_data", "drawn_figures",
           "FIGURES", "SETPOINT_FIGURES", "figures_for"]



def view_box(*clouds: np.ndarray, pad: float = 0.05, min_fraction: float = 0.4) -> tuple[np.ndarray, np.ndarray]:
    """Centre and half-widths of a box around every point of ``clouds`` ((n, 3) each), m.

    The box fits the motion (a flat path gets a flat box) but no side is
    shorter than ``min_fraction`` of the longest, so that a straight line
    still has room around it. Drawn with :func:`set_ned_axes`, which gives
    every axis the same scale.

    Returns
    -------
    centre : ndarray, shape (3,)
    half : ndarray, shape (3,)
        Half-width of each side, > 0.
    """
    pts = np.vstack([np.asarray(c).reshape(-1, 3) for c in clouds])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    half = (hi - lo) / 2 * (1 + pad)
    half = np.maximum(half, max(float(half.max()), 1e-3) * min_fraction)
    return (lo + hi) / 2, half


#: Motion whose vertical extent is below this fraction of its horizontal one is drawn with its depth exaggerated.
FLAT_FRACTION = 0.1
#: Height of the box of a nearly flat motion, as a fraction of its longest horizontal side.
FLAT_BOX_HEIGHT = 0.3


def flat_box(*clouds: np.ndarray, pad: float = 0.05) -> tuple[np.ndarray, np.ndarray, float]:
    """:func:`view_box`, or for a nearly flat motion a box whose height is fitted to the depths it spans.

    Returns
    -------
    centre, half : ndarray, shape (3,)
        As :func:`view_box`.
    exaggeration : float
        How much the vertical is stretched against the horizontal (1: true
        proportions, one scale on all axes).
    """
    pts = np.vstack([np.asarray(c).reshape(-1, 3) for c in clouds])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    spans = hi - lo
    horizontal = float(max(spans[0], spans[1]))
    if horizontal <= 0 or spans[2] >= FLAT_FRACTION * horizontal:
        centre, half = view_box(*clouds, pad=pad)
        return centre, half, 1.0
    centre, half = view_box(*clouds, pad=pad)
    half[2] = max(spans[2] / 2 * (1 + 4 * pad), 0.01 * horizontal, 1e-3)  # room around the depths it spans
    height = FLAT_BOX_HEIGHT * float(max(half[0], half[1]))
    return centre, half, height / half[2]


def set_ned_axes(ax, centre: np.ndarray, half: np.ndarray, zoom: float = 1.0, exaggeration: float = 1.0) -> None:
    """Limits ``centre +- half``, one scale on all three axes (the vertical stretched by ``exaggeration``);
    NED: larger z is drawn lower."""
    half = np.broadcast_to(np.asarray(half, dtype=float), (3,))
    ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
    ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
    ax.set_zlim(centre[2] + half[2], centre[2] - half[2])
    drawn = half * np.array([1.0, 1.0, exaggeration])
    ax.set_box_aspect(tuple(drawn / drawn.max()), zoom=zoom)
    ax.set_xlabel("x north (m)")
    ax.set_ylabel("y east (m)")
    stretched = f" (×{exaggeration:.2g} vertical)" if exaggeration > 1.0 else ""
    ax.set_zlabel(f"z down (m){stretched}", labelpad=10)
    ax.tick_params(axis="z", pad=4)


def trajectory_figure(result: Result) -> Figure:
    """3D paths of the reference (dashed), of E and of the CG, start, end and waypoints marked.

    Equal scale on all axes where the motion is 3-D, the box fitted to the
    motion; a nearly flat motion (a survey at one depth) gets a vertical axis
    fitted to its depths (at least 1 % of the horizontal extent), exaggerated,
    and its depths and the range drawn said in the title and the z label
    (:func:`flat_box`). NED made visible: z (down) is drawn downwards.

    Returns
    -------
    matplotlib.figure.Figure
        800 x 750 pixels at its dpi of 100.
    """
    ref = result.columns(["xe_ref", "ye_ref", "ze_ref"])
    head = result.columns(["xe", "ye", "ze"])
    cg = result.columns(["x", "y", "z"])
    labels = path_labels(result)
    fig = Figure(figsize=(8, 7.5), dpi=100)
    ax = fig.add_subplot(projection="3d")
    if labels["cg"] != labels["head"]:
        ax.plot(*cg.T, color=PATH_COLORS["cg"], lw=1.4, label=labels["cg"])
    ax.plot(*head.T, color=PATH_COLORS["head"], lw=2.2, alpha=0.85, label=labels["head"])
    ax.plot(*ref.T, "--", color=PATH_COLORS["reference"], lw=1.3, dashes=(4, 3), label=labels["reference"])
    ax.scatter(*head[0], color="tab:green", s=45, marker="o", label=labels["start"], depthshade=False)
    ax.scatter(*head[-1], color="black", s=55, marker="X", label=labels["end"], depthshade=False)
    marks = waypoints(result)
    if len(marks):
        ax.scatter(*marks.T, s=60, marker="D", facecolors="none", edgecolors="black", linewidths=1.3,
                   label="waypoints", depthshade=False)
    centre, half, stretch = flat_box(ref, head, cg, marks)
    set_ned_axes(ax, centre, half, zoom=0.95, exaggeration=stretch)
    status = "" if result.ok else f" [{result.status}]"
    depths = np.concatenate([ref[:, 2], head[:, 2], cg[:, 2]])
    lo, hi = (round(float(v), 2) + 0.0 for v in (depths.min(), depths.max()))
    z_lo, z_hi = (round(float(v), 2) + 0.0 for v in (centre[2] - half[2], centre[2] + half[2]))
    scale = ("true proportions, one scale on all axes" if stretch == 1.0 else
             f"nearly flat motion: depth exaggerated ×{stretch:.2g}; its depths {lo:g} to {hi:g} m, drawn on "
             f"{z_lo:g} to {z_hi:g} m")
    title = f"{literal(result.scenario)}{status}: paths, inertial frame (NED, z down)\n" + textwrap.fill(scale, 80)
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=9)
    # room for the title by its line count (two lines fit under 0.92; a flat run's wrapped scale takes three)
    fig.subplots_adjust(left=0.0, right=0.9, bottom=0.02, top=min(0.92, 1.0 - 0.04 * (title.count("\n") + 1)))
    return fig


def draw_panel(ax, panel: Panel, legend: str = "upper right") -> None:
    """Draw one :class:`~auvtrack.views.panels.Panel` on Matplotlib axes: curves, range, peaks, levels."""
    for s in panel.series:
        ax.plot(s.t, s.y, color=s.color, lw=s.width, ls="--" if s.dash else "-", label=s.label)
    if panel.log:
        ax.set_yscale("log")
    for k, level in enumerate(panel.levels):  # explained in the legend, which finds room: never over the title
        ax.axhline(level.y, color=("0.3", "tab:red", "tab:green")[k % 3], lw=1.1, ls=":",
                   label=textwrap.fill(level.label.replace("\n", " "), 58))
    if panel.ylim is not None:
        ax.set_ylim(*panel.ylim)
        _mark_peaks(ax, panel)
    elif not panel.log:
        ax.axhline(0, color="0.6", lw=0.7)
    ax.set_ylabel(panel.ylabel)
    ax.set_xlabel("t (s)")
    ax.set_title(panel.title, fontsize=10, loc="left")
    ax.grid(alpha=0.3, which="both" if panel.log else "major")
    ncol = 1 if panel.log or panel.levels else min(len(panel.series), 5)
    ax.legend(loc=legend, fontsize=7.5 if panel.levels else 8, ncol=ncol, framealpha=0.85)


def _mark_peaks(ax, panel: Panel) -> None:
    """A triangle on the axis edge where each peak left the range, and one box listing the peaks."""
    if panel.ylim is None or not panel.peaks:
        return
    lo, hi = panel.ylim
    for peak in panel.peaks:
        up = peak.y > hi
        ax.plot([peak.t], [hi if up else lo], "^" if up else "v", color=peak.color, ms=10, clip_on=False,
                markeredgecolor="black", zorder=5)
    lines = [f"{'▲' if p.y > hi else '▼'} {p.label} reaches {p.y:.3g} {p.unit} at t = {p.t:.2g} s"
             for p in panel.peaks]
    top = sum(p.y > hi for p in panel.peaks) >= len(panel.peaks) / 2
    text = "off scale (the law has no limits):\n" + "\n".join(lines)
    x, y, va = _free_place(ax, panel, text, top)
    ax.text(x, y, text, transform=ax.transAxes, fontsize=8, va=va, ha="left",
            bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.4", alpha=0.92), zorder=6)


def _free_place(ax, panel: Panel, text: str, top: bool) -> tuple[float, float, str]:
    """Where a text box of 8-point ``text`` covers the fewest of the panel's samples: ``(x, y, va)``, axes fraction.

    Candidates: ten columns (left of the legend's upper-right corner) by top, middle and bottom;
    on a tie the side of most peaks (``top``), then the left. The box's size is estimated from its
    characters (0.55 em wide, 1.4 em a line, plus its padding) on the axes' present size.
    """
    fig = ax.figure
    box = ax.get_position()
    width_px, height_px = box.width * fig.get_figwidth() * fig.dpi, box.height * fig.get_figheight() * fig.dpi
    em = 8.0 * fig.dpi / 72.0
    rows = text.split("\n")
    w = (0.55 * em * max(len(r) for r in rows) + 1.2 * em) / width_px
    h = (1.4 * em * len(rows) + 1.6 * em) / height_px
    ax.get_xlim()  # the autoscaled limits applied (Matplotlib defers them)
    to_axes = ax.transData + ax.transAxes.inverted()
    points = [to_axes.transform(np.column_stack([s.t, s.y])[:: max(1, len(s.t) // 2000)]) for s in panel.series]
    cloud = np.concatenate(points) if points else np.empty((0, 2))
    cloud = cloud[np.isfinite(cloud).all(axis=1)]
    rows_y = [(0.95, "top", 0.95 - h), (0.5, "center", 0.5 - h / 2), (0.05, "bottom", 0.05)]
    if not top:
        rows_y = rows_y[::-1]
    corner = 0.92 - 0.07 * min(len(panel.series), 5)  # where the legend's upper-right corner begins (ncol <= 5)
    best: tuple[int, float, float, str] | None = None
    for y, va, bottom in rows_y:
        for x in (0.08, 0.14, 0.2, 0.26, 0.32, 0.38, 0.44, 0.5, 0.56, 0.62):
            if va == "top" and x + w > corner:
                continue
            inside = ((cloud[:, 0] >= x) & (cloud[:, 0] <= x + w) & (cloud[:, 1] >= bottom)
                      & (cloud[:, 1] <= bottom + h))
            count = int(inside.sum())
            if best is None or count < best[0]:
                best = (count, x, y, va)
    if best is None:
        return 0.08, (0.95 if top else 0.05), ("top" if top else "bottom")
    return best[1], best[2], best[3]


def _panel_figure(panels: list[Panel], title: str, subtitle: str = "") -> Figure:
    """Full-width panels stacked, pairs of half panels side by side."""
    rows: list[list[Panel]] = []
    for p in panels:
        if p.half and rows and len(rows[-1]) == 1 and rows[-1][0].half:
            rows[-1].append(p)
        else:
            rows.append([p])
    n = max(len(rows), 1)
    fig = Figure(figsize=(9, 2.8 * n + 0.7), dpi=100)
    grid = fig.add_gridspec(n, 2)
    for i, row in enumerate(rows):
        if len(row) == 1:
            draw_panel(fig.add_subplot(grid[i, :]), row[0], legend="upper right" if row[0].peaks else "best")
        else:
            for j, p in enumerate(row):
                draw_panel(fig.add_subplot(grid[i, j]), p, legend="upper right" if j == 0 else "best")
    text = title + (f"\n{subtitle}" if subtitle else "")
    fig.suptitle(text, fontsize=12 if not subtitle else 10)
    height = fig.get_figheight()
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.06 * text.count("\n") / height))  # room under a long title
    return fig


def errors_figure(result: Result) -> Figure:
    """Tracking error of E against time: components and norm, and the norm on a log scale.

    The linear panels show the transient (8 time constants, from the fine
    samples); the log panels the convergence, where exponential decay is a
    straight line of slope -lambda (drawn dashed when all gains are equal),
    and the whole run, with the level the error settles at explained (the
    integrator's tolerance, or a steady error).
    """
    story = error_story(result)
    caption = textwrap.fill(story.caption(), 125) if story is not None else ""
    return _panel_figure(error_panels(result), f"{literal(result.scenario)}: tracking error of E", caption)


def velocities_figure(result: Result) -> Figure:
    """Commanded velocities (V_adr on the actuated entries) and the outputs nobody controls.

    Y ranges are set by the steady motion; a start-up peak left off the scale
    is marked on the axis edge with its value. Free angles are in degrees,
    continuous (not wrapped to +-180 deg).
    """
    if "u_cmd" in result.data:
        note = "V_adr is what the kinematic law asks of the velocity loop; velocity_tracking.png shows what it achieved"
    else:
        note = "the kinematic law has no velocity or thrust limits: its start-up commands are unbounded"
    return _panel_figure(velocity_panels(result), f"{literal(result.scenario)}: commands and free states", note)


def depth_heading_figure(result: Result) -> Figure:
    """A setpoint run: depth, heading and pitch against their reference models, the setpoints marked."""
    from auvtrack.views.setpoint_panels import setpoint_panels

    return _panel_figure(setpoint_panels(result), f"{literal(result.scenario)}: depth and heading autopilots")


FIGURES = {
    "trajectory.png": trajectory_figure,
    "errors.png": errors_figure,
    "velocities.png": velocities_figure,
}
#: The PNGs of a setpoint run (no tracking error of E, no V_adr: its references are its reference models).
SETPOINT_FIGURES = {"trajectory.png": trajectory_figure, "depth_heading.png": depth_heading_figure}


def figures_for(result: Result) -> dict:
    """``{file name: function Result -> Figure}`` of the PNGs of ``result`` (a dynamic run has more)."""
    from auvtrack.views.dynamic_plots import figures_of
    from auvtrack.views.guidance_plots import guided_kind, manoeuvre_figure, path_following_figure
    from auvtrack.views.ocean_plots import has_ocean, ocean_figure

    ocean = {"ocean.png": ocean_figure} if has_ocean(result) else {}  # a non-constant ocean: the water it met
    ocean.update(navigation_figures(result))  # a controller on the navigation filter's estimate
    kind = guided_kind(result)
    if kind:  # path following, a manoeuvre: no reference models of setpoints, their own picture
        own = path_following_figure if kind == "path-following" else manoeuvre_figure
        return {"trajectory.png": trajectory_figure, f"{kind.replace('-', '_')}.png": own, **figures_of(result),
                **ocean}
    base = SETPOINT_FIGURES if is_setpoint(result) else FIGURES
    return {**base, **figures_of(result), **ocean}


def navigation_figures(result: Result) -> dict:
    """``{"navigation.png": ...}`` for a run whose controller read an estimate, else empty."""
    from auvtrack.views.navigation_plots import has_navigation, navigation_figure

    return {"navigation.png": navigation_figure} if has_navigation(result) else {}


def has_data(fig: Figure) -> bool:
    """True when some axes of ``fig`` draw a finite value: a curve, a marker (not only limits or a zero line).

    A figure without is never written: an empty picture says nothing. An object that is not a Matplotlib
    figure (no axes to read) is taken to have data: only an empty figure is known to be empty.
    """
    axes = getattr(fig, "axes", None)
    if axes is None:
        return True
    for ax in axes:
        for line in ax.get_lines():
            if hasattr(line, "get_data_3d"):
                values = np.asarray(line.get_data_3d()[2], dtype=float)
            elif line.get_transform().contains_branch(ax.transData):
                values = np.asarray(line.get_ydata(), dtype=float)
            else:  # axhline, axvline: a limit, a level, the zero line
                continue
            if np.isfinite(values).any():
                return True
    return False


def drawn_figures(result: Result) -> dict:
    """``{file name: Figure}`` of the pictures of ``result`` that have data (an empty picture is never written)."""
    out = {}
    for name, make in figures_for(result).items():
        fig = make(result)
        if has_data(fig):
            out[name] = fig
    return out


def save_all(result: Result, folder: str | Path) -> list[Path]:
    """Write the PNG figures of a run that have data into ``folder``; return their paths."""
    folder = Path(folder)
    written = []
    for name, fig in drawn_figures(result).items():
        path = folder / name
        fig.savefig(path)
        written.append(path)
    return written
