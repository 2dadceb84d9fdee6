"""What the time-series pictures show, independent of how they are drawn: the panel builders.

A :class:`~auvtrack.views.panel_types.Panel` is one set of axes (its series,
labels, default y range, the peaks that range leaves off). Matplotlib
(:mod:`auvtrack.views.plotting`) and Plotly (:mod:`auvtrack.views.report`) draw
the same panels, so that the PNGs and the report agree on signals, units,
names and ranges.

Conventions of every picture: angles phi, theta, psi are written φ, θ, ψ and
drawn in degrees, continuous (unwrapped); angle errors in rad, velocities in
m/s and rad/s, time in s. Panels of one figure are built by a list of panel
builders (:data:`ERROR_PANELS`, :data:`VELOCITY_PANELS`): a builder takes a
Result and returns its panels (none when its signals are absent), so that a
new optional signal is one more builder. The error panels are chosen for what
the run's error is (:mod:`auvtrack.views.error_panels`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from auvtrack.results.result import Result
from auvtrack.signals import ANGLES, ANGULAR, LINEAR, POSITIONS
from auvtrack.views import error_panels as _errors
from auvtrack.views.panel_types import (
    COLORS,
    PATH_COLORS,
    Level,
    Panel,
    Peak,
    Series,
    clip_to_steady,
    steady_range,
    symbol,
)
from auvtrack.views.run_kind import FINE_SAMPLES, picture_times, steady_start, transient_end

__all__ = ["Series", "Peak", "Panel", "Level", "COLORS", "PATH_COLORS", "is_setpoint", "path_labels", "PATH_LABELS",
           "error_panels", "velocity_panels", "picture_times", "transient_end", "steady_start", "steady_range",
           "waypoints", "symbol", "ERROR_PANELS", "VELOCITY_PANELS", "FINE_SAMPLES"]

#: Labels of the 3D paths (PNG, video, report): the kinematic cascade's, and a setpoint run's, whose
#: controlled point is O and whose reference is the track at the depth reference z_d.
PATH_LABELS = {"reference": "reference of E", "head": "head E", "cg": "centre of gravity (CG)",
               "start": "start of E", "end": "end of E", "path": "path of E", "hull": "hull (CG to E)", "marker": "E"}
SETPOINT_PATH_LABELS = {"reference": "depth reference z_d along the track", "head": "hull centre O",
                        "cg": "hull centre O", "start": "start", "end": "end", "path": "path of O",
                        "hull": "_hull", "marker": "O"}  # "_": no legend (CG and E are both O: no hull line)


def is_setpoint(result: Result) -> bool:
    """True for a run of a setpoint controller (``controller.type = "depth-heading"``: its settings name setpoints)."""
    return bool(result.setpoints())


def path_labels(result: Result) -> dict[str, str]:
    """Labels of the paths of ``result`` in the 3D pictures (:data:`PATH_LABELS` keys)."""
    return SETPOINT_PATH_LABELS if is_setpoint(result) else PATH_LABELS


# ------------------------------------------------------------- velocities
def _actuated(result: Result) -> list[str]:
    names = result.settings.get("actuated")
    if names:
        return list(names)
    if "u_cmd" in result.data:  # a dynamic run (read back without its settings): V_adr is NaN where nothing acts
        return [n for n in LINEAR + ANGULAR if np.any(np.isfinite(result[f"{n}_cmd"]))]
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
        present = [n for n in names if n in actuated]
        if not present:
            continue
        steady = result.t >= t0 if result.t.size and (result.t >= t0).any() else np.ones(result.t.size, bool)
        # a command 40 times smaller than its neighbour would be drawn flat on the zero line: a panel of its own
        groups = _scale_groups({n: result[column.format(n)][steady] for n in present})
        for group in groups:
            series = [Series(n, result.t, result[column.format(n)], COLORS[n]) for n in group]
            key = f"velocity-{kind}" if len(groups) == 1 else f"velocity-{kind}-{'-'.join(group)}"
            panel = Panel(key, f"commanded {kind} velocit{'ies' if len(group) > 1 else 'y'} relative to the water, "
                          f"V_adr (eq. 38){'' if len(groups) == 1 else ': ' + ', '.join(group)}", f"V_adr ({unit})",
                          series)
            panels.append(clip_to_steady(panel, t0, unit, [(fine["t"], fine[column.format(n)]) for n in group]))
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
        angles = {n: np.degrees(np.unwrap(result[n])) for n in free_ang}
        for group in _scale_groups(angles):
            series = [Series(symbol(n), result.t, angles[n], COLORS[n], 1.4) for n in group]
            key = "free-angle" if len(group) == len(free_ang) else f"free-angle-{'-'.join(group)}"
            what = "uncontrolled angle" + "s" * (len(group) > 1)
            how = "set by the dynamics" if "u_cmd" in result.data else "free to drift"
            if all(np.ptp(angles[n]) < 1e-6 for n in group):  # nothing turns them (a 4-DOF ROV's roll, pitch)
                how = "constant: nothing turns them"
            panels.append(Panel(key, f"{what}, {how} (continuous, not wrapped): "
                                + ", ".join(map(symbol, group)), "angle (deg)", series))
    return panels


#: Curves whose ranges differ by more than this share no panel: the larger would squash the smaller flat.
SCALE_RATIO = 5.0
#: A range below this fraction of the largest value drawn is flat (see :func:`_scale_groups`).
FLAT = 1e-4


def _scale_groups(curves: dict[str, NDArray]) -> list[list[str]]:
    """Names grouped so that the curves of a group vary over ranges within :data:`SCALE_RATIO` of each other.

    A curve that hardly varies (a range below :data:`FLAT` of the largest value drawn: a constant, integrator
    noise) is flat at any of these scales and stays with the first group; so the panels never magnify noise.
    """
    finite = {n: y[np.isfinite(y)] for n, y in curves.items()}  # NaN: no value there (no NumPy warning)
    spans = {n: float(np.ptp(y)) if y.size else 0.0 for n, y in finite.items()}
    level = max((float(np.abs(y).max()) for y in finite.values() if y.size), default=0.0)
    varying = [n for n in curves if spans[n] > FLAT * level]
    groups: list[list[str]] = []
    for name in sorted(varying, key=lambda n: -spans[n]):
        if groups and spans[name] * SCALE_RATIO >= spans[groups[-1][0]]:
            groups[-1].append(name)
        else:
            groups.append([name])
    if not groups:
        return [list(curves)]
    groups[0] += [n for n in curves if n not in varying]
    order = list(curves)
    return sorted(([n for n in order if n in g] for g in groups), key=lambda g: order.index(g[0]))


PanelBuilder = Callable[[Result], list[Panel]]
#: Builders of the error figure's panels, in order.
ERROR_PANELS: list[PanelBuilder] = [_errors.error_panels]
#: Builders of the velocity figure's panels, in order (later: thrusts, saturation).
VELOCITY_PANELS: list[PanelBuilder] = [_commands, _free]


def error_panels(result: Result) -> list[Panel]:
    """Panels of the tracking error of E: transients (fine samples), convergence and whole run (log)."""
    return [p for build in ERROR_PANELS for p in build(result)]


def velocity_panels(result: Result) -> list[Panel]:
    """Panels of the commanded velocities (ranges set by the steady motion) and of the free outputs."""
    return [p for build in VELOCITY_PANELS for p in build(result)]


def waypoints(result: Result) -> NDArray:
    """The waypoints of a run, inertial, m, shape (k, 3) (k = 0 without): E's of a ``path = "waypoints"``
    reference, or those a path-following run's guidance flies O through (``[guidance] waypoints``)."""
    ref = result.settings.get("document", {}).get("reference", {})
    controller = result.settings.get("controller", {})
    if isinstance(ref, dict) and ref.get("path") == "waypoints":
        points = ref.get("points")
    elif isinstance(controller, dict) and controller.get("type") == "path-following":
        points = controller.get("waypoints")
    else:
        return np.zeros((0, 3))
    try:
        return np.asarray(points, dtype=float).reshape(-1, 3)
    except (TypeError, ValueError):
        return np.zeros((0, 3))
