"""Figures of a dynamic run: thrusters or fins and propeller against their limits, velocities commanded vs achieved.

Like :mod:`auvtrack.views.plotting`, every function takes a
:class:`~auvtrack.results.result.Result` and returns a :class:`matplotlib.figure.Figure`;
:data:`FIGURES` lists the files ``auvtrack run`` writes for a dynamic run.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from auvtrack.results.result import Result
from auvtrack.views.panel_types import literal

__all__ = ["thrusters_figure", "velocity_tracking_figure", "actuators_figure", "FIGURES", "is_dynamic", "figures_of"]

_NAMES = ("u", "v", "w", "p", "q", "r")


def is_dynamic(result: Result) -> bool:
    """True for a run with thrusters or commanded velocities (a dynamic scenario)."""
    return "u_cmd" in result.data


#: The fin and propeller columns: (actual, commanded, label, unit shown, factor from the column's unit).
_ACTUATORS = (("delta_r", "delta_r_cmd", "rudder", "deg", 180.0 / np.pi),
              ("delta_s", "delta_s_cmd", "stern planes", "deg", 180.0 / np.pi),
              ("n_rpm", "n_rpm_cmd", "propeller", "rpm", 1.0))


def _stack(rows: int, height: float) -> tuple[Figure, list]:
    """A figure of ``rows`` stacked axes sharing t, each ``height`` inches tall."""
    fig = Figure(figsize=(9, height * max(rows, 1) + 1.0), dpi=100)
    return fig, list(fig.subplots(max(rows, 1), 1, sharex=True, squeeze=False)[:, 0])


def _shade(ax, t, mask) -> None:
    """Shade the times where ``mask`` holds (saturation, an actuator at its limit)."""
    if mask is not None and np.any(mask):
        ax.fill_between(t, 0, 1, where=mask, color="tab:red", alpha=0.15, transform=ax.get_xaxis_transform())


def _finish(fig: Figure, axes: list, subtitle: str, title: str) -> Figure:
    axes[0].set_title(subtitle, fontsize=10, loc="left")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=12)
    fig.tight_layout()
    return fig


def actuators_figure(result: Result) -> Figure:
    """Rudder, stern planes and propeller: commanded (dashed) and actual (solid) against the limits; saturated shaded.

    Reads only the columns ``delta_r, delta_s, n_rpm`` and their ``*_cmd``
    (rad, rad, rpm), so any run of a fin vehicle draws it (the cascade's or an
    autopilot's). A sample is shaded where that actuator is commanded to its
    limit.
    """
    t = result.t
    limits = result.actuator_limits()
    rows = [a for a in _ACTUATORS if a[0] in result.data]
    fig, axes = _stack(len(rows), 1.7)
    shaded = False
    for ax, (name, cmd, label, unit, k) in zip(axes, rows):
        command = result[cmd] if cmd in result.data else None
        saturated = result.saturated(name)
        at = result.at_limit(name)
        said = "commanded"
        if at.mean() > 0.5 and not saturated.any():  # e.g. the autopilot's propeller: asked for its maximum
            said = "commanded (at its limit, as asked: not saturated)"
        _pair(ax, t, k * result[name], None if command is None else k * command, "actual (lagged)", said, unit)
        for value in (-limits[name], limits[name]):
            ax.axhline(k * value, color="tab:red", ls="--", lw=0.9, zorder=1)  # under a command at the limit
        _shade(ax, t, saturated)
        shaded = shaded or bool(np.any(saturated))
        ax.set_ylabel(f"{label} ({unit})")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    said = ("shaded: saturated (asked for more than a limit)" if shaded
            else "never saturated")
    return _finish(fig, axes, f"actual (wide, pale), command dashed on top; red dashed: limits; {said}",
                   f"{literal(result.scenario)}: fins and propeller")


def _no_magnified_noise(ax, *curves, floor: float = 0.0) -> None:
    """A curve that is constant but for noise keeps a range around its value (5 %), not one that magnifies it;
    one that stays within ``floor`` of zero (the integrator's noise about a zero command, on the scale of the
    figure's other panels) is drawn on +-floor, flat at zero."""
    values = np.concatenate([np.asarray(c, dtype=float).ravel() for c in curves if c is not None])
    values = values[np.isfinite(values)]
    if not values.size:
        return
    size = float(np.abs(values).max())
    if size < floor:
        ax.set_ylim(-floor, floor)
    elif np.ptp(values) < 1e-4 * size:
        centre, half = float(values.mean()), 0.05 * size
        ax.set_ylim(centre - half, centre + half)
    ax.ticklabel_format(axis="y", useOffset=False)


def _pair(ax, t, actual, command, actual_label: str, command_label: str, unit: str, floor: float = 0.0) -> None:
    """An actual signal wide and pale, its command dashed and dark on top: both visible where they coincide.

    The legend gives their largest difference, so that a gap too small to see is still said; ``floor``: as
    :func:`_no_magnified_noise`.
    """
    if command is not None and np.isfinite(command).any():
        gap = float(np.nanmax(np.abs(actual - command)))
        ax.plot(t, actual, color="#7fb3e0", lw=3.2, label=f"{actual_label} (largest |actual − commanded| "
                f"{gap:.2g} {unit})")
        ax.plot(t, command, ls="--", color="black", lw=1.0, dashes=(4, 2), label=command_label)
    else:
        ax.plot(t, actual, color="tab:blue", lw=1.3, label=actual_label)
    _no_magnified_noise(ax, actual, command, floor=floor)


def thrusters_figure(result: Result) -> Figure:
    """Force of each thruster (N) against time, with its limits as dashed lines; saturation shaded."""
    t = result.t
    names = sorted((n for n in result.data if n.startswith("thrust_")), key=lambda n: int(n.split("_")[1]))
    limits = result.settings.get("dynamics", {}).get("thrust_limits", [])
    fig, axes = _stack(len(names), 1.5)
    saturated = result.data.get("saturated")
    for i, (ax, name) in enumerate(zip(axes, names)):
        ax.plot(t, result[name], lw=1.2, color="tab:blue")
        if i < len(limits):
            for value in limits[i]:
                if np.isfinite(value):
                    ax.axhline(value, color="tab:red", ls="--", lw=0.9)
        _shade(ax, t, None if saturated is None else saturated > 0)
        ax.set_ylabel(f"thruster {name[7:]} (N)")
        ax.grid(alpha=0.3)
    shaded = saturated is not None and bool(np.any(saturated > 0))
    said = "shaded: allocation saturated" if shaded else "the allocation never saturated"
    return _finish(fig, axes, f"thrust of each thruster; dashed: its limits; {said}",
                   f"{literal(result.scenario)}: thrusters")


def velocity_tracking_figure(result: Result) -> Figure:
    """Actuated velocities relative to the water: commanded V_adr (dashed) against achieved (solid)."""
    t = result.t
    act = [n for n in _NAMES if np.isfinite(result[f"{n}_cmd"]).any()]
    fig, axes = _stack(len(act), 1.6)
    scale: dict[str, float] = {}  # per unit, the largest command: a thousandth of it is zero but for noise
    for n in act:
        unit = "m/s" if n in "uvw" else "rad/s"
        scale[unit] = max(scale.get(unit, 0.0), float(np.nanmax(np.abs(result[f"{n}_cmd"]))))
    for ax, n in zip(axes, act):
        unit = "m/s" if n in "uvw" else "rad/s"
        _pair(ax, t, result[n], result[f"{n}_cmd"], f"{n} achieved", f"{n} commanded (V_adr)", unit,
              floor=1e-3 * scale[unit])
        ax.set_ylabel(f"{n} ({unit})")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    return _finish(fig, axes, "velocity loop, relative to the water: achieved (wide, pale) under the command V_adr "
                   "(dashed)",
                   f"{literal(result.scenario)}: velocities commanded and achieved")


#: File name -> figure function, for dynamic runs (each drawn when the run has its columns: :func:`figures_of`).
FIGURES = {"thrusters.png": thrusters_figure, "velocity_tracking.png": velocity_tracking_figure,
           "actuators.png": actuators_figure}


def figures_of(result: Result) -> dict:
    """The entries of :data:`FIGURES` that ``result`` has the columns for.

    thrusters.png for a run with thrusters (``thrust_1``...; an ideal vehicle,
    which has none, gets no thrusters.png); velocity_tracking.png
    for a run with commanded velocities (``u_cmd``); actuators.png for a run
    with fins (``delta_r``).
    """
    fins = "delta_r" in result.data
    wanted = {"thrusters.png": any(n.startswith("thrust_") for n in result.data),
              "velocity_tracking.png": is_dynamic(result), "actuators.png": fins}
    return {name: make for name, make in FIGURES.items() if wanted[name]}
