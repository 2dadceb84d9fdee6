"""``report.html``: one self-contained page (Plotly, all JavaScript inlined, works offline).

An interactive 3D view of the paths (rotate, zoom), the panels of the PNG
figures (:mod:`auvtrack.views.panels`: the same signals, units and default y ranges,
the steady motion rather than the start-up peak; Plotly's double click shows
everything), a table of the scenario's settings and the run's metrics, and the
scenario as TOML.
"""

from __future__ import annotations

import html
import textwrap
from pathlib import Path

import numpy as np

from auvtrack.autopilots.manoeuvre import limit_lines, manoeuvre_lines
from auvtrack.guidance.outcomes import outcome_lines
from auvtrack.navigation.outcomes import navigation_lines
from auvtrack.results.result import Result
from auvtrack.results.usage import summary_lines
from auvtrack.scenario.toml_text import dumps
from auvtrack.signals import ANGULAR, LINEAR, metric_label
from auvtrack.views.guidance_plots import guided_kind
from auvtrack.views.panels import (
    COLORS,
    PATH_COLORS,
    Panel,
    Series,
    error_panels,
    is_setpoint,
    path_labels,
    velocity_panels,
    waypoints,
)
from auvtrack.views.plotting import flat_box
from auvtrack.views.run_kind import error_story

__all__ = ["report_html", "write_report", "PAGE_STYLE"]

#: CSS of auvtrack's HTML pages (a run's report, a sweep's report).
PAGE_STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border-bottom: 1px solid #ddd; padding: 4px 10px; text-align: left; vertical-align: top; }
th { color: #555; font-weight: 600; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; }
img { max-width: 100%; }
"""


def _paths_figure(result: Result):
    import plotly.graph_objects as go

    fig = go.Figure()
    labels = path_labels(result)
    # The reference wider than E's path: where E tracks it, its dashes show on both sides of E's line (the
    # lines meet at the same depth, so neither is drawn over the other; narrower, it was hidden under E's)
    paths = [(("xe_ref", "ye_ref", "ze_ref"), labels["reference"], dict(color=PATH_COLORS["reference"], width=7,
                                                                       dash="dash")),
             (("xe", "ye", "ze"), labels["head"], dict(color=PATH_COLORS["head"], width=4)),
             (("x", "y", "z"), labels["cg"], dict(color=PATH_COLORS["cg"], width=3))]
    for cols, name, style in paths[:2] if labels["cg"] == labels["head"] else paths:
        x, y, z = (result[c] for c in cols)
        fig.add_trace(go.Scatter3d(x=x, y=y, z=z, mode="lines", name=name, line=style,
                                   customdata=result.t, hovertemplate="t = %{customdata:.2f} s<br>"
                                   "x = %{x:.3f} m<br>y = %{y:.3f} m<br>z = %{z:.3f} m<extra>" + name + "</extra>"))
    head = result.columns(["xe", "ye", "ze"])
    for k, label, color in ((0, labels["start"], "#2ca02c"), (-1, labels["end"], "black")):
        fig.add_trace(go.Scatter3d(x=[head[k, 0]], y=[head[k, 1]], z=[head[k, 2]], mode="markers", name=label,
                                   marker=dict(size=5, color=color)))
    marks = waypoints(result)
    if len(marks):
        fig.add_trace(go.Scatter3d(x=marks[:, 0], y=marks[:, 1], z=marks[:, 2], mode="markers", name="waypoints",
                                   marker=dict(size=6, symbol="diamond-open", color="black")))
    _, half, stretch = flat_box(result.columns(["xe_ref", "ye_ref", "ze_ref"]), head, result.columns(["x", "y", "z"]))
    drawn = half * np.array([1.0, 1.0, stretch])
    aspect = (dict(aspectmode="data") if stretch == 1.0 else
              dict(aspectmode="manual", aspectratio=dict(zip("xyz", (drawn / drawn.max()).tolist()))))
    stretched = f", ×{stretch:.2g} vertical: nearly flat motion" if stretch > 1.0 else ""
    fig.update_layout(
        title="paths in the inertial frame (NED: z down is drawn down); drag to rotate, scroll to zoom",
        height=660, margin=dict(l=0, r=0, t=50, b=20),
        scene=dict(xaxis_title="x north (m)", yaxis_title="y east (m)",
                   zaxis=dict(title=f"z down (m){stretched}", autorange="reversed"), **aspect),
    )
    return fig


def _panels_figure(panels: list[Panel], title: str):
    """The panels stacked, one row each, with their default ranges, peak marks and levels."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    rows = max(len(panels), 1)
    fig = make_subplots(rows=rows, cols=1, vertical_spacing=0.32 / rows, subplot_titles=[p.title for p in panels])
    for row, panel in enumerate(panels, start=1):
        for s in panel.series:
            fig.add_trace(go.Scatter(x=s.t, y=s.y, name=s.label, mode="lines", legendgroup=panel.key,
                                     legendgrouptitle_text=panel.ylabel,
                                     line=dict(color=s.color, width=s.width, dash="dash" if s.dash else None)),
                          row=row, col=1)
        fig.update_yaxes(title_text=panel.ylabel, type="log" if panel.log else "linear",
                         exponentformat="power", row=row, col=1)
        if panel.ylim is not None:
            fig.update_yaxes(range=list(panel.ylim), row=row, col=1)
            for peak in panel.peaks:
                edge = panel.ylim[1] if peak.y > panel.ylim[1] else panel.ylim[0]
                fig.add_annotation(x=peak.t, y=edge, row=row, col=1, showarrow=True, arrowhead=2,
                                   arrowcolor=peak.color, ax=70, ay=25 if edge == panel.ylim[1] else -25,
                                   text=f"{peak.label} reaches {peak.y:.3g} {peak.unit} at t = {peak.t:.2g} s "
                                        "(off scale; double-click to see all)",
                                   bgcolor="white", bordercolor="#888", font=dict(size=11), xanchor="left")
        for level in panel.levels:
            fig.add_hline(y=level.y, line=dict(color="#555", dash="dot", width=1), row=row, col=1,
                          annotation_text=level.label.replace("\n", " "), annotation_position="top right",
                          annotation_font_size=10)
        fig.update_xaxes(title_text="t (s)", row=row, col=1)
    lines = textwrap.wrap(title, 110)  # Plotly does not wrap a title: a long one ran off the page
    fig.update_layout(title=dict(text="<br>".join(lines), yref="container", y=1.0, yanchor="top", pad=dict(t=12)),
                      height=300 * rows + 60 + 22 * len(lines), margin=dict(l=70, r=20, t=50 + 22 * len(lines), b=40),
                      legend=dict(groupclick="toggleitem", tracegroupgap=18))
    return fig


def _table(rows: list[tuple[str, str]]) -> str:
    body = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>" for k, v in rows)
    return f"<table>{body}</table>"


def _summary_rows(result: Result) -> list[tuple[str, str]]:
    s = result.summary()
    st = s["settings"]
    sim = st.get("simulation", {})
    rows = [
        ("scenario", s["scenario"]),
        ("description", st.get("description", "")),
        ("status", f"{s['status']}: {s['message']}"),
        ("actuated velocities (ha)", ", ".join(st.get("actuated", []))),
        ("controlled outputs of E (he)", ", ".join(st.get("controlled", []))),
        ("control point E (body, m)", str(st.get("control_point", ""))),
        ("gain Lambda (1/s)", str(st.get("gain", ""))),
        ("current, inertial (m/s)", str(st.get("current_inertial", ""))),
        ("initial CG pose (m, rad)", str(st.get("initial_pose", ""))),
        ("integration", f"{sim.get('method')} rtol {sim.get('rtol')} atol {sim.get('atol')}, t_final "
                        f"{sim.get('t_final')} s, sample {sim.get('sample')} s"),
        ("cost", f"{s['integration']['nfev']} evaluations, {s['integration']['steps']} steps, "
                 f"{s['integration']['wall_time_s'] * 1e3:.1f} ms"),
    ]
    if "controller" in st:
        rows.insert(3, ("controller", ", ".join(f"{k} {v}" for k, v in st["controller"].items() if k != "gains")))
    for key, m in s["metrics"].items():
        label, unit = metric_label(key)
        label = label if key.startswith("position") else f"{label} of E"
        rows.append((f"{label} ({unit})", f"final {m['final']:.3g} {unit}, max over the last 90 %: "
                                            f"{m['max_last_90pct']:.3g} {unit}"))
    rows += [(label, text) for label, text in summary_lines(s) + manoeuvre_lines(s.get("manoeuvre", {}))
             + outcome_lines(s) + limit_lines(s) + navigation_lines(s)]
    return rows


def _scenario_text(result: Result) -> str:
    document = result.settings.get("document", {})
    try:
        return dumps(document) if isinstance(document, dict) else str(document)
    except TypeError:
        return str(document)


def _dynamic_panels(result: Result) -> list[Panel]:
    """Thrust of each thruster, and each actuated velocity commanded (V_adr) against achieved."""
    palette = list(COLORS.values())
    thrusts = sorted((n for n in result.data if n.startswith("thrust_")), key=lambda n: int(n[7:]))
    panels = [Panel("thrusts", "thrust of each thruster (limits: summary.json)", "thrust (N)",
                    [Series(n, result.t, result[n], palette[i % len(palette)]) for i, n in enumerate(thrusts)])]
    if not thrusts:
        panels = []
    if "delta_r" in result.data:  # fins and propeller instead of thrusters: actual wide, the command dashed on top
        def pair(n: str, color: str, k: float = 1.0) -> list[Series]:
            return [Series(f"{n} actual", result.t, k * result[n], color, 3.0),
                    Series(f"{n} commanded", result.t, k * result[f"{n}_cmd"], "#222222", 1.0, dash=True)]

        panels = [Panel("fins", "rudder and stern planes, actual and commanded (limits: summary.json)", "angle (deg)",
                        pair("delta_r", "#7fb3e0", 180 / np.pi) + pair("delta_s", "#f5b971", 180 / np.pi)),
                  Panel("propeller", "propeller speed, actual and commanded", "n (rpm)", pair("n_rpm", "#7fb3e0"))]
    actuated = result.settings.get("actuated") or list(LINEAR + ANGULAR)
    for n in LINEAR + ANGULAR:
        if n in actuated and f"{n}_cmd" in result.data:
            unit = "m/s" if n in LINEAR else "rad/s"
            panels.append(Panel(f"loop-{n}", f"{n} relative to the water: achieved and commanded V_adr",
                                f"{n} ({unit})", [Series(f"{n} achieved", result.t, result[n], COLORS[n], 3.0),
                                                  Series(f"{n} commanded", result.t, result[f"{n}_cmd"], "#222222",
                                                         1.0, dash=True)]))
    return panels


def _guided_figures(result: Result) -> list:
    """A guided run's panels: track errors and crab angles (path following), heading and rudder (manoeuvre)."""
    t, deg = result.t, 180 / np.pi
    if guided_kind(result) == "path-following":
        panels = [Panel("track", "track errors of the active leg (y_e cross-track, z_e vertical-track)", "m",
                        [Series("y_e", t, result["y_e"], "#1f77b4", 1.6),
                         Series("z_e", t, result["z_e"], "#ff7f0e", 1.6)]),
                  Panel("crab", "crab angles: actual and ALOS estimates", "deg",
                        [Series("β_c", t, deg * result["beta_c"], "#1f77b4", 2.4),
                         Series("β̂", t, deg * result["beta_hat"], "#000080", 1.1, dash=True),
                         Series("α_c", t, deg * result["alpha_c"], "#ff7f0e", 2.4),
                         Series("α̂", t, deg * result["alpha_hat"], "#8b4513", 1.1, dash=True)]),
                  Panel("leg", "active leg", "leg", [Series("leg", t, result["leg"], "#444444", 1.4)])]
        return [_panels_figure(panels, "path following: track errors, crab angles, legs")]
    psi = deg * np.unwrap(result["psi"])
    panels = [Panel("heading", "heading and rudder", "deg",
                    [Series("ψ", t, psi, "#1f77b4", 1.6), Series("δ_r", t, deg * result["delta_r"], "#ff7f0e", 1.2)]),
              Panel("depth", "depth held by the stern planes", "m", [Series("z", t, result["z"], "#2ca02c", 1.6)])]
    return [_panels_figure(panels, "manoeuvre: heading, rudder and depth (ITTC measures in the table)")]


def _png_html(fig, title: str, alt: str) -> str:
    """A Matplotlib figure inlined (base64 PNG) under a heading."""
    import base64
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    return f'<h2>{title}</h2><img alt="{alt}" src="data:image/png;base64,{data}">'


def _ocean_html(result: Result) -> str:
    """``ocean.png`` inlined (base64) for a run in a non-constant ocean, else nothing."""
    from auvtrack.views.ocean_plots import has_ocean, ocean_figure

    if not has_ocean(result):
        return ""
    return _png_html(ocean_figure(result), "the ocean at the vehicle (ocean.png)", "the water the vehicle met")


def _navigation_html(result: Result) -> str:
    """``navigation.png`` inlined for a run whose controller read the navigation filter's estimate, else nothing."""
    from auvtrack.views.navigation_plots import has_navigation, navigation_figure

    if not has_navigation(result):
        return ""
    return _png_html(navigation_figure(result), "navigation: errors, biases, NEES, aids (navigation.png)",
                     "the navigation filter's errors and consistency")


def report_html(result: Result) -> str:
    """The whole report as one HTML string (Plotly's JavaScript inlined once)."""
    if guided_kind(result):
        figures = [_paths_figure(result), *_guided_figures(result)]
    elif is_setpoint(result):
        from auvtrack.views.setpoint_panels import setpoint_panels

        figures = [_paths_figure(result), _panels_figure(setpoint_panels(result), "depth and heading against the "
                                                         "autopilot's reference models")]
    else:
        story = error_story(result)
        caption = f"tracking error of E: {story.caption()}" if story is not None else "tracking error of E"
        figures = [_paths_figure(result), _panels_figure(error_panels(result), caption),
                   _panels_figure(velocity_panels(result), "commands V_adr and free states (what the kinematic "
                                  "law asks of the velocity loop; below: what it achieved)" if "u_cmd" in result.data
                                  else "commands and free states (the kinematic law has no velocity or thrust "
                                  "limits)")]
    if "u_cmd" in result.data:  # a dynamic run: thrusts, and the velocity loop commanded against achieved
        what = "fins and propeller" if "delta_r" in result.data else "thrusters"
        figures.append(_panels_figure(_dynamic_panels(result), f"{what}, and velocities commanded and achieved"))
    parts = [fig.to_html(full_html=False, include_plotlyjs=(i == 0), config={"displaylogo": False})
             for i, fig in enumerate(figures)]
    parts.append(_ocean_html(result))
    parts.append(_navigation_html(result))
    title = html.escape(f"auvtrack: {result.scenario}")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>{title}</h1>
{_table(_summary_rows(result))}
{"".join(parts)}
<details><summary>scenario (TOML, as <code>auvtrack run</code> reads it)</summary>
<pre>{html.escape(_scenario_text(result))}</pre></details>
</body></html>
"""


def write_report(result: Result, path: str | Path) -> Path:
    """Write ``report.html``; return its path."""
    path = Path(path)
    path.write_text(report_html(result), encoding="utf-8")
    return path
