"""One run of a sweep, and a chunk of them: scenario in, one row of numbers out.

A chunk is the unit of work sent to a worker (in this process or on Dask): it
needs only the :class:`~auvtrack.sweeps.spec.SweepSpec` (a plain document and
numbers, picklable) and run indices, and returns plain rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..errors import ConfigError
from .spec import SweepSpec

__all__ = ["run_one", "run_chunk", "flatten_metrics", "STATUSES", "END_COLUMNS"]

#: Status of a run in ``runs.parquet``: "invalid" when its values make a scenario the loader refuses.
STATUSES = ("ok", "failed", "invalid")
#: Position of E (inertial, m) at the end of the run, kept as ``xe_end``, ``ye_end``, ``ze_end``.
END_COLUMNS = ("xe", "ye", "ze")


def flatten_metrics(metrics: dict) -> dict[str, float]:
    """Numeric entries of a result's ``summary()["metrics"]`` as ``"name.entry"`` columns.

    ``{"position_error_m": {"final": 1e-9, ...}}`` gives ``{"position_error_m.final": 1e-9, ...}``;
    non-numeric entries (the names of components) are left out.
    """
    out: dict[str, float] = {}
    for name, value in metrics.items():
        if isinstance(value, dict):
            for entry, v in value.items():
                if isinstance(v, (int, float)) and not isinstance(v, bool):
                    out[f"{name}.{entry}"] = float(v)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            out[name] = float(value)
    return out


def run_one(spec: SweepSpec, k: int) -> dict[str, Any]:
    """Run ``k`` of the sweep, made through :func:`~auvtrack.simulate.simulate`.

    Returns
    -------
    dict
        ``run``, ``grid``, ``sample``, the varied values (vectors by
        component), ``status``, ``message``, ``t_end`` (s), ``nfev``,
        ``steps``, ``wall_time_s``, E's final position ``xe_end``, ``ye_end``,
        ``ze_end`` (m, inertial) and the flattened metrics.

    Raises
    ------
    KeyboardInterrupt
        The run was interrupted: it has no row (a re-run makes it again).
    """
    from ..simulate import simulate

    grid, sample = divmod(k, spec.runs)
    row: dict[str, Any] = {"run": k, "grid": grid, "sample": sample, **spec.row_values(k)}
    try:
        scenario = spec.scenario(k)
    except ConfigError as exc:
        row.update(status="invalid", message=" ".join(str(exc).split()))
        return row
    result = simulate(scenario)
    if result.status == "interrupted":
        raise KeyboardInterrupt
    summary = result.summary()
    row.update(status=result.status, message=result.message, t_end=summary["t_end"], nfev=result.nfev,
               steps=result.steps, wall_time_s=result.wall_time)
    row.update({f"{c}_end": float(result[c][-1]) for c in END_COLUMNS})
    row.update(flatten_metrics(summary["metrics"]))
    return row


def run_chunk(spec: SweepSpec, indices: Sequence[int]) -> list[dict[str, Any]]:
    """Rows of the runs ``indices``, in that order (the task a worker runs)."""
    return [run_one(spec, int(k)) for k in indices]
