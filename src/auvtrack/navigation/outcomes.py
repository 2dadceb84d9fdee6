"""What ``summary.json`` says of a run with navigation in the loop: navigation error, drift, biases, NEES and NIS.

Read from the run's columns (:mod:`auvtrack.navigation.columns`), so that a run read back from its
``trajectory.csv`` gives the same numbers. The single-run NEES and NIS are tested against their
two-sided 95 % chi-square intervals (:func:`auvtrack.navigation.consistency.chi2_interval` with one
run: 15 dof for the NEES, the measurement's dimension for a NIS); over many runs use the averaged
statistic (the example ``examples/navigation_monte_carlo.py``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from auvtrack.navigation.columns import BIAS_NAMES
from auvtrack.navigation.consistency import chi2_interval, fraction_inside
from auvtrack.navigation.measure import DIMENSION

__all__ = ["navigation_summary", "sweep_columns", "navigation_lines", "CONFIDENCE"]

CONFIDENCE = 0.95  #: of the chi-square intervals


def _rms(x: NDArray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else float("nan")


def navigation_summary(t: NDArray, data: Mapping[str, NDArray]) -> dict:
    """The navigation part of ``summary.json``; empty for a run without the ``x_hat`` column.

    Returns
    -------
    dict
        ``position_rms_m`` (3-D, over the run), ``horizontal_rms_m``, ``depth_rms_m``, ``position_final_m``,
        ``position_max_m``; ``distance_m`` travelled by the true body origin, ``horizontal_drift_m`` (the
        horizontal error accumulated: its final value minus its initial one, as vectors) and
        ``horizontal_drift_pct`` (that per distance travelled, %); ``velocity_rms_m_s``, ``attitude_rms_deg``;
        ``biases``: per bias its true and estimated final values, the filter's sd and ``sigmas`` (the error
        in sd); ``nees``: its mean, the 95 % interval of one run and the fraction of samples inside;
        ``nis``: the same per aiding sensor, with its updates counted.
    """
    if "x_hat" not in data or t.size == 0:
        return {}
    pos = np.column_stack([data[f"nav_err_{a}"] for a in "xyz"])
    norm = np.linalg.norm(pos, axis=1)
    horizontal = np.linalg.norm(pos[:, :2], axis=1)
    true_p = np.column_stack([data[a] for a in "xyz"])
    distance = float(np.sum(np.linalg.norm(np.diff(true_p, axis=0), axis=1)))
    vel = np.linalg.norm(np.column_stack([data[f"nav_err_v{a}"] for a in "xyz"]), axis=1)
    att = np.linalg.norm(np.column_stack([data[f"nav_err_r{a}"] for a in "xyz"]), axis=1)
    out: dict = {
        "position_rms_m": _rms(norm), "horizontal_rms_m": _rms(horizontal), "depth_rms_m": _rms(pos[:, 2]),
        "position_final_m": float(norm[-1]), "position_max_m": float(norm.max()),
        "distance_m": distance,
        "horizontal_drift_m": float(np.linalg.norm(pos[-1, :2] - pos[0, :2])),
        "horizontal_drift_pct": float(100.0 * np.linalg.norm(pos[-1, :2] - pos[0, :2]) / distance)
        if distance > 0 else None,
        "velocity_rms_m_s": _rms(vel), "attitude_rms_deg": float(np.degrees(_rms(att))),
    }
    biases = {}
    for name in BIAS_NAMES:
        true, est, sd = float(data[name][-1]), float(data[f"{name}_hat"][-1]), float(data[f"sd_{name}"][-1])
        biases[name] = {"true": true, "estimated": est, "sd": sd, "sigmas": abs(true - est) / sd if sd > 0 else None}
    out["biases"] = biases
    low, high = chi2_interval(15, 1, CONFIDENCE)
    nees = np.asarray(data["nees"], dtype=float)
    out["nees"] = {"dof": 15, "mean": float(np.mean(nees)), "interval_95": [low, high],
                   "fraction_inside": fraction_inside(nees, low, high)}
    nis: dict = {}
    for name, dim in DIMENSION.items():
        if f"nis_{name}" not in data:
            continue
        values = np.asarray(data[f"nis_{name}"], dtype=float)
        finite = values[np.isfinite(values)]
        lo, hi = chi2_interval(dim, 1, CONFIDENCE)
        nis[name] = {"dof": dim, "rows_with_update": int(finite.size),
                     "mean": float(finite.mean()) if finite.size else None, "interval_95": [lo, hi],
                     "fraction_inside": fraction_inside(finite, lo, hi) if finite.size else None}
    out["nis"] = nis
    return out


def sweep_columns(navigation: Mapping) -> dict[str, float]:
    """The numbers a sweep's table keeps of a run's ``navigation`` summary, as ``navigation.*`` columns.

    ``position_rms_m``, ``position_final_m``, ``horizontal_drift_pct``, ``nees_mean`` (the run's mean NEES:
    its mean over the runs of a sweep is the NEES averaged over runs and time, 15 for a consistent filter),
    ``nees_fraction_inside`` (of the run's own 95 % interval), ``nis_<sensor>_mean``; empty without navigation.
    """
    if not navigation:
        return {}
    out = {f"navigation.{k}": float(navigation[k]) for k in ("position_rms_m", "position_final_m",
                                                             "horizontal_drift_pct")
           if navigation.get(k) is not None}
    out["navigation.nees_mean"] = float(navigation["nees"]["mean"])
    out["navigation.nees_fraction_inside"] = float(navigation["nees"]["fraction_inside"])
    for name, nis in (navigation.get("nis") or {}).items():
        if nis.get("mean") is not None:
            out[f"navigation.nis_{name}_mean"] = float(nis["mean"])
    return out


def navigation_lines(summary: Mapping) -> list[tuple[str, str]]:
    """``(label, text)`` lines of a summary's ``navigation`` table, for the command line and the report; none
    without one. The numbers are the table's (:func:`navigation_summary`)."""
    nav = summary.get("navigation") or {}
    if not nav:
        return []
    drift = ""
    if nav.get("horizontal_drift_pct") is not None:
        drift = (f"; horizontal drift {nav['horizontal_drift_m']:.3g} m, {nav['horizontal_drift_pct']:.2g} % of the "
                 f"{nav['distance_m']:.3g} m travelled")
    lines = [("navigation error (truth - estimate)", f"RMS {nav['position_rms_m']:.3g} m, final "
              f"{nav['position_final_m']:.3g} m, largest {nav['position_max_m']:.3g} m{drift}")]
    nees = nav["nees"]
    low, high = nees["interval_95"]
    lines.append((f"NEES ({nees['dof']} dof)", f"mean {nees['mean']:.3g}, inside its 95 % interval [{low:.3g}, "
                  f"{high:.3g}] {100 * nees['fraction_inside']:.0f} % of the time"))
    aids = []
    for name, nis in (nav.get("nis") or {}).items():
        rows = nis["rows_with_update"]
        aids.append(f"{name} never measured" if rows == 0 else
                    f"{name} on {rows} rows (NIS mean {nis['mean']:.3g}, {nis['dof']} dof)")
    if aids:
        lines.append(("aiding sensors", "; ".join(aids)))
    return lines

