"""The files of a sweep: runs.parquet and runs.csv, summary.json, sweep.png, report.html."""

from __future__ import annotations

import base64
import html
import io
import json
import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np

from auvtrack.simulation import interrupts
from auvtrack.sweeps.figure import sweep_figure
from auvtrack.sweeps.spec import SweepSpec
from auvtrack.sweeps.store import atomic_write, numeric

__all__ = ["metric_columns", "parameter_columns", "sweep_summary", "sweep_figure", "write_outputs", "failure_reasons",
           "reason_counts", "failure_reason"]

#: The files :func:`write_outputs` writes, in order.
TABLES = ("runs.parquet", "runs.csv", "summary.json", "sweep.png", "report.html")
QUANTILES = (0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0)
_NOT_METRICS = {"run", "grid", "sample", "status", "message", "engine", "t_end", "steps", "wall_time_s", "xe_end",
                "ye_end", "ze_end"}


def metric_columns(frame, spec: SweepSpec) -> list[str]:
    """Numeric result columns: the flattened metrics, then ``nfev``."""
    varied = set(spec.columns())
    names = [c for c in frame.columns if c not in _NOT_METRICS and c not in varied and c != "nfev"
             and numeric(frame[c])]
    return names + (["nfev"] if "nfev" in frame.columns else [])


def parameter_columns(frame, spec: SweepSpec) -> list[str]:
    """Varied-value columns that take more than one value: numbers, or words (drawn as categories)."""
    return [c for c in spec.columns() if c in frame.columns and frame[c].nunique() > 1]


def sweep_summary(frame, spec: SweepSpec, *, wall_time: float, made: int, skipped: int, workers: int,
                  interrupted: bool) -> dict:
    """Everything ``summary.json`` of a sweep holds: counts, quantiles over the ok runs, speed."""
    has_status = "status" in frame.columns and len(frame) > 0
    counts = {str(k): int(v) for k, v in frame["status"].value_counts().items()} if has_status else {}
    ok = frame[frame["status"] == "ok"] if has_status else frame.iloc[:0]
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
        "reasons_not_ok": reason_counts(frame),
        "ok_runs": counts.get("ok", 0),
        "engines": {str(k): int(v) for k, v in frame["engine"].value_counts().items()} if "engine" in frame else {},
        "grid_points": spec.n_grid,
        "runs_per_grid_point": spec.runs,
        "seed": spec.seed,
        "vary": {v.key: {"kind": v.kind, "params": _plain(v.params)} for v in spec.vary},
        "quantiles_of_ok_runs": quantiles,  # means and quantiles over the ok runs only (counts above)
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


def failure_reason(status: str, message: str) -> str:
    """What stopped a run that is not ok, in a few words: ``at gimbal lock``, ``time budget reached``, ..."""
    text = " ".join(str(message).split())
    if status == "invalid":
        key = text.split(":", 1)[0] if ":" in text else ""
        return f"{key} refused" if key and " " not in key else "values the scenario refuses"
    if text.startswith("gimbal lock"):
        return "at gimbal lock"
    head = re.split(r"[:(]| at t ?=", text, maxsplit=1)[0].strip(" ,;.")
    return head[:60] or "no message"


def reason_counts(frame) -> dict[str, dict[str, int]]:
    """Per status that is not ok, the count of each :func:`failure_reason`, most frequent first."""
    if "status" not in frame.columns or frame.empty:
        return {}
    out: dict[str, dict[str, int]] = {}
    bad = frame[frame["status"] != "ok"]
    messages = bad["message"] if "message" in bad.columns else [""] * len(bad)
    for status, message in zip(bad["status"], messages):
        reasons = out.setdefault(str(status), {})
        reason = failure_reason(str(status), message)
        reasons[reason] = reasons.get(reason, 0) + 1
    return {s: dict(sorted(r.items(), key=lambda kv: -kv[1])) for s, r in out.items()}


def failure_reasons(frame) -> list[str]:
    """Lines for the command: ``failed: 4 at gimbal lock, 1 time budget reached`` per status not ok."""
    return [f"{status}: " + ", ".join(f"{n} {reason}" for reason, n in reasons.items())
            for status, reasons in reason_counts(frame).items()]


def _report_html(frame, spec: SweepSpec, summary: dict, png: bytes) -> str:
    counts = ", ".join(f"{k}: {v}" for k, v in summary["counts"].items()) or "none"
    rate = summary["runs_per_second"]
    head = [("scenario", spec.name), ("runs", f"{summary['runs_done']} of {summary['runs_total']} "
                                             f"({spec.n_grid} grid points x {spec.runs} samples, seed {spec.seed})"),
            ("status", counts),
            ("why not ok", "; ".join(failure_reasons(frame)) or "every run ended ok"),
            ("varied", "; ".join(f"{v.key}: {v.kind} {_plain(v.params)}" for v in spec.vary)),
            ("this invocation", f"{summary['made_now']} runs in {summary['wall_time_s']:.3g} s on "
                                f"{summary['workers']} worker(s)" + (f", {rate:.4g} runs/s" if rate else "")
                                + f"; {summary['skipped_already_done']} already done")]
    table = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in head)
    qnames = [f"q{round(q * 100):02d}" for q in QUANTILES] + ["mean"]
    qrows = "".join(f"<tr><th>{html.escape(m)}</th>" + "".join(f"<td>{q[n]:.4g}</td>" for n in qnames) + "</tr>"
                    for m, q in summary["quantiles_of_ok_runs"].items())
    qhead = "".join(f"<th>{n}</th>" for n in qnames)
    qtable = (f"<table><tr><th>metric (over the {summary.get('ok_runs', 0)} ok runs only)</th>{qhead}</tr>"
              f"{qrows}</table>")
    bad = frame[frame["status"] != "ok"] if "status" in frame.columns else frame.iloc[:0]
    brows = "".join(f"<tr><td>{int(r.run)}</td><td>{html.escape(str(r.status))}</td>"
                    f"<td>{html.escape(str(r.message))}</td></tr>" for r in bad.head(50).itertuples())
    btable = (f"<h2>runs not ok ({len(bad)}, first 50)</h2><table><tr><th>run</th><th>status</th><th>message</th>"
              f"</tr>{brows}</table><p>Re-make one in full: <code>auvtrack run FILE.toml --sweep-run K</code></p>"
              if len(bad) else "")
    from auvtrack.views.report import PAGE_STYLE

    image = base64.b64encode(png).decode("ascii")
    picture = (f'<img style="max-width:100%" alt="each chosen metric: distribution, and against each varied '
               f'parameter" src="data:image/png;base64,{image}">' if png else "<p>No run has finished yet.</p>")
    title = html.escape(f"auvtrack sweep: {spec.name}")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>{title}</h1>
<table>{table}</table>
<h2>metrics</h2>
{qtable}
{picture}
{btable}
</body></html>
"""


def write_outputs(folder: str | Path, frame, spec: SweepSpec, summary: dict,
                  record: Callable[[str], None] | None = None, only: tuple[str, ...] | None = None) -> list[str]:
    """Write runs.parquet, runs.csv, summary.json, sweep.png and report.html; return their names.

    Each file is written whole or not at all (:func:`~auvtrack.sweeps.store.atomic_write`);
    ``record(name)`` is called after each. Ctrl-C and SIGTERM are acted on
    between two files, and between pieces of the CSV. ``only`` names the
    files to write (default: all five).
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written: list[str] = []
    wanted = set(TABLES if only is None else only)

    def put(name: str, write: Callable[[Path], object]) -> None:
        if name not in wanted:
            return
        interrupts.checkpoint()
        atomic_write(folder / name, write)
        written.append(name)
        if record is not None:
            record(name)

    put("runs.parquet", lambda p: frame.to_parquet(p, index=False))
    put("runs.csv", lambda p: _write_csv(frame, p))
    text = json.dumps(_finite(summary), indent=2) + "\n"
    put("summary.json", lambda p: p.write_text(text, encoding="utf-8"))
    if wanted & {"sweep.png", "report.html"}:
        interrupts.checkpoint()
        png = b""
        if len(frame):  # no picture of nothing: a sweep stopped before its first chunk has none
            buffer = io.BytesIO()
            sweep_figure(frame, spec, metric_columns(frame, spec), parameter_columns(frame, spec)).savefig(
                buffer, format="png", dpi=100)
            png = buffer.getvalue()
            put("sweep.png", lambda p: p.write_bytes(png))
        page = _report_html(frame, spec, summary, png)
        put("report.html", lambda p: p.write_text(page, encoding="utf-8"))
    interrupts.checkpoint()
    return written


def _write_csv(frame, path: Path, piece: int = 20_000) -> None:
    with open(path, "w", encoding="utf-8", newline="") as fh:
        for start in range(0, max(len(frame), 1), piece):
            interrupts.checkpoint()
            frame.iloc[start: start + piece].to_csv(fh, index=False, header=start == 0)


def _finite(obj):
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
