"""The pieces of a time-series picture, independent of how it is drawn: curves, panels, peaks, levels.

A :class:`Panel` is one set of axes: its series (time in s, values in the
panel's unit), labels, the default y range and the peaks that range leaves
off. Matplotlib (:mod:`auvtrack.views.plotting`) and Plotly
(:mod:`auvtrack.views.report`) draw the same panels; the builders of the
panels are in :mod:`auvtrack.views.panels` and :mod:`auvtrack.views.error_panels`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from auvtrack.signals import describe

__all__ = ["literal", "Series", "Peak", "Level", "Panel", "COLORS", "PATH_COLORS", "symbol", "steady_range",
           "clip_to_steady"]

#: Matplotlib's tab10, as hex so that Plotly reads them too.
COLORS = {"x": "#1f77b4", "y": "#ff7f0e", "z": "#2ca02c", "phi": "#9467bd", "theta": "#8c564b",
          "psi": "#e377c2", "u": "#1f77b4", "v": "#ff7f0e", "w": "#2ca02c", "p": "#9467bd",
          "q": "#8c564b", "r": "#e377c2"}
#: Colours of the paths in the 3D pictures (PNG, video, report).
PATH_COLORS = {"reference": "#d62728", "head": "#1f77b4", "cg": "#ff7f0e"}


def symbol(name: str) -> str:
    """The display name of a signal (:mod:`auvtrack.signals`): Greek letters for the angles, else the name."""
    return describe(name).display


def literal(text: str) -> str:
    """``text`` (a scenario's name: the user's) as Matplotlib draws it literally: a ``$`` is a dollar sign.

    Matplotlib reads text between two ``$`` as maths: a file ``m$$.toml`` made every title fail to parse,
    an internal error after the data were written.
    """
    return text.replace("$", r"\$")


@dataclass(frozen=True)
class Series:
    """One curve: ``y`` (panel unit) against ``t`` (s), both shape (n,)."""

    label: str
    t: NDArray
    y: NDArray
    color: str = "black"
    width: float = 1.3
    dash: bool = False


@dataclass(frozen=True)
class Peak:
    """A value left off a panel's default y range: where and how large, in the panel's unit."""

    label: str
    t: float
    y: float
    unit: str
    color: str


@dataclass(frozen=True)
class Level:
    """A horizontal reference line at ``y`` with its explanation."""

    y: float
    label: str


@dataclass
class Panel:
    """One set of axes of a figure.

    Attributes
    ----------
    key : str
        Identifier (``"transient-position"``, ``"velocity-linear"``, ...).
    title, ylabel : str
    series : list of Series
    log : bool
        Logarithmic y axis.
    ylim : (float, float) or None
        Default y range; None fits every value.
    peaks : list of Peak
        Values outside ``ylim``, to be marked on its edge.
    levels : list of Level
        Horizontal reference lines.
    half : bool
        Drawn half width, beside the next half panel (PNG only).
    """

    key: str
    title: str
    ylabel: str
    series: list[Series]
    log: bool = False
    ylim: tuple[float, float] | None = None
    peaks: list[Peak] = field(default_factory=list)
    levels: list[Level] = field(default_factory=list)
    half: bool = False




def steady_range(t: NDArray, values: NDArray, t0: float, pad: float = 0.1) -> tuple[float, float] | None:
    """The y range of ``values`` (n, k) over ``t >= t0``, padded; None when every value fits in it anyway.

    A range is returned only when the values before ``t0`` would stretch the
    axis to more than twice the steady range's height.
    """
    values = np.asarray(values, dtype=float).reshape(len(t), -1)
    late = np.asarray(t) >= t0
    if not late.any() or late.all():
        return None
    lo, hi = float(np.nanmin(values[late])), float(np.nanmax(values[late]))
    margin = pad * max(hi - lo, 1e-3 * max(abs(lo), abs(hi)), 1e-9)
    lo, hi = lo - margin, hi + margin
    full_lo, full_hi = float(np.nanmin(values)), float(np.nanmax(values))
    if max(full_hi, hi) - min(full_lo, lo) <= 2 * (hi - lo):
        return None
    return lo, hi


def clip_to_steady(panel: Panel, t0: float, unit: str, fine: list[tuple[NDArray, NDArray]]) -> Panel:
    """Set the panel's default range to its steady motion and record the peaks it leaves off.

    ``fine`` holds, per series, (t, y) samples of the start at the resolution
    of the transient panels, so that a peak between two samples is found.
    """
    if not panel.series:
        return panel
    t = panel.series[0].t
    rng = steady_range(t, np.column_stack([s.y for s in panel.series]), t0)
    if rng is None:
        return panel
    panel.ylim = rng
    for s, (tf, yf) in zip(panel.series, fine):
        tt, yy = np.concatenate([s.t, tf]), np.concatenate([s.y, yf])
        # a curve may leave the range at both edges: mark the farthest point beyond each edge
        above, below = yy > rng[1], yy < rng[0]
        if above.any():
            i = int(np.argmax(np.where(above, yy, -np.inf)))
            panel.peaks.append(Peak(s.label, float(tt[i]), float(yy[i]), unit, s.color))
        if below.any():
            i = int(np.argmin(np.where(below, yy, np.inf)))
            panel.peaks.append(Peak(s.label, float(tt[i]), float(yy[i]), unit, s.color))
    return panel
