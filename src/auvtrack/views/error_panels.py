"""The panels of ``errors.png`` (and the report's error figure), chosen for what the run's error is.

:func:`~auvtrack.views.run_kind.error_story` says what the error of E is
made of; the panels follow from it:

- an initial error that converges: the transient (linear, over 8 times the
  cascade's time constants), the convergence on a log scale until the error
  reaches its floor (with e0 exp(-lambda t) for the kinematic law, whose closed
  form it is) and the whole run on a log scale, its floor explained;
- E started on its reference, the error within the integrator's tolerance:
  the error over the whole run (linear, in a unit that fits it) and on a log
  scale against the tolerance level; no "convergence", since nothing converges;
- a steady error that does not decay (periodic or varying along the path):
  the error over the whole run, and its size with the part across the path
  (cross-track) when the run follows a path.

In every panel the norm of several components is drawn first, wide and pale,
so a component equal to it stays visible on top; a group of one component has
no norm (it would be the same curve).
"""

from __future__ import annotations

import numpy as np

from auvtrack.results.result import Result
from auvtrack.views.panel_types import COLORS, Level, Panel, Series, symbol
from auvtrack.views.run_kind import (
    FINE_SAMPLES,
    TOLERANCE_FACTOR,
    ErrorStory,
    error_groups,
    error_story,
    tolerance_level,
)

__all__ = ["error_panels", "LOG_FLOOR", "NORM_COLOR", "scaled_unit"]

#: Values below this are drawn at it on the log scale (an exact zero has no logarithm).
LOG_FLOOR = 1e-16
#: The norm of several components: wide and pale, drawn under them.
NORM_COLOR = "#c4c4c4"


def scaled_unit(unit: str, size: float) -> tuple[str, float]:
    """A unit that fits values up to ``size`` (m to mm or µm, rad to mrad or µrad) and its factor."""
    if 0 < size < 1e-3:
        return f"µ{unit}", 1e6
    if 0 < size < 1.0:
        return f"m{unit}", 1e3
    return unit, 1.0


def _components(label: str, names: list[str], samples: dict, factor: float = 1.0) -> list[Series]:
    errs = np.column_stack([samples[f"err_{n}"] for n in names]) * factor
    series = [Series(symbol(n), samples["t"], e, COLORS[n]) for n, e in zip(names, errs.T)]
    if len(names) > 1:
        series.insert(0, Series("norm", samples["t"], np.linalg.norm(errs, axis=1), NORM_COLOR, 4.0))
    return series


def _norm_series(label: str, names: list[str], unit: str, samples: dict) -> Series:
    if label == "angle" and "err_rot" in samples:  # a quaternion run: the attitude error is one rotation angle
        return Series(f"|angle error|: rotation angle of q_e ({unit})", samples["t"],
                      np.maximum(samples["err_rot"], LOG_FLOOR), COLORS["phi"], 1.5)
    norm = np.linalg.norm(np.column_stack([samples[f"err_{n}"] for n in names]), axis=1)
    return Series(f"|{label} error| ({unit})", samples["t"], np.maximum(norm, LOG_FLOOR),
                  "black" if label == "position" else COLORS["phi"], 1.5)


def _floor_levels(result: Result, story: ErrorStory, series: list[Series]) -> list[Level]:
    """The level each norm settles at, explained: the integrator's tolerance, or a steady error."""
    levels = []
    for s in series:
        tail = s.t >= s.t[0] + 0.5 * (s.t[-1] - s.t[0])
        if s.t[-1] <= s.t[0] or not tail.any():
            continue
        floor = float(np.median(s.y[tail]))
        label = s.label.split(" (")[0]
        tol = tolerance_level(result, "position" if label.startswith("|position") else "angle")
        if floor <= TOLERANCE_FACTOR * tol:
            text = (f"{label} ≈ {floor:.0e}: the order of the integrator's tolerance ({_tolerances(result)}: "
                    f"≈ {tol:.0e}), not a control error")
        elif s.y[tail].max() <= 1.5 * s.y[tail].min():
            text = f"{label} settles at ≈ {floor:.2g}: a steady error"
        else:
            continue
        levels.append(Level(floor, text))
    return levels


def _tolerances(result: Result) -> str:
    sim = result.settings.get("simulation", {}) if isinstance(result.settings, dict) else {}
    return f"rtol {sim.get('rtol', '?'):g}, atol {sim.get('atol', '?'):g}" if isinstance(sim.get("rtol"), float) \
        and isinstance(sim.get("atol"), float) else "rtol, atol"


def _converging(result: Result, story: ErrorStory) -> list[Panel]:
    groups = error_groups(result)
    fine = result.at(np.linspace(0.0, story.transient_end, FINE_SAMPLES))
    first = f"first {story.transient_end:.3g} s"
    panels = [Panel(f"transient-{label}", f"{label} error of E, η_d − η_E, converging ({first})",
                    f"{label} error ({unit})", _components(label, names, fine)) for label, names, unit in groups]
    conv = result.at(np.linspace(0.0, story.convergence_end, FINE_SAMPLES))
    series = [_norm_series(label, names, unit, conv) for label, names, unit in groups]
    gains = result.settings.get("gain") or []
    # e0 exp(-lambda t) is the kinematic law's closed form; with dynamics (a velocity loop, actuator lags)
    # the error of E follows no such curve, and drawing it squashed the real one (a REMUS turn's 1-2 cm).
    if gains and len(set(gains)) == 1 and "u_cmd" not in result.data:
        norm0 = max(float(s.y[0]) for s in series)
        if norm0 > LOG_FLOOR:
            tt = series[0].t
            series.append(Series(f"e0 exp(−{gains[0]:g} t)", tt, np.maximum(norm0 * np.exp(-gains[0] * tt),
                                                                            LOG_FLOOR), "#d62728", 1.0, True))
    whole = [_norm_series(label, names, unit, result.data) for label, names, unit in groups]
    ylabel = f"error norm ({' or '.join(unit for _, _, unit in groups)})"
    title = f"convergence, log scale (until the floor: first {story.convergence_end:.3g} s)"
    levels = _floor_levels(result, story, whole)
    return panels + [Panel("convergence", title, ylabel, series, log=True, half=not levels),
                     Panel("whole-run", "whole run, log scale", ylabel, whole, log=True, levels=levels,
                           half=not levels)]


def _following(result: Result, story: ErrorStory) -> list[Panel]:
    groups = error_groups(result)
    panels = []
    what = "started on its reference" if story.kind == "tolerance" else "a steady error"
    for label, names, unit in groups:
        size = float(np.abs(np.column_stack([result[f"err_{n}"] for n in names])).max())
        shown, factor = scaled_unit(unit, size)
        panels.append(Panel(f"whole-{label}", f"{label} error of E, η_d − η_E, over the whole run ({what})",
                            f"{label} error ({shown})", _components(label, names, result.data, factor)))
    if story.kind == "tolerance":
        whole = [_norm_series(label, names, unit, result.data) for label, names, unit in groups]
        where = "below it" if story.late_max <= story.tolerance else f"within {TOLERANCE_FACTOR:g} times it"
        levels = [Level(story.tolerance, f"the integrator's tolerance here, atol + rtol·|η| ({_tolerances(result)}) "
                        f"≈ {story.tolerance:.0e} {story.unit}: the error is {where}")]
        panels.append(Panel("whole-run", "the error norm against the integrator's tolerance, log scale",
                            f"error norm ({' or '.join(unit for _, _, unit in groups)})", whole, log=True,
                            levels=levels))
        return panels
    cross = result.cross_track()
    if cross is not None:
        names = [n for n in result.controlled if n in "xyz"]
        norm = np.linalg.norm(np.column_stack([result[f"err_{n}"] for n in names]), axis=1)
        shown, factor = scaled_unit("m", float(norm.max()))
        period = f", period ≈ {story.period:.3g} s" if story.period else ""
        panels.append(Panel("cross-track", f"size of the position error of E, and its part across the path{period}",
                            f"error ({shown})",
                            [Series("|position error|", result.t, norm * factor, "black", 1.5),
                             Series("cross-track (across the path)", result.t, cross * factor, "#d62728", 1.3)]))
    return panels


def error_panels(result: Result) -> list[Panel]:
    """Panels of the tracking error of E, chosen for what the error is (module notes); none without a controlled
    output."""
    story = error_story(result)
    if story is None:
        return []
    return _converging(result, story) if story.kind == "converging" else _following(result, story)
