"""Runs of a sweep, a chunk at a time: scenarios in, one row of numbers per run out.

A chunk is the unit of work sent to a worker (in this process or on Dask): it
needs only the :class:`~auvtrack.sweeps.spec.SweepSpec` (a plain document and
numbers, picklable) and run indices, and returns plain rows. Runs the compiled
kernel covers are integrated there together (``engine="auto"``); the others,
and any run that does not end "ok" there, by :func:`~auvtrack.simulate.simulate`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from ..errors import ConfigError
from .spec import SweepSpec

__all__ = ["run_one", "run_chunk", "flatten_metrics", "STATUSES", "END_COLUMNS", "ENGINES"]

#: Status of a run in ``runs.parquet``: "invalid" when its values make a scenario the loader refuses.
STATUSES = ("ok", "failed", "invalid")
#: Position of E (inertial, m) at the end of the run, kept as ``xe_end``, ``ye_end``, ``ze_end``.
END_COLUMNS = ("xe", "ye", "ze")
#: ``auto``: the compiled kernel where it applies, else simulate; ``scipy``: simulate for every run.
ENGINES = ("auto", "scipy")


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


def _row(spec: SweepSpec, k: int) -> dict[str, Any]:
    grid, sample = divmod(k, spec.runs)
    return {"run": k, "grid": grid, "sample": sample, **spec.row_values(k)}


def _simulated(row: dict[str, Any], scenario) -> dict[str, Any]:
    from ..simulate import simulate

    result = simulate(scenario)
    if result.status == "interrupted":
        raise KeyboardInterrupt
    summary = result.summary()
    row.update(status=result.status, message=result.message, engine="scipy", t_end=summary["t_end"],
               nfev=result.nfev, steps=result.steps, wall_time_s=result.wall_time)
    row.update({f"{c}_end": float(result[c][-1]) for c in END_COLUMNS})
    row.update(flatten_metrics(summary["metrics"]))
    return row


def _invalid(row: dict[str, Any], exc: ConfigError) -> dict[str, Any]:
    row.update(status="invalid", message=" ".join(str(exc).split()))
    return row


def run_one(spec: SweepSpec, k: int) -> dict[str, Any]:
    """Run ``k`` of the sweep, made through :func:`~auvtrack.simulate.simulate`.

    Returns
    -------
    dict
        ``run``, ``grid``, ``sample``, the varied values (vectors by
        component), ``status``, ``message``, ``engine``, ``t_end`` (s),
        ``nfev``, ``steps``, ``wall_time_s``, E's final position ``xe_end``,
        ``ye_end``, ``ze_end`` (m, inertial) and the flattened metrics.

    Raises
    ------
    KeyboardInterrupt
        The run was interrupted: it has no row (a re-run makes it again).
    """
    row = _row(spec, k)
    try:
        scenario = spec.scenario(k)
    except ConfigError as exc:
        return _invalid(row, exc)
    return _simulated(row, scenario)


def run_chunk(spec: SweepSpec, indices: Sequence[int], engine: str = "auto") -> list[dict[str, Any]]:
    """Rows of the runs ``indices``, in that order (the task a worker runs).

    Parameters
    ----------
    spec : SweepSpec
    indices : sequence of int
    engine : {"auto", "scipy"}
        See :data:`ENGINES`. Both give the same rows to the integrator's
        rounding (the kernel takes SciPy's steps); ``engine`` says which made each.
    """
    rows = [_row(spec, int(k)) for k in indices]
    batch = []
    for row in rows:
        try:
            scenario = spec.scenario(row["run"])
        except ConfigError as exc:
            _invalid(row, exc)
            continue
        if engine == "auto" and _compiled_covers(scenario):
            batch.append((row, scenario))
        else:
            _simulated(row, scenario)
    if batch:
        _compiled_batch(batch)
    return rows


def _compiled_covers(scenario) -> bool:
    from .kernel import available, supports

    return available() and supports(scenario) is None


def _compiled_batch(batch: list) -> None:
    import numpy as np

    from .kernel import OUTPUTS, integrate_batch, pack

    packed = [pack(scenario) for _, scenario in batch]
    x0 = np.array([scenario.initial_pose for _, scenario in batch], dtype=float)
    start = time.perf_counter()
    out = integrate_batch(x0, np.array([p[0] for p in packed]), np.array([p[1] for p in packed]))
    each = (time.perf_counter() - start) / len(batch)
    for (row, scenario), values in zip(batch, out):
        v = dict(zip(OUTPUTS, values.tolist()))
        if v["status"] != 0:  # gimbal lock, step limit, ...: SciPy's run gives the exact time and message
            _simulated(row, scenario)
            continue
        row.update(status="ok", message="completed", engine="compiled", t_end=v["t_end"], nfev=int(v["nfev"]),
                   steps=int(v["steps"]), wall_time_s=each, xe_end=v["xe_end"], ye_end=v["ye_end"],
                   ze_end=v["ze_end"])
        he = scenario.actuation.he
        if any(he[:3]):
            row.update({"position_error_m.final": v["pos_final"], "position_error_m.max_last_90pct": v["pos_max"]})
        for name in ("phi", "theta", "psi"):
            if he[3:][("phi", "theta", "psi").index(name)]:
                row.update({f"{name}_error_rad.final": v[f"{name}_final"],
                            f"{name}_error_rad.max_last_90pct": v[f"{name}_max"]})
