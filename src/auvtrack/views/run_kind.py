"""What a run's tracking error is made of, read from the run itself: the choice behind ``errors.png``.

A run of the kinematic law started off its reference converges: the initial
error decays at the rate of its slowest loop and settles at a floor, the
integrator's tolerance or a steady error. A run started on its reference
(``exercise3-dynamic``) has nothing to converge: its error is what the run
makes while following, the integrator's tolerance when it stays below it. A run
whose error does not decay (``remus100-helix``, ``remus100-survey``) has a
steady error, periodic or varying along the path. :func:`error_story` tells
these apart from the samples and the settings, and gives the time windows the
pictures draw (from the slowest loop of the cascade, and from when the error
reaches its floor), so that :mod:`auvtrack.views.error_panels` chooses its
panels and says in the figure what the error is made of.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvtrack.results.result import Result
from auvtrack.results.usage import vehicle_actuators
from auvtrack.signals import ANGLES, POSITIONS

__all__ = ["ErrorStory", "error_story", "slowest_loop", "error_groups", "transient_end", "convergence_end",
           "steady_start", "picture_times", "FINE_SAMPLES"]

#: Samples of each fine panel (transient and convergence), saved in transient.csv.
FINE_SAMPLES = 600
#: A norm within this factor of the integrator's tolerance level is the integrator's, not the law's.
TOLERANCE_FACTOR = 10.0


def error_groups(result: Result) -> list[tuple[str, list[str], str]]:
    """``(label, controlled names, unit)`` of the position and angle errors of E the run controls."""
    pos = [n for n in result.controlled if n in POSITIONS]
    ang = [n for n in result.controlled if n in ANGLES]
    return [(label, names, unit) for label, names, unit in (("position", pos, "m"), ("angle", ang, "rad")) if names]


def _numbers(value) -> list[float]:
    values = value if isinstance(value, (list, tuple)) else [value]
    return [float(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)
            and math.isfinite(v) and v > 0]


def slowest_loop(result: Result) -> tuple[float, float, str]:
    """``(sum of the cascade's time constants, the slowest one, what it is)``, s, s, text.

    The loops of the cascade, each a first-order lag: the kinematic law
    (1/lambda), the velocity loop (1/K_v), the controller's sample period, the
    thrusters' lags (``time_constant``) and the fins' and propeller's lags of a
    fin vehicle. Their sum is about how long the whole cascade takes to follow.
    """
    settings = result.settings if isinstance(result.settings, dict) else {}
    loops: list[tuple[float, str]] = []
    gains = _numbers(settings.get("gain") or [])
    if gains:
        loops.append((1.0 / min(gains), f"the kinematic law, λ = {min(gains):g} 1/s"))
    raw = settings.get("dynamics")
    dyn = raw if isinstance(raw, dict) else {}
    kv = _numbers(dyn.get("velocity_gain") or [])
    if kv:
        loops.append((1.0 / min(kv), f"the velocity loop, K_v = {min(kv):g} 1/s"))
    rate = _numbers(dyn.get("rate_hz"))
    if rate:
        loops.append((1.0 / rate[0], f"the controller's sample period, {1 / rate[0]:g} s"))
    vehicle = (settings.get("document") or {}).get("vehicle") if isinstance(settings.get("document"), dict) else None
    thrusters = vehicle.get("thruster") if isinstance(vehicle, dict) else None
    lags = [v for t in thrusters for v in _numbers(t.get("time_constant"))] if isinstance(thrusters, list) \
        and all(isinstance(t, dict) for t in thrusters) else []
    if lags:
        loops.append((max(lags), f"the thrusters' lag, {max(lags):g} s"))
    if "delta_r" in result.data:
        fin_lags = vehicle_actuators(settings)[1]
        if fin_lags:
            loops.append((max(fin_lags.values()), "the propeller's lag"))
    if not loops:
        return 1.0, 1.0, "no gain given"
    tau, what = max(loops)
    return float(sum(t for t, _ in loops)), float(tau), what


def _norm(result: Result, names: list[str], data: dict | None = None) -> NDArray:
    data = result.data if data is None else data
    return np.linalg.norm(np.column_stack([data[f"err_{n}"] for n in names]), axis=1)


def tolerance_level(result: Result, label: str) -> float:
    """The error the integrator's tolerance allows in one group, its unit: ``atol + rtol * scale``.

    ``scale`` is the largest magnitude of the positions of E over the run (m),
    or 1 rad for the angles (their errors are wrapped: an angle that has turned
    many times does not loosen them).
    """
    sim = result.settings.get("simulation", {}) if isinstance(result.settings, dict) else {}
    rtol, atol = sim.get("rtol"), sim.get("atol")
    if not isinstance(rtol, (int, float)) or not isinstance(atol, (int, float)):
        return 0.0
    if label != "position" or not result.t.size:
        return float(atol + rtol)
    scale = max(float(np.abs(result[c]).max()) for c in ("xe", "ye", "ze"))
    return float(atol + rtol * max(scale, 1.0))


def _period(t: NDArray, y: NDArray) -> float | None:
    """The period of ``y`` (s) when it repeats: the fundamental of its autocorrelation.

    ``y`` is one signal, shape (n,), or several components, shape (n, k), whose
    autocorrelations are summed (the components of an error, not its norm: the
    norm of a turning error repeats every half turn). The period is the
    shortest lag, after the first dip below zero, whose correlation (above 0.5)
    is within 0.1 of the best there: a sub-period that correlates less than its
    multiples is not the fundamental.
    """
    if t.size < 16:
        return None
    dt = float(np.median(np.diff(t)))
    y = np.asarray(y, dtype=float).reshape(t.size, -1)
    y = y - y.mean(axis=0)
    if not np.any(y):
        return None
    spectrum = np.fft.rfft(y, 2 * t.size, axis=0)
    corr = np.fft.irfft(spectrum * np.conj(spectrum), axis=0)[: t.size].sum(axis=1)
    corr = corr / corr[0] * t.size / (t.size - np.arange(t.size))
    usable = corr[: int(0.6 * t.size)]
    below = np.nonzero(usable < 0)[0]
    if not below.size or below[0] + 2 >= usable.size:
        return None
    inner = usable[below[0]:]
    peaks = below[0] + 1 + np.nonzero((inner[1:-1] >= inner[:-2]) & (inner[1:-1] >= inner[2:]))[0]
    peaks = peaks[usable[peaks] > 0.5] if peaks.size else peaks
    if not peaks.size:
        return None
    best = float(usable[peaks].max())
    return float(peaks[np.nonzero(usable[peaks] >= best - 0.1)[0][0]] * dt)


@dataclass(frozen=True)
class ErrorStory:
    """What the tracking error of E is made of, and the windows to draw it in.

    Attributes
    ----------
    kind : str
        ``"converging"`` (an initial error decays), ``"tolerance"`` (started on
        the reference; what remains is the integrator's) or ``"steady"`` (a
        steady error of the closed loop that does not decay).
    tau, tau_slowest : float
        The cascade's time constants summed, and the slowest of them, s.
    slowest : str
        What the slowest loop is.
    transient_end, convergence_end : float
        Ends of the linear transient panel and of the log convergence panel, s.
    e0, floor, late_min, late_max : float
        The main group's error norm at t = 0, its median over the second half
        of the run, and its extremes there (the group's unit).
    tolerance : float
        The error the integrator's tolerance allows (:func:`tolerance_level`).
    period : float or None
        The period of a steady error that repeats, s.
    label, unit : str
        The main group (``"position"``, ``"m"`` or ``"angle"``, ``"rad"``).
    """

    kind: str
    tau: float
    tau_slowest: float
    slowest: str
    transient_end: float
    convergence_end: float
    e0: float
    floor: float
    late_min: float
    late_max: float
    tolerance: float
    period: float | None
    label: str
    unit: str
    others: str = ""

    def caption(self) -> str:
        """One line for the figure: what the error is made of."""
        return self._main() + (f"; {self.others}" if self.others else "")

    def _main(self) -> str:
        u = self.unit
        tol = f"the integrator's tolerance (atol + rtol·|η| ≈ {self.tolerance:.0e} {u})"
        order = f"the order of {tol}: within {TOLERANCE_FACTOR:g} times it, the integrator's error, not a control error"
        if self.kind == "converging":
            if self.floor <= TOLERANCE_FACTOR * self.tolerance:
                after = f"then it stays at {order}"
            elif self.late_max <= 1.5 * self.late_min:
                after = f"it settles at a steady error of {self.floor:.2g} {u}"
            else:
                after = (f"over the second half of the run it stays between {self.late_min:.2g} and "
                         f"{self.late_max:.2g} {u}")
            return (f"the initial error {self.e0:.2g} {u} decays (slowest loop: {self.slowest}); {after}")
        if self.kind == "tolerance":
            return (f"E starts on its reference: nothing converges; the {self.late_max:.2g} {u} left is {order}")
        shape = f"periodic, period ≈ {self.period:.3g} s" if self.period else "varying along the path"
        k, shown = (1e3, f"m{u}") if self.late_max < 1.0 else (1.0, u)
        return (f"E starts on or near its reference and its error does not decay: a steady error of the closed "
                f"loop, {k * self.late_min:.2g} to {k * self.late_max:.2g} {shown}, {shape}; far above {tol}")


def error_story(result: Result) -> ErrorStory | None:
    """Classify the tracking error of ``result`` (None: no controlled output, or fewer than two samples)."""
    groups = error_groups(result)
    t = result.t
    if not groups or t.size < 2:
        return None
    label, names, unit = groups[0]
    norm = _norm(result, names)
    tau, slowest_tau, what = slowest_loop(result)
    end = float(t[-1])
    late = t >= t[0] + 0.5 * (end - t[0])
    floor, lo, hi = float(np.median(norm[late])), float(norm[late].min()), float(norm[late].max())
    tol = tolerance_level(result, label)
    e0 = float(norm[0])
    transient = min(end, 8.0 * tau)
    if e0 > 3.0 * hi and e0 > TOLERANCE_FACTOR * tol:
        kind = "converging"
        # settled: below twice the largest noise of the second half (a floor of the integrator's), or within 1 %
        # of the step of a steady error
        threshold = 2.0 * hi if floor <= TOLERANCE_FACTOR * tol else floor + 0.01 * (e0 - floor)
        above = np.nonzero(norm > threshold)[0]
        reached = float(t[min(above[-1] + 1, t.size - 1)]) if above.size else float(t[0])
        convergence = min(end, max(1.3 * reached, 3.0 * tau))
    else:
        kind = "tolerance" if hi <= TOLERANCE_FACTOR * tol else "steady"
        convergence = end
    # the period of the error components after the transient (at most half the run: enough turns to correlate)
    after = t >= t[0] + min(transient, 0.5 * (end - t[0]))
    components = np.column_stack([result.data[f"err_{n}"] for n in names])
    period = _period(t[after], components[after]) if kind == "steady" else None
    others = []
    for other, names_o, unit_o in groups[1:]:
        norm_o = _norm(result, names_o)[late]
        tol_o = tolerance_level(result, other)
        if norm_o.max() <= TOLERANCE_FACTOR * tol_o:
            others.append(f"the {other} error: of the order of the integrator's tolerance")
        else:
            others.append(f"the {other} error: {norm_o.min():.2g} to {norm_o.max():.2g} {unit_o} over the second "
                          "half: it does not decay")
    return ErrorStory(kind, tau, slowest_tau, what, transient, convergence, e0, floor, lo, hi, tol, period, label,
                      unit, "; ".join(others))


def transient_end(result: Result) -> float:
    """End of the transient panels: 8 times the cascade's time constants, or the run if shorter, s."""
    story = error_story(result)
    if story is not None:
        return story.transient_end
    tau = slowest_loop(result)[0]
    return float(min(result.t[-1], 8.0 * tau)) if result.t.size > 1 else 1.0


def convergence_end(result: Result) -> float:
    """End of the log-scale convergence panel: 1.3 times when the error reaches its floor, s."""
    story = error_story(result)
    return story.convergence_end if story is not None else float(result.t[-1]) if result.t.size else 0.0


def steady_start(result: Result) -> float:
    """Start of the steady motion that sets default y ranges: the transient's end, at most half the run, s."""
    return min(transient_end(result), 0.5 * float(result.t[-1]))


def picture_times(result: Result) -> NDArray:
    """Times of the fine samples the pictures draw (transient and convergence panels), s, shape (m,)."""
    if result.t.size < 2:
        return np.asarray(result.t, dtype=float)
    story = error_story(result)
    # only a converging error has a fine convergence panel; the others draw the whole run from its samples
    parts = [np.linspace(0.0, transient_end(result), FINE_SAMPLES)]
    if story is not None and story.kind == "converging":
        parts.append(np.linspace(0.0, story.convergence_end, FINE_SAMPLES))
    return np.unique(np.concatenate(parts))
