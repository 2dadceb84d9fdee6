"""Reading back a saved run (``trajectory.csv`` and ``summary.json``) for ``plot``, ``animate`` and ``report``.

Everything the pictures and the report use is checked first, so that a file
that is empty, truncated, edited by hand or not auvtrack's at all ends in one
line naming the file and what is wrong, never deep inside the drawing code.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES
from auvtrack.navigation.columns import NAMES as NAVIGATION_NAMES
from auvtrack.navigation.columns import NIS_NAMES
from auvtrack.results.tables import COLUMNS, FINE_FILE, Interpolated
from auvtrack.rules import plain_values
from auvtrack.scenario.inputs import read_text
from auvtrack.signals import ACTUATOR_NAMES, GUIDANCE_NAMES, OCEAN_NAMES, QUATERNION_SIGNALS
from auvtrack.simulation.budget import MAX_ROWS

__all__ = ["read_saved"]

MAX_CSV_BYTES = 40 * len(COLUMNS) * (MAX_ROWS + 1)  #: generous: a float takes at most 24 characters
MAX_SUMMARY_BYTES = 5_000_000


def _bad(path: Path, what: str) -> ConfigError:
    return ConfigError("", f"{path}: {what}")


def _read(path: Path, limit: int) -> str:
    if not path.exists() and not path.is_symlink():
        raise _bad(path.parent, f"not a saved run ({path.name} missing)")
    try:
        return read_text(path, limit, what="the file")
    except ConfigError as exc:
        raise _bad(path, exc.message) from None


def _clip(text: str, size: int) -> str:
    """``text`` on one line, at most ``size`` characters, cut at a word (or a comma) with "...", never mid-word."""
    text = " ".join(text.split())
    if len(text) <= size:
        return text
    cut = text[: size - 3]
    space = max(cut.rfind(" "), cut.rfind(","))
    return (cut[:space] if space > size // 3 else cut).rstrip(" ,") + "..."


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _numbers(v, n: int | None = None, positive: bool = False) -> bool:
    return (isinstance(v, list) and (n is None or len(v) == n) and all(_number(x) for x in v)
            and (not positive or all(x > 0 for x in v)))


def _names(v, valid) -> bool:
    return isinstance(v, list) and all(isinstance(x, str) and x in valid for x in v)


def _limits_ok(dynamics: dict) -> bool:
    pairs, fins = dynamics.get("thrust_limits", []), dynamics.get("actuator_limits", {})
    pairs_ok = isinstance(pairs, list) and all(
        isinstance(p, list) and len(p) == 2 and all(x is None or _number(x) for x in p) for p in pairs)
    return pairs_ok and isinstance(fins, dict) and all(_number(x) and x > 0 for x in fins.values())


#: summary.json: key -> (test, what it must be); every key is optional but must be right when present.
_SUMMARY = {
    "scenario": (lambda v: isinstance(v, str), "a string"),
    "status": (lambda v: v in ("ok", "failed", "interrupted"), "'ok', 'failed' or 'interrupted'"),
    "message": (lambda v: isinstance(v, str), "a string"),
    "controlled": (lambda v: _names(v, OUTPUT_NAMES), f"a list of names among {', '.join(OUTPUT_NAMES)}"),
    "integration": (lambda v: isinstance(v, dict) and all(_number(v.get(k, 0)) and v.get(k, 0) >= 0
                                                          for k in ("nfev", "steps", "wall_time_s")),
                    "a table of numbers >= 0 (nfev, steps, wall_time_s)"),
    "settings": (lambda v: isinstance(v, dict), "a table"),
    "samples": (lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 1, "a whole number >= 1"),
    "t_end": (lambda v: _number(v) and v >= 0, "a number >= 0"),
}
_SETTINGS = {
    "description": (lambda v: isinstance(v, str), "a string"),
    "actuated": (lambda v: _names(v, VELOCITY_NAMES), f"a list of names among {', '.join(VELOCITY_NAMES)}"),
    "controlled": (lambda v: _names(v, OUTPUT_NAMES), f"a list of names among {', '.join(OUTPUT_NAMES)}"),
    "control_point": (lambda v: _numbers(v, 3), "a list of 3 numbers"),
    "gain": (lambda v: _numbers(v, positive=True) and len(v) > 0, "a list of numbers > 0"),
    "current_inertial": (lambda v: (isinstance(v, list) and len(v) == 3 and all(_number(x) or isinstance(x, str)
                                                                                  for x in v))
                         or (isinstance(v, dict) and isinstance(v.get("kind"), str)),
                         "a list of 3 numbers or expressions, or a table of an ocean's kind"),
    "initial_pose": (lambda v: _numbers(v, 6), "a list of 6 numbers"),
    "document": (lambda v: isinstance(v, dict), "a table"),
    "dynamics": (lambda v: isinstance(v, dict) and _limits_ok(v), "a table (thrust_limits: a list of [min, max] "
                 "pairs of numbers or null; actuator_limits: a table of numbers > 0)"),
    "simulation": (lambda v: isinstance(v, dict) and all(_number(x) or isinstance(x, str) or x is None
                                                         for x in v.values()), "a table of numbers and strings"),
}


def _check_summary(path: Path, summary) -> None:
    if not isinstance(summary, dict):
        raise _bad(path, f"expected a JSON object, got {type(summary).__name__}")
    for table, rules, prefix in ((summary, _SUMMARY, ""), (summary.get("settings", {}), _SETTINGS, "settings.")):
        for key, (ok, what) in rules.items():
            if key in table and not ok(table[key]):
                raise _bad(path, f"{prefix}{key}: expected {what}, got {_clip(json.dumps(table[key]), 60)}")


#: Columns a dynamic run writes after the kinematic ones (NaN allowed there: commands of unactuated DOFs); the
#: REMUS 100's: velocities over ground and its actuators, actual and commanded; a run in an ocean's water: the
#: water at O and the wave elevation.
#: The columns of a run with ``simulation.attitude = "quaternion"`` (q0 .. q3, err_rot).
_QUATERNION = tuple(s.name for s in QUATERNION_SIGNALS)
_DYNAMIC_COLUMN = re.compile(r"(u|v|w|p|q|r)_cmd|tau_[XYZKMN]|thrust_[1-9][0-9]{0,2}|saturated|[uvw]_g"
                             r"|(delta_r|delta_s|n_rpm)(_cmd)?|"
                             + "|".join(GUIDANCE_NAMES + OCEAN_NAMES + _QUATERNION + NAVIGATION_NAMES + NIS_NAMES))


#: Groups of columns a run writes whole or not at all: a saved run that has one of them has them all.
_GROUPS = (tuple(f"{n}_cmd" for n in VELOCITY_NAMES), tuple(f"tau_{n}" for n in "XYZKMN"), ACTUATOR_NAMES,
           GUIDANCE_NAMES, OCEAN_NAMES[:3], _QUATERNION, NAVIGATION_NAMES)


def _check_groups(path: Path, header: list[str], settings: dict) -> None:
    """Refuse a dynamic run missing one column of a group, or a thruster its summary lists (naming the column)."""
    present = set(header)
    for group in _GROUPS:
        absent = [c for c in group if c not in present]
        if absent and len(absent) < len(group):
            raise _bad(path, f"column {absent[0]} missing (a run with {next(c for c in group if c in present)} "
                       f"has all of {', '.join(group)})")
    thrusts = sorted(int(c[7:]) for c in header if c.startswith("thrust_"))
    dynamics = settings.get("dynamics") if isinstance(settings, dict) else None
    limits = dynamics.get("thrust_limits") if isinstance(dynamics, dict) else None
    wanted = len(limits) if isinstance(limits, list) and limits else (max(thrusts) if thrusts else 0)
    if thrusts and wanted < max(thrusts):
        raise _bad(path, f"column thrust_{max(thrusts)} is not a thruster of this run (summary.json lists {wanted})")
    gaps = [k for k in range(1, wanted + 1) if k not in thrusts]
    if gaps and (thrusts or "u_cmd" in present):
        raise _bad(path, f"column thrust_{gaps[0]} missing (summary.json lists {wanted} thrusters)")


_TAU = tuple(f"tau_{n}" for n in "XYZKMN")
_CMD = tuple(f"{n}_cmd" for n in VELOCITY_NAMES)
_GROUND = ("u_g", "v_g", "w_g")


def _implied(header: list[str], settings: dict) -> list[tuple[tuple[str, ...], str]]:
    """The columns a run's kind implies, with the reason: what summary.json says the run was, and what the
    columns present say (thrusts come with the allocation's ``saturated`` flag, fins with the velocities over
    ground, a cascade through fins with ``saturated`` too)."""
    present = set(header)
    dynamics = settings.get("dynamics") if isinstance(settings, dict) else None
    controller = settings.get("controller") if isinstance(settings, dict) else None
    need: list[tuple[tuple[str, ...], str]] = []
    if isinstance(dynamics, dict):
        need.append((_TAU + _CMD, "summary.json: settings.dynamics, a run with mass"))
        count = dynamics.get("thrusters")
        if isinstance(count, int) and not isinstance(count, bool) and count > 0:
            need.append((tuple(f"thrust_{k}" for k in range(1, count + 1)) + ("saturated",),
                         f"summary.json: settings.dynamics.thrusters = {count}"))
        if isinstance(dynamics.get("actuator_limits"), dict) and dynamics["actuator_limits"]:
            need.append((_GROUND + ACTUATOR_NAMES + ("saturated",),
                         "summary.json: settings.dynamics.actuator_limits, a vehicle steered by fins"))
    if isinstance(controller, dict) and controller.get("type") == "depth-heading":
        need.append((_GROUND + _TAU + ACTUATOR_NAMES, "summary.json: a depth-heading autopilot run"))
    current = settings.get("current_inertial") if isinstance(settings, dict) else None
    if isinstance(current, dict):
        need.append((OCEAN_NAMES[:3], f"summary.json: settings.current_inertial.kind = {current.get('kind')!r}, "
                     "a run in an ocean's water"))
    if "eta_w" in present:
        need.append((OCEAN_NAMES[:3], "a run with eta_w (waves)"))
    thrusts = [c for c in header if c.startswith("thrust_")]
    if thrusts:
        need.append((_TAU + _CMD + ("saturated",), f"a run with {thrusts[0]}"))
    fins = [c for c in ACTUATOR_NAMES + _GROUND if c in present]
    if fins:
        need.append((_GROUND + _TAU + ACTUATOR_NAMES, f"a run with {fins[0]}"))
        if "u_cmd" in present:
            need.append((("saturated",), "a run with fins and u_cmd (the cascade's allocation)"))
    return need


def _check_kind(path: Path, header: list[str], settings: dict) -> None:
    """Refuse a run missing a column its kind implies (:func:`_implied`), naming the first and why."""
    present = set(header)
    for columns, why in _implied(header, settings):
        absent = [c for c in columns if c not in present]
        if absent:
            raise _bad(path, f"column {absent[0]} missing ({why})")


def _check_counts(path: Path, summary: dict, t: np.ndarray) -> None:
    """The table is the one summary.json describes: as many rows as its ``samples``, the last at ``t_end``."""
    samples, t_end = summary.get("samples"), summary.get("t_end")
    if samples is not None and samples != t.size:
        raise _bad(path, f"{t.size} row{'s' * (t.size != 1)} where summary.json says {samples} samples "
                   "(truncated or replaced?)")
    if t_end is None:
        return
    simulation = summary.get("settings", {}).get("simulation") if isinstance(summary.get("settings"), dict) else None
    sample = simulation.get("sample") if isinstance(simulation, dict) else None
    step = float(sample) if isinstance(sample, (int, float)) and _number(sample) and sample > 0 else math.inf
    gap = t_end - t[-1]
    if gap < -1e-9 * max(1.0, abs(t_end)) or gap >= step * (1 + 1e-9):
        raise _bad(path, f"last row at t = {t[-1]:g} s where summary.json says the run ended at {t_end:g} s")


def _nan_allowed(header: list[str], settings: dict) -> set[str]:
    """Columns where NaN is what the run writes: V_adr of the velocities nobody actuates (all of them without
    ``settings.actuated``); NaN anywhere else is refused."""
    actuated = settings.get("actuated") if isinstance(settings, dict) else None
    actuated = actuated if isinstance(actuated, list) else []
    nis = {c for c in NIS_NAMES if c in header}  # a navigation run's NIS: NaN in rows without that sensor's update
    return {f"{n}_cmd" for n in VELOCITY_NAMES if n not in actuated and f"{n}_cmd" in header} | nis


def _check_csv(path: Path, text: str, settings: dict | None = None) -> dict[str, np.ndarray]:
    reader = csv.reader(io.StringIO(text))
    header = next(reader, None)
    if header is None:
        raise _bad(path, "empty file (no header, no rows)")
    extra = header[len(COLUMNS):]
    if tuple(header[:len(COLUMNS)]) != COLUMNS or not all(_DYNAMIC_COLUMN.fullmatch(c) for c in extra) \
            or len(set(extra)) != len(extra):
        absent = [c for c in COLUMNS if c not in header]
        what = f"columns {', '.join(absent[:4])}{' ...' if len(absent) > 4 else ''} missing" if absent else \
            "columns not those auvtrack writes"
        raise _bad(path, f"not a saved run of auvtrack ({what})")
    settings = settings or {}
    _check_groups(path, header, settings)
    _check_kind(path, header, settings)
    nan_ok = np.array([c in _nan_allowed(header, settings) for c in header])
    rows = []
    for line, row in enumerate(reader, start=2):
        if len(row) != len(header):
            raise _bad(path, f"line {line}: {len(row)} values, expected {len(header)}")
        try:
            values = [float(v) for v in row]
        except ValueError:
            column, text = next((c, v) for c, v in zip(header, row) if not _is_float(v))
            raise _bad(path, f"line {line}: column {column} is {_clip(repr(text), 40)}, not a number") from None
        if not all(math.isfinite(v) for v in values[:len(COLUMNS)]) or any(math.isinf(v) for v in values):
            column, value = next((c, v) for c, v in zip(header, values) if math.isinf(v)
                                 or (c in COLUMNS and not math.isfinite(v)))
            raise _bad(path, f"line {line}: column {column} is {value}, not a finite number")
        bad = [c for c, v, ok in zip(header, values, nan_ok) if math.isnan(v) and not ok]
        if bad:
            raise _bad(path, f"line {line}: column {bad[0]} is NaN (not a number), where this run writes numbers")
        rows.append(values)
    if not rows:
        raise _bad(path, "no rows")
    table = np.array(rows, dtype=float)
    t = table[:, 0]
    if t[0] < 0 or np.any(np.diff(t) <= 0):
        raise _bad(path, "times t must start at 0 or later and increase from row to row")
    data = {name: table[:, i].copy() for i, name in enumerate(header)}
    if settings:  # trajectory.csv (the fine samples interpolate between its rows)
        _check_ranges(path, data, settings)
    return data


def _check_ranges(path: Path, data: dict[str, np.ndarray], settings: dict) -> None:
    """Values no run of auvtrack writes: a ``saturated`` flag other than 0 and 1, a thrust beyond its limits."""
    if "saturated" in data and not np.all(np.isin(data["saturated"], (0.0, 1.0))):
        bad = data["saturated"][~np.isin(data["saturated"], (0.0, 1.0))][0]
        raise _bad(path, f"column saturated is {bad:g}: a flag, 0 or 1")
    dynamics = settings.get("dynamics") if isinstance(settings, dict) else None
    limits = dynamics.get("thrust_limits") if isinstance(dynamics, dict) else None
    for k, pair in enumerate(limits if isinstance(limits, list) else [], start=1):
        column = data.get(f"thrust_{k}")
        if column is None or not isinstance(pair, list) or len(pair) != 2:
            continue
        lo, hi = (float(v) if v is not None else math.inf * s for v, s in zip(pair, (-1, 1)))
        slack = 1e-9 * max(1.0, abs(lo) if math.isfinite(lo) else 0.0, abs(hi) if math.isfinite(hi) else 0.0)
        outside = (column < lo - slack) | (column > hi + slack)
        if np.any(outside):
            raise _bad(path, f"column thrust_{k} is {column[outside][0]:g} N, beyond its limits "
                       f"[{lo:g}, {hi:g}] N (summary.json)")


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_saved(folder: str | Path) -> dict[str, Any]:
    """Read and check the run saved in ``folder``.

    Parameters
    ----------
    folder : path
        A folder written by ``auvtrack run``.

    Returns
    -------
    dict
        The arguments of :class:`~auvtrack.results.result.Result`: ``Result.load(folder)`` is
        ``Result(**read_saved(folder))``. Its ``at`` interpolates between the rows and the fine
        samples of ``transient.csv`` when the run wrote one (so ``plot`` redraws the run's pictures).

    Raises
    ------
    ConfigError
        The first problem found, naming the file.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise _bad(folder, "not a saved run (no such folder)" if not folder.exists() else "not a folder")
    missing = [n for n in ("trajectory.csv", "summary.json") if not (folder / n).exists()]
    if missing:
        raise _bad(folder, f"not a saved run ({', '.join(missing)} missing)")
    summary_path = folder / "summary.json"
    text = _read(summary_path, MAX_SUMMARY_BYTES)  # its own one line if it is no regular file or too large
    try:
        summary = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise _bad(summary_path, f"cannot read the saved run: not JSON ({_clip(str(exc), 80)})") from None
    try:
        plain_values(summary)
    except ConfigError as exc:
        raise _bad(summary_path, f"cannot read the saved run: {exc}") from None
    _check_summary(summary_path, summary)
    settings = summary.get("settings", {})
    data = _check_csv(folder / "trajectory.csv", _read(folder / "trajectory.csv", MAX_CSV_BYTES), settings)
    _check_counts(folder / "trajectory.csv", summary, data["t"])
    dense = None
    if (folder / FINE_FILE).is_file():  # the fine samples the run's pictures drew (transient panels)
        fine = _check_csv(folder / FINE_FILE, _read(folder / FINE_FILE, MAX_CSV_BYTES), settings)
        if set(fine) == set(data):
            dense = Interpolated({k: np.concatenate([data[k], fine[k]]) for k in data})
    integ = summary.get("integration", {})
    return dict(
        scenario=summary.get("scenario", folder.name),
        data=data,
        controlled=tuple(summary.get("controlled", ())),
        status=summary.get("status", "ok"),
        message=summary.get("message", ""),
        nfev=int(integ.get("nfev", 0)),
        steps=int(integ.get("steps", 0)),
        wall_time=float(integ.get("wall_time_s", 0.0)),
        settings=settings,
        dense=dense,
    )
