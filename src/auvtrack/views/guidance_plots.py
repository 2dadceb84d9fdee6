"""The pictures of the guided runs: ``path_following.png`` and ``manoeuvre.png``.

- path following: the path seen from above (north up, east right) and from
  the side (depth against east), the waypoints with their circles of
  acceptance (the switch radius); the track errors against time with each leg
  switch marked; the crab-angle estimates against the actual crab angles;
- manoeuvre: a turning circle's track in the execute frame (along and across
  the approach course) with the advance and transfer at 90 deg, the tactical
  diameter at 180 deg and the fitted steady circle, the steady speed, yaw rate
  and drift angle; a zigzag's heading change and rudder against time with the
  overshoots, the initial turning time, the time to check yaw and the period (its first cycles), and the
  heading change over the whole run.

Every function takes a :class:`~auvtrack.results.result.Result` (a run or a saved one) and returns a
Matplotlib figure; :func:`auvtrack.views.plotting.figures_for` picks them.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from auvtrack.guidance.manoeuvres import fit_circle
from auvtrack.results.result import Result
from auvtrack.views.panel_types import literal

__all__ = ["path_following_figure", "manoeuvre_figure", "guided_kind"]


def guided_kind(result: Result) -> str:
    """``"path-following"``, ``"manoeuvre"`` or ``""``: what ``settings.controller.type`` says the run is."""
    ctl = result.settings.get("controller") if isinstance(result.settings, dict) else None
    kind = ctl.get("type") if isinstance(ctl, dict) else None
    return kind if kind in ("path-following", "manoeuvre") else ""


def _switches(result: Result) -> list[tuple[float, int]]:
    leg = result["leg"]
    idx = np.nonzero(np.diff(leg) != 0)[0] + 1
    return [(float(result.t[i]), int(leg[i])) for i in idx]


def path_following_figure(result: Result) -> Figure:
    """Path from above and from the side, track errors with the legs marked, crab angles (module docstring).

    Empty (never written: :func:`auvtrack.views.plotting.has_data`) for a run that ended at its first sample."""
    if len(result.t) < 2:
        return Figure()
    ctl = result.settings["controller"]
    pts = np.asarray(ctl["waypoints"], dtype=float).reshape(-1, 3)
    radius = float(ctl["switch_radius_m"])
    fig = Figure(figsize=(11, 9), dpi=100)
    grid = fig.add_gridspec(3, 2, height_ratios=[1.3, 1.0, 1.0])
    top, side = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    for ax, (h, v) in ((top, ("y", "x")), (side, ("y", "z"))):
        ih, iv = "xyz".index(h), "xyz".index(v)
        ax.plot(pts[:, ih], pts[:, iv], "--", color="tab:red", lw=1.1, label="legs (waypoints joined)")
        ax.plot(result[h], result[v], color="tab:blue", lw=1.6, label="O, the hull centre")
        ax.plot(pts[:, ih], pts[:, iv], "D", mfc="none", mec="black", ms=6, label="waypoints")
        ax.set_xlabel("y east (m)")
        ax.grid(alpha=0.3)
    for k, p in enumerate(pts):
        top.add_patch(Circle((p[1], p[0]), radius, fill=False, color="0.3", lw=0.9))
        top.annotate(str(k), (p[1], p[0]), textcoords="offset points", xytext=(6, 4), fontsize=8)
    top.set_aspect("equal", adjustable="datalim")
    top.set_ylabel("x north (m)")
    top.set_title(f"from above: acceptance circles of {radius:g} m (drawn to scale)", fontsize=10, loc="left")
    side.invert_yaxis()
    side.set_ylabel("z down (m)")
    side.set_title("from the side: depth against east", fontsize=10, loc="left")
    top.legend(fontsize=8, loc="best")
    err = fig.add_subplot(grid[1, :])
    err.plot(result.t, result["y_e"], color="tab:blue", lw=1.3, label="y_e cross-track")
    err.plot(result.t, result["z_e"], color="tab:orange", lw=1.3, label="z_e vertical-track")
    err.set_yscale("symlog", linthresh=0.1, linscale=0.5)
    err.set_yticks([v for v in (-100, -10, -1, -0.1, 0, 0.1, 1, 10, 100)
                    if abs(v) <= 2 * max(0.1, float(np.abs(result["y_e"]).max()), float(np.abs(result["z_e"]).max()))])
    for t, k in _switches(result):
        err.axvline(t, color="0.5", lw=0.8, ls=":")
        err.annotate(f"leg {k}", (t, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -10),
                     textcoords="offset points", fontsize=7.5, color="0.3")
    err.set_ylabel("track error (m, linear within ±0.1)")
    err.set_title("track errors of the active leg; dotted: waypoint switches", fontsize=10, loc="left")
    err.grid(alpha=0.3, which="both")
    err.legend(fontsize=8, loc="upper right")
    crab = fig.add_subplot(grid[2, :], sharex=err)
    three_d = ctl.get("law") == "alos3d"
    crab.plot(result.t, np.degrees(result["beta_c"]), color="tab:blue", lw=2.2, alpha=0.5, label="β_c actual")
    if ctl.get("law") in ("alos", "alos3d"):
        crab.plot(result.t, np.degrees(result["beta_hat"]), color="navy", lw=1.1, ls="--", label="β̂ ALOS estimate")
    crab.plot(result.t, np.degrees(result["alpha_c"]), color="tab:orange", lw=2.2, alpha=0.5, label="α_c actual")
    if three_d:
        crab.plot(result.t, np.degrees(result["alpha_hat"]), color="saddlebrown", lw=1.1, ls="--",
                  label="α̂ ALOS estimate")
    steady = result.t > 0.1 * result.t[-1]
    drawn = ["beta_c", "alpha_c"] + (["beta_hat"] if ctl.get("law") in ("alos", "alos3d") else []) \
        + (["alpha_hat"] if three_d else [])
    values = np.degrees(np.concatenate([result[name][steady] for name in drawn]))  # the estimates too
    values = values[np.isfinite(values)]
    if not values.size:  # a short run: nothing after its first 10 %
        values = np.zeros(1)
    lo, hi = float(values.min()), float(values.max())
    pad = max(1.0, 0.15 * (hi - lo))
    crab.set_ylim(lo - pad, hi + pad)
    crab.set_ylabel("angle (deg)")
    crab.set_xlabel("t (s)")
    crab.set_title("crab angles: course minus heading (β), pitch minus flight-path angle (α); y range over the last "
                   "90 %", fontsize=10, loc="left")
    crab.grid(alpha=0.3)
    crab.legend(fontsize=8, loc="upper right", ncol=4)
    fig.suptitle(f"{literal(result.scenario)}: path following, {ctl.get('law')} "
                 f"(look-ahead {ctl['look_ahead_h_m']:g} m)", fontsize=12)
    fig.tight_layout()
    return fig


def _execute_frame(result: Result, execute: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Positions along and across (towards the turn) the course at the execute time, m; the turn's sign."""
    t = result.t
    psi = np.unwrap(result["psi"])
    i = max(int(np.searchsorted(t, execute, side="right")) - 1, 0)
    x0, y0, psi0 = result["x"][i], result["y"][i], psi[i]
    ex, ey = result["x"] - x0, result["y"] - y0
    turn = 1.0 if psi[-1] >= psi0 else -1.0
    along = ex * math.cos(psi0) + ey * math.sin(psi0)
    across = turn * (-ex * math.sin(psi0) + ey * math.cos(psi0))
    return along, across, turn


def _turning_circle(fig: Figure, result: Result, m: dict) -> None:
    ax = fig.add_subplot(1, 2, 1)
    along, across, _ = _execute_frame(result, float(m["execute_s"]))
    ax.plot(across, along, color="tab:blue", lw=1.6, label="O, the hull centre")
    ax.plot([0], [0], "o", color="tab:green", label="execute")
    if m.get("advance_m") is not None:
        a, tr = m["advance_m"], m["transfer_m"]
        ax.annotate("", (0, a), (0, 0), arrowprops=dict(arrowstyle="<->", color="tab:red"))
        ax.text(-0.02 * abs(a), a / 2, f"advance {a:.1f} m", ha="right", fontsize=8.5, color="tab:red")
        ax.annotate("", (tr, a), (0, a), arrowprops=dict(arrowstyle="<->", color="tab:purple"))
        ax.text(tr / 2, a * 1.02, f"transfer {tr:.1f} m\n(at 90 deg)", ha="center", va="bottom", fontsize=8.5,
                color="tab:purple")
    if m.get("tactical_diameter_m") is not None:
        d = m["tactical_diameter_m"]
        ax.axvline(d, color="tab:orange", lw=0.9, ls="--", label=f"tactical diameter {d:.1f} m (at 180 deg)")
    if m.get("steady_from_s") is not None:
        steady = result.t >= m["steady_from_s"]
        xc, yc, r = fit_circle(across[steady], along[steady])
        ax.add_patch(Circle((xc, yc), r, fill=False, ls=":", color="black", lw=1.2, zorder=3))  # above the track
        ax.plot([], [], ":", color="black", label=f"steady circle, diameter {2 * r:.1f} m (fit)")
    if m.get("tactical_diameter_m") is not None:  # the turn, and the end of the approach into it
        d = abs(m["tactical_diameter_m"])
        ax.set_xlim(-0.6 * d, 1.6 * d)
        ax.set_ylim(-1.2 * d, 1.0 * d)
    ax.set_aspect("equal")
    ax.set_xlabel("across the approach course, towards the turn (m)")
    ax.set_ylabel("along the approach course (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    ax2 = fig.add_subplot(1, 2, 2)
    ax2.axis("off")
    rows = [("rudder", f"{m['rudder_deg']:g} deg at t = {m['execute_s']:g} s")]
    for key, label, unit in (("advance_m", "advance", "m"), ("transfer_m", "transfer", "m"),
                             ("tactical_diameter_m", "tactical diameter", "m"),
                             ("steady_turning_diameter_m", "steady turning diameter (fit)", "m"),
                             ("steady_turning_diameter_rate_m", "2 U / |r|", "m"),
                             ("steady_speed_m_s", "steady speed U", "m/s"),
                             ("steady_yaw_rate_deg_s", "steady yaw rate r", "deg/s"),
                             ("drift_angle_deg", "drift angle", "deg")):
        v = m.get(key)
        rows.append((label, "not reached" if v is None else f"{v:.4g} {unit}"))
    ax2.text(0.0, 0.95, "\n".join(f"{a}: {b}" for a, b in rows), va="top", fontsize=10, family="monospace",
             transform=ax2.transAxes)


def _zigzag(fig: Figure, result: Result, m: dict) -> None:
    execute, b = float(m["execute_s"]), float(m["heading_change_deg"])
    t = result.t
    psi = np.degrees(np.unwrap(result["psi"]))
    i = max(int(np.searchsorted(t, execute, side="right")) - 1, 0)
    ax = fig.add_subplot(2, 1, 1)
    ax.plot(t, psi - psi[i], color="tab:blue", lw=1.6, label="heading change ψ - ψ_0 (deg)")
    ax.plot(t, np.degrees(result["delta_r"]), color="tab:orange", lw=1.2, label="rudder δ_r (deg)")
    for level in (b, -b):
        ax.axhline(level, color="0.4", lw=0.8, ls=":")
    t1 = m.get("initial_turning_time_s")
    if t1 is not None:
        ax.axvline(execute + t1, color="tab:green", lw=0.8, ls="--",
                   label=f"initial turning time {t1:.1f} s")
        words = []
        if m.get("time_to_check_yaw_s") is not None:  # the first overshoot marked where the heading peaks
            tc = execute + t1 + m["time_to_check_yaw_s"]
            ax.plot([tc], [b + m["first_overshoot_deg"]], "v", color="tab:red", ms=6,
                    label=f"1st overshoot {m['first_overshoot_deg']:.2f} deg (time to check yaw "
                    f"{m['time_to_check_yaw_s']:.1f} s)")
        if m.get("second_overshoot_deg") is not None:
            words.append(f"2nd overshoot {m['second_overshoot_deg']:.2f} deg")
        if m.get("period_s") is not None:
            words.append(f"period {m['period_s']:.1f} s")
        if words:
            ax.text(0.99, 0.95, ", ".join(words), transform=ax.transAxes, ha="right", va="top", fontsize=9)
    period = m.get("period_s") or 30.0
    ax.set_xlim(execute - 0.5 * period, min(float(t[-1]), execute + 4.0 * period))  # the first cycles
    ax.set_xlabel("t (s)")
    ax.set_ylabel("deg")
    ax.grid(alpha=0.3)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.6 * (hi - lo))  # room above the curves for the legend
    ax.legend(fontsize=8, loc="upper left", ncol=2)
    ax.set_title(f"zigzag {m['rudder_deg']:g}/{b:g}: dotted ±{b:g} deg", fontsize=10, loc="left")
    ax2 = fig.add_subplot(2, 1, 2)
    after = t >= execute - 0.5 * period
    ax2.plot(t[after], psi[after] - psi[i], color="tab:blue", lw=1.2)
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("heading change (deg)")
    ax2.grid(alpha=0.3)
    ax2.set_title("heading change over the whole run after the execute", fontsize=10, loc="left")


def manoeuvre_figure(result: Result) -> Figure:
    """A turning circle or a zigzag, annotated with its ITTC measures (module docstring).

    Empty (never written) for a run that ended before its manoeuvre began (no execute time, no heading
    change), or at its first sample."""
    m = result.manoeuvre()
    needed = ("execute_s", "heading_change_deg") if m.get("kind") == "zigzag" else ("execute_s",)
    if len(result.t) < 2 or any(m.get(k) is None for k in needed):
        return Figure()
    fig = Figure(figsize=(11, 7), dpi=100)
    if m.get("kind") == "zigzag":
        _zigzag(fig, result, m)
    else:
        _turning_circle(fig, result, m)
    fig.suptitle(f"{literal(result.scenario)}: {m.get('kind', 'manoeuvre')} (ITTC measures)", fontsize=12)
    fig.tight_layout()
    return fig
