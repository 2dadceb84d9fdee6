"""The result of a run: named signals over time that describe themselves, a summary, CSV, JSON, pandas.

A :class:`Result` carries its own tuple of :class:`~auvtrack.signals.Signal`
(name, unit, frame), so a plant or a stage that adds signals adds columns
without a global list. It pickles (the integrator's dense output, which is not
data, is dropped on the way: :meth:`Result.at` then interpolates the
samples), so a batch of runs can come back from worker processes.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from auvtrack.results.saved import read_saved
from auvtrack.results.tables import COLUMNS, FINE_FILE, Interpolated, jsonable, read_csv, write_csv
from auvtrack.results.usage import (
    actuator_use,
    controlled_angles,
    cross_track,
    free_outputs,
    saturated_mask,
    thrust_use,
    vehicle_actuators,
)
from auvtrack.signals import Signal, signals_for

__all__ = ["Result", "COLUMNS", "read_csv", "write_csv", "Interpolated", "FINE_FILE"]

#: How many answers of :meth:`Result.at` a result keeps (a run's pictures ask for two or three time grids).
AT_MEMO = 4


@dataclass
class Result:
    """Named signals of one run, sampled at t = 0, DT, 2 DT, ...

    Attributes
    ----------
    scenario : str
        Scenario name.
    data : dict of str to ndarray, shape (n,)
        One array per signal. For the kinematic plant: CG pose (inertial), E
        position (inertial), the reference of E (angles on the branch nearest
        the vehicle's), CG velocities relative to the water (body axes; V_adr
        on the actuated entries), the current in body axes, and the errors
        ``eta_d - eta_E`` (angles wrapped to [-pi, pi]).
    controlled : tuple of str
        Names of the controlled outputs of E.
    status : str
        ``"ok"``, ``"failed"`` or ``"interrupted"``.
    message : str
    nfev, steps : int
        Right-hand-side evaluations and accepted steps of the integrator.
    wall_time : float
        Seconds spent integrating.
    settings : dict
        The scenario document and effective simulation settings.
    signals : tuple of Signal
        What each column of ``data`` is (unit, frame), in column order;
        derived from the names in ``data`` when not given.
    dense : callable, optional
        ``dense(times) -> dict`` from the integrator's dense output (a run
        made in this process); not pickled.
    """

    scenario: str
    data: dict[str, NDArray]
    controlled: tuple[str, ...]
    status: str = "ok"
    message: str = "completed"
    nfev: int = 0
    steps: int = 0
    wall_time: float = 0.0
    settings: dict = field(default_factory=dict)
    signals: tuple[Signal, ...] = ()
    dense: Callable[[NDArray], dict[str, NDArray]] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if not self.signals:
            self.signals = signals_for(list(self.data))
        missing = [s.name for s in self.signals if s.name not in self.data]
        if missing:
            raise ValueError(f"signals without data: {', '.join(missing)}")

    def __repr__(self) -> str:
        t = self.t if "t" in self.data else np.zeros(0)
        span = f"t = {t[0]:g} .. {t[-1]:g} s" if t.size else "no samples"
        return (f"<Result {self.scenario!r}: {self.status}, {t.size} samples, {span}, {len(self.signals)} signals, "
                f"controlled {', '.join(self.controlled) or 'none'}>")

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["dense"] = None  # a closure over the integrator's solution: not data, not picklable
        state.pop("_at_memo", None)  # what at() computed from it
        return state

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Result):
            return NotImplemented
        # wall_time is a measurement of the machine, not of the run: two equal runs differ in it.
        fields = ("scenario", "controlled", "status", "message", "nfev", "steps", "signals", "settings")
        same = all(getattr(self, f) == getattr(other, f) for f in fields)
        return same and self.data.keys() == other.data.keys() and all(
            np.array_equal(v, other.data[k], equal_nan=True) for k, v in self.data.items())

    @property
    def names(self) -> tuple[str, ...]:
        """Column names, in order."""
        return tuple(s.name for s in self.signals)

    def signal(self, name: str) -> Signal:
        """The description (unit, frame) of one column."""
        for s in self.signals:
            if s.name == name:
                return s
        raise KeyError(name)

    def __getitem__(self, name: str) -> NDArray:
        return self.data[name]

    @property
    def t(self) -> NDArray:
        return self.data["t"]

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def at(self, times: NDArray) -> dict[str, NDArray]:
        """Every column at arbitrary times within the run, shape (m,) each.

        Exact, from the integrator's dense output, for a run made in this
        process; for a run read back with :meth:`load`, interpolated linearly
        between its samples and those of ``transient.csv`` (exact at the
        times saved there, see :meth:`save_fine`). Where the dense output
        cannot be computed (a singular reference the solver stepped over), the
        samples interpolated.
        """
        times = np.clip(np.asarray(times, dtype=float), self.t[0], self.t[-1])
        if self.dense is None:
            return {name: np.interp(times, self.t, values) for name, values in self.data.items()}
        # The pictures, the report and transient.csv ask for the same fine samples: each evaluates the whole
        # closed loop at every time, so the last few answers are kept (copies handed out: they stay as computed).
        memo = self.__dict__.setdefault("_at_memo", {})
        key = times.tobytes()
        if key not in memo:
            try:
                memo[key] = self.dense(times)
            except (ArithmeticError, ValueError):  # a time where the signals cannot be computed (a singular
                # reference between two samples the solver stepped over): the samples, interpolated
                memo[key] = {name: np.interp(times, self.t, values) for name, values in self.data.items()}
            while len(memo) > AT_MEMO:
                memo.pop(next(iter(memo)))
        return {name: values.copy() for name, values in memo[key].items()}

    def columns(self, names: Iterable[str]) -> NDArray:
        """Stack some columns: shape (n, len(names))."""
        return np.column_stack([self.data[n] for n in names])

    # ----------------------------------------------------------- metrics
    def metrics(self) -> dict:
        """Error metrics of E: final value and maximum over the last 90 % of the run.

        Position: Euclidean norm over the controlled position components, m.
        Angles: absolute error of each controlled angle, rad; a quaternion run also the error's rotation
        angle (``rotation_error_rad``, the ``err_rot`` column). Empty for a
        setpoint run, which has no E (its numbers: :meth:`manoeuvre`).
        """
        t = self.t
        if t.size == 0 or self.setpoints():
            return {}
        tail = t >= 0.1 * t[-1]
        out: dict = {}
        pos = [n for n in self.controlled if n in ("x", "y", "z")]
        if pos:
            norm = np.linalg.norm(self.columns([f"err_{n}" for n in pos]), axis=1)
            out["position_error_m"] = {
                "components": pos,
                "final": float(norm[-1]),
                "max_last_90pct": float(norm[tail].max()),
            }
        for n in self.controlled:
            if n in ("phi", "theta", "psi"):
                e = np.abs(self.data[f"err_{n}"])
                out[f"{n}_error_rad"] = {"final": float(e[-1]), "max_last_90pct": float(e[tail].max())}
        if "err_rot" in self.data and any(n in ("phi", "theta", "psi") for n in self.controlled):  # quaternion runs
            e = self.data["err_rot"]
            out["rotation_error_rad"] = {"final": float(e[-1]), "max_last_90pct": float(e[tail].max())}
        return out

    def summary(self) -> dict:
        """Everything ``summary.json`` holds."""
        return {
            "scenario": self.scenario,
            "status": self.status,
            "message": self.message,
            "t_end": float(self.t[-1]) if self.t.size else 0.0,
            "samples": int(self.t.size),
            "controlled": list(self.controlled),
            "integration": {"nfev": self.nfev, "steps": self.steps, "wall_time_s": self.wall_time},
            "metrics": self.metrics(),
            **({"cross_track": self._cross_track_table()} if self._cross_track_table() else {}),
            **({"attitude": self.attitude()} if self.attitude() else {}),
            **({"free": self.free()} if self.free() else {}),
            **({"thrust": self.thrust()} if self.thrust() else {}),
            **({"manoeuvre": self.manoeuvre()} if self.manoeuvre() else {}),
            **({"path_following": self.path_following()} if self.path_following() else {}),
            **({"actuators": self.actuators()} if self.actuators() else {}),
            **({"navigation": self.navigation()} if "x_hat" in self.data else {}),
            "settings": self.settings,
        }

    def navigation(self) -> dict:
        """Navigation error, biases, NEES and NIS of a run whose controller read an estimate
        (:func:`auvtrack.navigation.outcomes.navigation_summary`); empty otherwise."""
        from auvtrack.navigation.outcomes import navigation_summary

        return navigation_summary(self.t, self.data)

    def thrust(self) -> dict:
        """Thruster use of a dynamic run (:func:`auvtrack.results.usage.thrust_use`); empty for a kinematic run.

        Each thruster's peak in N (``peak_N``) and as a fraction of its limit
        (1 = at a limit), the time saturated; for a dynamic run without
        thrusters (an ideal vehicle), what that means and the peak tau.
        """
        return thrust_use(self.t, self.data, self.settings if isinstance(self.settings, dict) else {})

    def cross_track(self) -> NDArray | None:
        """Cross-track error of E, m, shape (n,) (:func:`auvtrack.results.usage.cross_track`); None without a path."""
        return None if self.setpoints() else cross_track(self.t, self.data, self.controlled)

    def attitude(self) -> dict:
        """The controlled angles, deg (:func:`auvtrack.results.usage.controlled_angles`); empty for a setpoint run."""
        return {} if self.setpoints() else controlled_angles(self.t, self.data, self.controlled)

    def free(self) -> dict:
        """The angles nobody controls (:func:`auvtrack.results.usage.free_outputs`); empty for a setpoint run."""
        return {} if self.setpoints() else free_outputs(self.t, self.data, self.controlled)

    def _cross_track_table(self) -> dict:
        ct = self.cross_track()
        if ct is None:
            return {}
        tail = self.t >= 0.1 * self.t[-1]
        return {"final_m": float(ct[-1]), "max_last_90pct_m": float(ct[tail].max())}

    def time_where(self, mask: NDArray) -> float:
        """Seconds during which ``mask`` (n,) holds, each sample's value held until the next sample.

        At most the run's duration (the last sample starts no interval).
        """
        from auvtrack.autopilots.manoeuvre import time_where

        return time_where(self.t, mask)

    def manoeuvre(self) -> dict:
        """A setpoint run's change of depth and heading: settling, overshoot, fin activity (:mod:`.manoeuvre`).

        Empty unless the run's controller has setpoints (``settings.controller``).
        """
        ctl = self.setpoints()
        if not ctl or self.t.size < 2 or ctl.get("type") == "path-following":
            return {}
        if ctl.get("type") == "manoeuvre":  # the ITTC measures of a turning circle or a zigzag
            from auvtrack.guidance.outcomes import manoeuvre_measures

            return manoeuvre_measures(self.data, ctl)
        from auvtrack.autopilots.manoeuvre import manoeuvre_metrics

        return manoeuvre_metrics(self.data, float(ctl["depth_m"]), math.radians(float(ctl["heading_deg"])))

    def setpoints(self) -> dict:
        """``settings.controller`` of a run of the autopilots (depth-heading: depth_m, heading_deg, ...;
        path-following, manoeuvre: their ``type``); empty otherwise."""
        ctl = self.settings.get("controller") if isinstance(self.settings, dict) else None
        guided = isinstance(ctl, dict) and ctl.get("type") in ("path-following", "manoeuvre")
        return ctl if isinstance(ctl, dict) and ("depth_m" in ctl or guided) else {}

    def path_following(self) -> dict:
        """A path-following run's track errors per leg (:func:`auvtrack.guidance.outcomes.leg_table`)."""
        ctl = self.setpoints()
        if ctl.get("type") != "path-following" or "leg" not in self.data or self.t.size < 2:
            return {}
        from auvtrack.guidance.outcomes import leg_table

        return {"law": ctl.get("law"), "legs": leg_table(self.data, ctl)}
    def actuator_limits(self) -> dict[str, float]:
        """``{"delta_r": rad, "delta_s": rad, "n_rpm": rpm}`` of a fin vehicle: the summary's, else the published.

        The limits of the vehicle the settings name, from its built-in model, stand in for a run whose
        settings do not give them.
        """
        given = self.settings.get("dynamics", {}).get("actuator_limits") if isinstance(self.settings, dict) else None
        limits = vehicle_actuators(self.settings if isinstance(self.settings, dict) else {})[0]
        if isinstance(given, dict):
            limits.update({k: float(v) for k, v in given.items() if k in limits})
        return limits

    def at_limit(self, name: str) -> NDArray:
        """Mask (n,) of the samples at which actuator ``name`` is commanded to its limit (within 1e-9 of it)."""
        from auvtrack.autopilots.manoeuvre import at_limit

        command = self.data[f"{name}_cmd"] if f"{name}_cmd" in self.data else self.data[name]
        return at_limit(command, self.actuator_limits()[name])

    def saturated(self, name: str) -> NDArray:
        """Mask (n,) of the samples at which actuator ``name`` got less than asked for (:func:`.saturated_mask`)."""
        return saturated_mask(self.data, self.settings if isinstance(self.settings, dict) else {}, name,
                              self.actuator_limits()[name])

    def actuators(self) -> dict:
        """Fin and propeller use of a fin vehicle's run (:func:`auvtrack.results.usage.actuator_use`).

        Peaks as fractions of the limits, the time each was saturated (asked
        for more than its limit) and the time at its limit. Empty without the
        ``delta_r`` column.
        """
        return actuator_use(self.t, self.data, self.settings if isinstance(self.settings, dict) else {},
                            self.actuator_limits())

    # ------------------------------------------------------------ export
    def to_csv(self, path: str | Path) -> None:
        """Write ``trajectory.csv``: header then one row per sample.

        Floats are written with ``repr`` (shortest round-trip), so they read
        back bit for bit.
        """
        write_csv(path, self.data, self.names)

    def save_fine(self, path: str | Path, times: NDArray) -> None:
        """Write every column at ``times`` (s, shape (m,)) to ``path``, in the format of ``trajectory.csv``.

        :meth:`load` reads this file back as ``transient.csv``, so that
        pictures re-made from the files draw the same fine samples as the
        run's own.
        """
        write_csv(path, self.at(times), self.names)

    @classmethod
    def from_csv(cls, path: str | Path, scenario: str | None = None, controlled: Iterable[str] = ()) -> Result:
        """Read a ``trajectory.csv`` written by :meth:`to_csv`: the data bit for bit, no summary.

        Parameters
        ----------
        path : path
        scenario : str, optional
            Its name (default: the name of the folder holding the file).
        controlled : iterable of str
            The controlled outputs of E, for :meth:`metrics`.
        """
        path = Path(path)
        return cls(scenario=scenario or path.parent.name, data=read_csv(path), controlled=tuple(controlled),
                   message="read from a file")

    def to_pandas(self):
        """The signals as a :class:`pandas.DataFrame`, one column per signal, one row per sample.

        ``df.attrs`` holds ``units`` and ``frames`` (dicts by column) and the
        scenario name, as python-control's ``to_pandas`` gives a response's
        signals.
        """
        import pandas as pd

        df = pd.DataFrame({name: self.data[name] for name in self.names})
        df.attrs["scenario"] = self.scenario
        df.attrs["units"] = {s.name: s.unit for s in self.signals}
        df.attrs["frames"] = {s.name: s.frame for s in self.signals}
        return df

    def to_json(self, path: str | Path) -> None:
        """Write ``summary.json``."""
        Path(path).write_text(json.dumps(jsonable(self.summary()), indent=2) + "\n", encoding="utf-8")

    @classmethod
    def load(cls, folder: str | Path) -> Result:
        """Read back and check a run saved in ``folder`` (see :func:`auvtrack.results.saved.read_saved`)."""
        return cls(**read_saved(folder))
