"""``report.html``: one self-contained page (Plotly, all JavaScript inlined, works offline).

An interactive 3D view of the paths (rotate, zoom), the error and velocity time
series, and a table of the scenario's settings and the run's metrics.
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np

from .result import Result
from .signals import ANGLES, ANGULAR, LINEAR, POSITIONS, metric_label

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
    for cols, name, style in (
        (("xe_ref", "ye_ref", "ze_ref"), "reference of E", dict(color="#d62728", width=3, dash="dash")),
        (("xe", "ye", "ze"), "head E", dict(color="#1f77b4", width=5)),
        (("x", "y", "z"), "centre of gravity", dict(color="#7f7f7f", width=3)),
    ):
        x, y, z = (result[c] for c in cols)
        fig.add_trace(go.Scatter3d(x=x, y=y, z=z, mode="lines", name=name, line=style,
                                   customdata=result.t, hovertemplate="t = %{customdata:.2f} s<br>"
                                   "x = %{x:.3f} m<br>y = %{y:.3f} m<br>z = %{z:.3f} m<extra>" + name + "</extra>"))
    head = result.columns(["xe", "ye", "ze"])
    for k, label, color in ((0, "start", "#2ca02c"), (-1, "end", "black")):
        fig.add_trace(go.Scatter3d(x=[head[k, 0]], y=[head[k, 1]], z=[head[k, 2]], mode="markers", name=label,
                                   marker=dict(size=5, color=color)))
    fig.update_layout(
        title="paths in the inertial frame (NED: z down is drawn down); drag to rotate, scroll to zoom",
        height=640, margin=dict(l=0, r=0, t=50, b=0),
        scene=dict(aspectmode="data", xaxis_title="x north (m)", yaxis_title="y east (m)",
                   zaxis=dict(title="z down (m)", autorange="reversed")),
    )
    return fig


def _series_figure(result: Result, groups, title: str, log_norm: bool = False):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    rows = len(groups) + (1 if log_norm else 0)
    fig = make_subplots(rows=rows, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        subplot_titles=[g[0] for g in groups] + (["error norms, log scale"] if log_norm else []))
    for row, (_, columns, unit) in enumerate(groups, start=1):
        for col, label in columns:
            fig.add_trace(go.Scatter(x=result.t, y=result[col], name=label, mode="lines",
                                     legendgroup=str(row)), row=row, col=1)
        fig.update_yaxes(title_text=unit, row=row, col=1)
    if log_norm:
        for name, cols in (("position", [c for _, cs, _ in groups for c, _ in cs if c[4:] in POSITIONS]),
                           ("angle", [c for _, cs, _ in groups for c, _ in cs if c[4:] in ANGLES])):
            if cols:
                norm = np.maximum(np.linalg.norm(result.columns(cols), axis=1), 1e-16)
                fig.add_trace(go.Scatter(x=result.t, y=norm, name=f"|{name} error|", mode="lines"), row=rows, col=1)
        fig.update_yaxes(type="log", row=rows, col=1)
    fig.update_xaxes(title_text="t (s)", row=rows, col=1)
    fig.update_layout(title=title, height=260 * rows + 80, margin=dict(l=60, r=20, t=70, b=40))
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
    for key, m in s["metrics"].items():
        label, unit = metric_label(key)
        label = label if key.startswith("position") else f"{label} of E"
        rows.append((f"{label} ({unit})", f"final {m['final']:.3g} {unit}, max over the last 90 %: "
                                            f"{m['max_last_90pct']:.3g} {unit}"))
    return rows


def report_html(result: Result) -> str:
    """The whole report as one HTML string (Plotly's JavaScript inlined once)."""
    controlled = result.controlled
    err_groups = [(f"{label} error of E, eta_d - eta_E", [(f"err_{n}", n) for n in names if n in controlled], unit)
                  for label, names, unit in (("position", POSITIONS, "m"), ("angle", ANGLES, "rad"))]
    err_groups = [g for g in err_groups if g[1]]
    actuated = result.settings.get("actuated") or list(LINEAR + ANGULAR)
    vel_groups = [(f"commanded {label} velocities V_adr (eq. 38)", [(n, n) for n in names if n in actuated], unit)
                  for label, names, unit in (("linear", LINEAR, "m/s"), ("angular", ANGULAR, "rad/s"))]
    free = [n for n in ANGLES if n not in controlled]
    if free:
        vel_groups.append(("uncontrolled angles (free to drift)", [(n, n) for n in free], "rad"))
    vel_groups = [g for g in vel_groups if g[1]]
    figures = [_paths_figure(result), _series_figure(result, err_groups, "tracking error", log_norm=True),
               _series_figure(result, vel_groups, "commands and free states")]
    if "u_cmd" in result.data:  # a dynamic run: thrusts, and the velocity loop commanded against achieved
        thrusts = sorted((n for n in result.data if n.startswith("thrust_")), key=lambda n: int(n[7:]))
        loop = [(f"{n} relative to the water: commanded V_adr and achieved", [(f"{n}_cmd", f"{n} commanded"),
                                                                             (n, f"{n} achieved")],
                 "m/s" if n in LINEAR else "rad/s") for n in LINEAR + ANGULAR if n in actuated]
        figures += [_series_figure(result, [("thrust of each thruster (limits: summary.json)",
                                             [(n, n) for n in thrusts], "N")], "thrusters"),
                    _series_figure(result, loop, "velocities commanded and achieved")]
    parts = [fig.to_html(full_html=False, include_plotlyjs=(i == 0), config={"displaylogo": False})
             for i, fig in enumerate(figures)]
    title = html.escape(f"auvtrack: {result.scenario}")
    document = html.escape(json.dumps(result.settings.get("document", {}), indent=2))
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>{title}</h1>
{_table(_summary_rows(result))}
{"".join(parts)}
<details><summary>scenario document</summary><pre>{document}</pre></details>
</body></html>
"""


def write_report(result: Result, path: str | Path) -> Path:
    """Write ``report.html``; return its path."""
    path = Path(path)
    path.write_text(report_html(result), encoding="utf-8")
    return path
