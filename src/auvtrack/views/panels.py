"""What the time-series pictures show, independent of how they are drawn.

A :class:`Panel` is one set of axes: its series (time in s, values in the
panel's unit), labels, the default y range and the peaks that range leaves
off. Matplotlib (:mod:`auvtrack.views.plotting`) and Plotly (:mod:`auvtrack.views.report`)
draw the same panels, so that the PNGs and the report agree on signals,
units, names and ranges.

Conventions of every picture: angles phi, theta, psi are written φ, θ, ψ and
drawn in degrees, continuous (unwrapped); angle errors in rad, velocities in
m/s and rad/s, time in s. Panels of one figure are built by a list of panel
builders (:data:`ERROR_PANELS`, :data:`VELOCITY_PANELS`): a builder takes a
Result and returns its panels (none when its signals are absent), so that a
new optional signal is one more builder.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from auvtrack.results.result import Result
from auvtrack.signals import ANGLES, ANGULAR, LINEAR, POSITIONS, describe

__all__ = ["Series", "Peak", "Panel", "Level", "is_setpoint", "path_labels", "PATH_LABELS", "error_panels",
           "velocity_panels", "picture_times",
           "transient_end", "steady_start", "steady_range", "waypoints", "symbol", "ERROR_PANELS",
           "VELOCITY_PANELS"]

#: Matplotlib's tab10, as hex so that Plotly reads them too.
COLORS = {"x": "#1f77b4", "y": "#ff7f0e", "z": "#2ca02c", "phi": "#9467bd", "theta": "#8c564b",
          "psi": "#e377c2", "u": "#1f77b4", "v": "#ff7f0e", "w": "#2ca02c", "p": "#9467bd",
          "q": "#8c564b", "r": "#e377c2"}
#: Colours of the paths in the 3D pictures (PNG, video, report).
PATH_COLORS = {"reference": "#d62728", "head": "#1f77b4", "cg": "#ff7f0e"}
#: Labels of the 3D paths (PNG, video, report): the kinematic cascade's, and a setpoint run's, whose
#: controlled point is O and whose reference is the track at the depth reference z_d.
PATH_LABELS = {"reference": "reference of E", "head": "head E", "cg": "centre of gravity (CG)",
               "start": "start of E", "end": "end of E", "path": "path of E", "hull": "hull (CG to E)", "marker": "E"}
SETPOINT_PATH_LABELS = {"reference": "depth reference z_d along the track", "head": "hull centre O",
                        "cg": "hull centre O", "start": "start", "end": "end", "path": "path of O",
                        "hull": "_hull", "marker": "O"}  # "_": no legend (CG and E are both O: no hull line)
#: Samples of each fine panel (transient and convergence), saved in transient.csv.
FINE_SAMPLES = 600


def symbol(name: str) -> str:
    """The display name of a signal (:mod:`auvtrack.signals`): Greek letters for the angles, else the name."""
    return describe(name).display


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


def is_setpoint(result: Result) -> bool:
    """True for a run of a setpoint controller (``controller.type = "depth-heading"``: its settings name setpoints)."""
    return bool(result.setpoints())


def path_labels(result: Result) -> dict[str, str]:
    """Labels of the paths of ``result`` in the 3D pictures (:data:`PATH_LABELS` keys)."""
    return SETPOINT_PATH_LABELS if is_setpoint(result) else PATH_LABELS


def transient_end(result: Result) -> float:
    """End of the transient panels: 8 time constants of the slowest gain, or the run if shorter, s."""
    gains = result.settings.get("gain") or [1.0]
    return float(min(result.t[-1], 8.0 / min(gains))) if result.t.size > 1 else 1.0


def convergence_end(result: Result) -> float:
    """End of the log-scale convergence panel: 30 time constants, or the run if shorter, s."""
    gains = result.settings.get("gain") or []
    return float(min(result.t[-1], 30.0 / min(gains))) if gains else float(result.t[-1])


def steady_start(result: Result) -> float:
    """Start of the steady motion that sets default y ranges: the transient's end, at most half the run, s."""
    return min(transient_end(result), 0.5 * float(result.t[-1]))


def picture_times(result: Result) -> NDArray:
    """Times of the fine samples the pictures draw (transient and convergence panels), s, shape (m,)."""
    return np.unique(np.concatenate([np.linspace(0.0, transient_end(result), FINE_SAMPLES),
                                     np.linspace(0.0, convergence_end(result), FINE_SAMPLES)]))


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


def _clip(panel: Panel, t0: float, unit: str, fine: list[tuple[NDArray, NDArray]]) -> Panel:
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
        off = (yy > rng[1]) | (yy < rng[0])
        if off.any():
            i = int(np.argmax(np.where(off, np.abs(yy), -np.inf)))
            panel.peaks.append(Peak(s.label, float(tt[i]), float(yy[i]), unit, s.color))
    return panel


# ----------------------------------------------------------------- errors
def _groups(result: Result) -> list[tuple[str, list[str], str]]:
    pos = [n for n in result.controlled if n in POSITIONS]
    ang = [n for n in result.controlled if n in ANGLES]
    return [(label, names, unit) for label, names, unit in (("position", pos, "m"), ("angle", ang, "rad")) if names]


def _transient(result: Result) -> list[Panel]:
    t_tr = transient_end(result)
    fine = result.at(np.linspace(0.0, t_tr, FINE_SAMPLES))
    panels = []
    for label, names, unit in _groups(result):
        errs = np.column_stack([fine[f"err_{n}"] for n in names])
        series = [Series(symbol(n), fine["t"], e, COLORS[n]) for n, e in zip(names, errs.T)]
        series.append(Series("norm", fine["t"], np.linalg.norm(errs, axis=1), "black", 1.6))
        panels.append(Panel(f"transient-{label}", f"{label} error of E, η_d − η_E (first {t_tr:.3g} s)",
                            f"{label} error ({unit})", series))
    return panels


#: Values below this are drawn at it on the log scale (an exact zero has no logarithm).
LOG_FLOOR = 1e-16


def _norms(result: Result, samples: dict) -> list[Series]:
    out = []
    for label, names, unit in _groups(result):
        norm = np.linalg.norm(np.column_stack([samples[f"err_{n}"] for n in names]), axis=1)
        out.append(Series(f"|{label} error| ({unit})", samples["t"], np.maximum(norm, LOG_FLOOR),
                          "black" if label == "position" else COLORS["phi"], 1.5))
    return out


def _floor_levels(result: Result, series: list[Series]) -> list[Level]:
    """The level each norm settles at, explained: the integrator's tolerance, or a steady error."""
    sim = result.settings.get("simulation", {})
    rtol, atol = sim.get("rtol"), sim.get("atol")
    levels = []
    for s in series:
        tail = s.t >= 0.5 * s.t[-1]
        if s.t[-1] <= 0 or not tail.any():
            continue
        floor = float(np.median(s.y[tail]))
        if rtol is not None and atol is not None and floor <= 10 * max(rtol, atol):
            text = (f"floor ≈ {floor:.0e}: the integrator's tolerance\n(rtol {rtol:g}, atol {atol:g}), "
                    "not a control error")
        elif s.y[tail].max() <= 1.5 * s.y[tail].min():
            text = f"settles at ≈ {floor:.2g}: a steady error"
        else:
            continue
        levels.append(Level(floor, f"{s.label.split(' (')[0]}: {text}"))
    return levels


def _convergence(result: Result) -> list[Panel]:
    if not _groups(result):
        return []
    t_conv = convergence_end(result)
    series = _norms(result, result.at(np.linspace(0.0, t_conv, FINE_SAMPLES)))
    gains = result.settings.get("gain") or []
    # e0 exp(-lambda t) is the kinematic law's closed form; with dynamics (a velocity loop, actuator lags)
    # the error of E follows no such curve, and drawing it squashed the real one (a REMUS turn's 1-2 cm).
    if gains and len(set(gains)) == 1 and "u_cmd" not in result.data:
        norm0 = max(float(s.y[0]) for s in series)
        if norm0 > LOG_FLOOR:
            tt = series[0].t
            series.append(Series(f"e0 exp(−{gains[0]:g} t)", tt, np.maximum(norm0 * np.exp(-gains[0] * tt),
                                                                            LOG_FLOOR), "#d62728", 1.0, True))
    whole = _norms(result, result.data)
    ylabel = f"error norm ({' or '.join(unit for _, _, unit in _groups(result))})"
    return [Panel("convergence", f"convergence, log scale (first {t_conv:.3g} s)", ylabel,
                  series, log=True, half=True),
            Panel("whole-run", "whole run, log scale", ylabel, whole, log=True,
                  levels=_floor_levels(result, whole), half=True)]


# ------------------------------------------------------------- velocities
def _actuated(result: Result) -> list[str]:
    names = result.settings.get("actuated")
    if names:
        return list(names)
    return [n for n in LINEAR + ANGULAR if np.any(result[n] != 0)]


def _commands(result: Result) -> list[Panel]:
    actuated = _actuated(result)
    panels = []
    t0 = steady_start(result)
    fine = result.at(np.linspace(0.0, transient_end(result), FINE_SAMPLES))
    # A kinematic run's velocities are V_adr itself; a dynamic run keeps V_adr in the ``*_cmd`` columns
    # (its ``u ... r`` are what the vehicle achieved: velocity_tracking.png compares the two).
    column = "{}_cmd" if "u_cmd" in result.data else "{}"
    for kind, names, unit in (("linear", LINEAR, "m/s"), ("angular", ANGULAR, "rad/s")):
        group = [n for n in names if n in actuated]
        if not group:
            continue
        series = [Series(n, result.t, result[column.format(n)], COLORS[n]) for n in group]
        panel = Panel(f"velocity-{kind}", f"commanded {kind} velocities relative to the water, V_adr (eq. 38)",
                      f"V_adr ({unit})", series)
        panels.append(_clip(panel, t0, unit, [(fine["t"], fine[column.format(n)]) for n in group]))
    return panels


def _free(result: Result) -> list[Panel]:
    panels = []
    free_pos = [n for n in POSITIONS if n not in result.controlled]
    free_ang = [n for n in ANGLES if n not in result.controlled]
    if free_pos:
        series = [Series(f"{n} of E", result.t, result[f"{n}e"], COLORS[n], 1.4) for n in free_pos]
        panels.append(Panel("free-position", "uncontrolled positions of E, free to drift: "
                            + ", ".join(free_pos), "position (m)", series))
    if free_ang:
        series = [Series(symbol(n), result.t, np.degrees(np.unwrap(result[n])), COLORS[n], 1.4) for n in free_ang]
        panels.append(Panel("free-angle", "uncontrolled angles, free to drift (continuous, not wrapped): "
                            + ", ".join(map(symbol, free_ang)), "angle (deg)", series))
    return panels


PanelBuilder = Callable[[Result], list[Panel]]
#: Builders of the error figure's panels, in order.
ERROR_PANELS: list[PanelBuilder] = [_transient, _convergence]
#: Builders of the velocity figure's panels, in order (later: thrusts, saturation).
VELOCITY_PANELS: list[PanelBuilder] = [_commands, _free]


def error_panels(result: Result) -> list[Panel]:
    """Panels of the tracking error of E: transients (fine samples), convergence and whole run (log)."""
    return [p for build in ERROR_PANELS for p in build(result)]


def velocity_panels(result: Result) -> list[Panel]:
    """Panels of the commanded velocities (ranges set by the steady motion) and of the free outputs."""
    return [p for build in VELOCITY_PANELS for p in build(result)]


def waypoints(result: Result) -> NDArray:
    """The waypoints of E of a ``path = "waypoints"`` reference, inertial, m, shape (k, 3) (k = 0 otherwise)."""
    ref = result.settings.get("document", {}).get("reference", {})
    if isinstance(ref, dict) and ref.get("path") == "waypoints":
        try:
            return np.asarray(ref.get("points"), dtype=float).reshape(-1, 3)
        except (TypeError, ValueError):
            pass
    return np.zeros((0, 3))
