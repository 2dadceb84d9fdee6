"""The files of a sweep: runs.parquet and runs.csv, summary.json, sweep.png, report.html."""

from __future__ import annotations

import base64
import html
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from auvtrack.sweeps.spec import SweepSpec
from auvtrack.sweeps.store import atomic_write

__all__ = ["metric_columns", "parameter_columns", "sweep_summary", "sweep_figure", "write_outputs"]

QUANTILES = (0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0)
_NOT_METRICS = {"run", "grid", "sample", "status", "message", "engine", "t_end", "steps", "wall_time_s", "xe_end",
                "ye_end", "ze_end"}


def metric_columns(frame, spec: SweepSpec) -> list[str]:
    """Numeric result columns: the flattened metrics, then ``nfev``."""
    varied = set(spec.columns())
    names = [c for c in frame.columns if c not in _NOT_METRICS and c not in varied and c != "nfev"
             and np.issubdtype(frame[c].dtype, np.number)]
    return names + (["nfev"] if "nfev" in frame.columns else [])


def parameter_columns(frame, spec: SweepSpec) -> list[str]:
    """Varied-value columns that are numbers and take more than one value."""
    return [c for c in spec.columns() if c in frame.columns and np.issubdtype(frame[c].dtype, np.number)
            and frame[c].nunique() > 1]


def sweep_summary(frame, spec: SweepSpec, *, wall_time: float, made: int, skipped: int, workers: int,
                  interrupted: bool) -> dict:
    """Everything ``summary.json`` of a sweep holds: counts, quantiles over the ok runs, speed."""
    has_status = "status" in frame.columns and len(frame) > 0
    counts = {str(k): int(v) for k, v in frame["status"].value_counts().items()} if has_status else {}
    ok = frame[frame["status"] == "ok"] if has_status else frame
    quantiles = {}
    for c in metric_columns(frame, spec):
        values = ok[c].dropna().to_numpy(dtype=float)
        if values.size:
            quantiles[c] = {f"q{round(q * 100):02d}": float(np.quantile(values, q)) for q in QUANTILES}
            quantiles[c]["mean"] = float(values.mean())
    return {
        "scenario": spec.name,
        "runs_total": spec.total,
        "runs_done": int(len(frame)),
        "complete": int(len(frame)) == spec.total,
        "interrupted": interrupted,
        "counts": counts,
        "engines": {str(k): int(v) for k, v in frame["engine"].value_counts().items()} if "engine" in frame else {},
        "grid_points": spec.n_grid,
        "runs_per_grid_point": spec.runs,
        "seed": spec.seed,
        "vary": {v.key: {"kind": v.kind, "params": _plain(v.params)} for v in spec.vary},
        "quantiles_of_ok_runs": quantiles,
        "made_now": made,
        "skipped_already_done": skipped,
        "workers": workers,
        "wall_time_s": wall_time,
        "runs_per_second": made / wall_time if wall_time > 0 and made else None,
    }


def _plain(obj):
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    return obj


def _log_scale(values: np.ndarray) -> bool:
    v = values[np.isfinite(values) & (values > 0)]
    return v.size > 1 and v.min() > 0 and v.max() / v.min() > 100


def sweep_figure(frame, spec: SweepSpec, max_parameters: int = 6):
    """Distribution of each metric, and each metric against each varied parameter.

    One row per metric: a histogram (ok runs), then a scatter against each
    numeric varied parameter; runs that did not end ok are red crosses (at the
    bottom edge when they have no value). Log axes for metrics spanning more
    than two decades.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure
    from matplotlib.transforms import blended_transform_factory

    metrics = metric_columns(frame, spec)
    params = parameter_columns(frame, spec)[:max_parameters]
    rows, cols = max(1, len(metrics)), 1 + len(params)
    fig = Figure(figsize=(3.2 * cols, 2.6 * rows))
    fig.subplots_adjust(left=0.6 / (3.2 * cols), right=1 - 0.15 / (3.2 * cols), bottom=0.5 / (2.6 * rows),
                        top=1 - 0.8 / (2.6 * rows), wspace=0.35, hspace=0.5)
    ok = (frame["status"] == "ok").to_numpy() if "status" in frame.columns else np.ones(len(frame), bool)
    for i, m in enumerate(metrics):
        y = frame[m].to_numpy(dtype=float)
        log = _log_scale(y[ok])
        ax = fig.add_subplot(rows, cols, i * cols + 1)
        good = y[ok & np.isfinite(y)]
        bins: Any
        if log:
            good = good[good > 0]
            bins = np.logspace(np.log10(good.min()), np.log10(good.max()), 30) if good.size else 10
            ax.set_xscale("log")
        else:
            bins = 30
        if good.size:
            ax.hist(good, bins=bins, color="tab:blue")
        ax.set_xlabel(m)
        ax.set_ylabel("runs")
        n_bad = int((~ok).sum())
        ax.set_title(f"{good.size} ok" + (f", {n_bad} not ok" if n_bad else ""), fontsize=9)
        for j, p in enumerate(params):
            ax = fig.add_subplot(rows, cols, i * cols + 2 + j)
            x = frame[p].to_numpy(dtype=float)
            ax.scatter(x[ok], y[ok], s=6, alpha=0.6, color="tab:blue", label="ok")
            if log:
                ax.set_yscale("log")
            bad = ~ok
            if bad.any():
                has = bad & np.isfinite(y)
                ax.scatter(x[has], y[has], s=14, marker="x", color="tab:red", label="failed / invalid")
                none = bad & ~np.isfinite(y)
                if none.any():
                    trans = blended_transform_factory(ax.transData, ax.transAxes)
                    ax.scatter(x[none], np.full(none.sum(), 0.02), s=14, marker="x", color="tab:red",
                               transform=trans, clip_on=False)
            ax.set_xlabel(p)
            if j == 0:
                ax.set_ylabel(m)
    if not metrics:
        fig.add_subplot(1, 1, 1).text(0.5, 0.5, "no finished run has metrics", ha="center")
    fig.suptitle(f"sweep of {spec.name}: {len(frame)} of {spec.total} runs")
    return fig


def _report_html(frame, spec: SweepSpec, summary: dict, png: bytes) -> str:
    counts = ", ".join(f"{k}: {v}" for k, v in summary["counts"].items()) or "none"
    rate = summary["runs_per_second"]
    head = [("scenario", spec.name), ("runs", f"{summary['runs_done']} of {summary['runs_total']} "
                                             f"({spec.n_grid} grid points x {spec.runs} samples, seed {spec.seed})"),
            ("status", counts),
            ("varied", "; ".join(f"{v.key}: {v.kind} {_plain(v.params)}" for v in spec.vary)),
            ("this invocation", f"{summary['made_now']} runs in {summary['wall_time_s']:.3g} s on "
                                f"{summary['workers']} worker(s)" + (f", {rate:.4g} runs/s" if rate else "")
                                + f"; {summary['skipped_already_done']} already done")]
    table = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in head)
    qnames = [f"q{round(q * 100):02d}" for q in QUANTILES] + ["mean"]
    qrows = "".join(f"<tr><th>{html.escape(m)}</th>" + "".join(f"<td>{q[n]:.4g}</td>" for n in qnames) + "</tr>"
                    for m, q in summary["quantiles_of_ok_runs"].items())
    qtable = f"<table><tr><th>metric (ok runs)</th>{''.join(f'<th>{n}</th>' for n in qnames)}</tr>{qrows}</table>"
    bad = frame[frame["status"] != "ok"] if "status" in frame.columns else frame.iloc[:0]
    brows = "".join(f"<tr><td>{int(r.run)}</td><td>{html.escape(str(r.status))}</td>"
                    f"<td>{html.escape(str(r.message))}</td></tr>" for r in bad.head(50).itertuples())
    btable = (f"<h2>runs not ok ({len(bad)}, first 50)</h2><table><tr><th>run</th><th>status</th><th>message</th>"
              f"</tr>{brows}</table><p>Re-make one in full: <code>auvtrack run FILE.toml --sweep-run K</code></p>"
              if len(bad) else "")
    from auvtrack.views.report import PAGE_STYLE

    image = base64.b64encode(png).decode("ascii")
    title = html.escape(f"auvtrack sweep: {spec.name}")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>{title}</h1>
<table>{table}</table>
<h2>metrics</h2>
{qtable}
<img alt="each metric: distribution, and against each varied parameter" src="data:image/png;base64,{image}">
{btable}
</body></html>
"""


def write_outputs(folder: str | Path, frame, spec: SweepSpec, summary: dict) -> list[str]:
    """Write runs.parquet, runs.csv, summary.json, sweep.png and report.html; return their names."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write(folder / "runs.parquet", lambda p: frame.to_parquet(p, index=False))
    atomic_write(folder / "runs.csv", lambda p: frame.to_csv(p, index=False))
    text = json.dumps(_finite(summary), indent=2) + "\n"
    atomic_write(folder / "summary.json", lambda p: p.write_text(text, encoding="utf-8"))
    buffer = io.BytesIO()
    sweep_figure(frame, spec).savefig(buffer, format="png", dpi=90)
    png = buffer.getvalue()
    atomic_write(folder / "sweep.png", lambda p: p.write_bytes(png))
    page = _report_html(frame, spec, summary, png)
    atomic_write(folder / "report.html", lambda p: p.write_text(page, encoding="utf-8"))
    return ["runs.parquet", "runs.csv", "summary.json", "sweep.png", "report.html"]


def _finite(obj):
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
