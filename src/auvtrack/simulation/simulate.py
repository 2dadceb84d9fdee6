"""Run a scenario: the integration core (:func:`auvtrack.simulation.core.solve`), then the summary step.

:func:`simulate` = build the closed loop, :func:`~auvtrack.simulation.core.solve` it
(arrays in, arrays out), :func:`summarize` it (signals, settings, status).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from auvtrack.errors import EvaluationError, SimulationFailed
from auvtrack.kinematics.actuation import OUTPUT_NAMES
from auvtrack.results.result import Result
from auvtrack.scenario.fin_base import FinScenario
from auvtrack.scenario.reader import Scenario
from auvtrack.simulation.budget import check_work, effective_max_step
from auvtrack.simulation.core import Trajectory, sample_times, solve
from auvtrack.simulation.interrupts import checkpoint, consume
from auvtrack.simulation.loop import ClosedLoop

__all__ = ["simulate", "summarize", "sample_times"]


def simulate(scenario: Scenario | FinScenario, *, progress: Callable[[float], None] | None = None) -> Result:
    """Simulate a scenario.

    Parameters
    ----------
    scenario : Scenario
    progress : callable, optional
        Called with the simulated time after each integrator step.

    Returns
    -------
    Result
        Sampled at ``scenario.simulation.sample`` up to the end of the run
        (``t_final``, or the time of failure or interruption).
    """
    loop = scenario.closed_loop()
    sim = scenario.simulation
    check_work(scenario)
    max_step = effective_max_step(scenario)
    start = time.perf_counter()
    x0 = loop.initial_state(scenario.initial_pose)
    f = _Guarded(loop, scenario)
    options: dict[str, Any] = dict(method=sim.method, rtol=sim.rtol, atol=sim.atol, max_steps=sim.max_steps,
                                   max_step=max_step,
                                   progress=progress, stops=getattr(loop.plant, "stops", ()))
    if loop.driver == "held":  # a stage (the setpoint autopilot) holds its output: RK4 under the hold
        from auvtrack.simulation.held import solve_held

        trajectory = solve_held(loop, x0, sim.t_final, sim.sample, max_wall_time=sim.max_wall_time, **options)
    elif loop.driver == "sampled":  # the cascade's chain held at controller.rate: a solver per interval
        from auvtrack.simulation.sampled import solve_sampled

        trajectory = solve_sampled(loop, x0, sim.t_final, sim.sample, max_wall_time=sim.max_wall_time, **options)
    elif loop.driver == "navigated":  # the controller on the navigation filter's estimate, at the IMU's samples
        from auvtrack.navigation.in_loop import solve_navigated

        trajectory = solve_navigated(loop, x0, sim.t_final, sim.sample, max_wall_time=sim.max_wall_time, **options)
    else:
        trajectory = solve(f, x0, sim.t_final, sim.sample, max_wall_time=sim.max_wall_time, **options)
    if trajectory.status == "interrupted":
        consume()  # acted on: what was computed is sampled whole
    return summarize(scenario, loop, trajectory, max_step, deadline=start + sim.max_wall_time)


def summarize(scenario: Scenario | FinScenario, loop: ClosedLoop, trajectory: Trajectory,
              max_step: float, deadline: float = math.inf) -> Result:
    """The summary step: signals at the samples, settings and status, as a :class:`Result`.

    Parameters
    ----------
    scenario : Scenario
        What was run.
    loop : ClosedLoop
        Its closed loop (the parts that compute the signals).
    trajectory : Trajectory
        What :func:`auvtrack.simulation.core.solve` returned for it.
    max_step : float
        The largest step the integrator was allowed, s (for the summary).
    deadline : float
        ``time.perf_counter()`` after which sampling stops (the wall-time budget).

    Rows that cannot be computed (a value not finite), or that the budget or a
    Ctrl-C leaves no time for, are cut, and the status says so.
    """
    if isinstance(scenario, Scenario) and scenario.dynamics is None:
        assert isinstance(loop, ClosedLoop)
        data, problem = _sample(scenario, loop, trajectory.t, trajectory.dense, deadline)
    else:  # the dynamic cascade and the setpoint loops sample their own states (zero-order hold)
        data, problem = _outputs(loop, trajectory.t, trajectory.states)
    status, message = trajectory.status, trajectory.message
    if problem is not None and status != "interrupted":
        status, message = problem
    dense = trajectory.dense
    return Result(
        scenario=scenario.name,
        data=data,
        controlled=tuple(scenario.controlled),
        status=status,
        message=message,
        nfev=trajectory.nfev,
        steps=trajectory.steps,
        wall_time=trajectory.wall_time,
        settings=scenario.summary_settings(max_step),
        signals=loop.signals,
        dense=lambda times: loop.outputs(times, dense(times).T),
    )


class _Guarded:
    """The closed loop's ``f(t, x)``, ending the run where the reference, its derivatives or the current fail.

    A reference or current that is valid at the checked times can still become
    complex, infinite or undefined later (``(abs(t-3)-0.5)**0.5``, a line through
    its look-at point): the run then ends as failed at that time (SimulationFailed,
    with the integration so far kept), naming what failed.
    """

    def __init__(self, loop: ClosedLoop, scenario: Scenario | FinScenario):
        self.loop, self.scenario = loop, scenario

    def __call__(self, t: float, x: np.ndarray) -> list[float]:
        try:
            dx = self.loop(t, x)
        except SimulationFailed:
            raise
        except (ArithmeticError, ValueError, TypeError) as exc:
            raise SimulationFailed(blame(self.scenario, t) or f"evaluation failed at t = {t:.6g} s: {exc}") from None
        if not math.isfinite(sum(dx)):
            raise SimulationFailed(blame(self.scenario, t) or f"the pose's rate is not finite at t = {t:.6g} s")
        return dx


def _finite(v) -> bool:
    return isinstance(v, (float, int, np.floating)) and math.isfinite(v)


def blame(scenario: Scenario | FinScenario, t: float) -> str | None:
    """What is undefined, complex or not finite at time ``t``: the reference, its rates, or the current."""
    try:
        eta, deta = scenario.reference(t) if hasattr(scenario, "reference") else ((), ())  # none for an autopilot
    except EvaluationError as exc:  # an expression: its message names the key
        return str(exc)
    except (ArithmeticError, ValueError, TypeError) as exc:
        return f"reference cannot be evaluated at t = {t:.6g} s: {exc}"
    for i, v in enumerate(tuple(eta) + tuple(deta)):
        if not _finite(v):
            return f"reference: {'value' if i < 6 else 'rate'} of {OUTPUT_NAMES[i % 6]} is not finite at t = {t:.6g} s"
    try:
        current = scenario.current(t)
    except EvaluationError as exc:
        return str(exc)
    except (ArithmeticError, ValueError, TypeError) as exc:
        return f"current cannot be evaluated at t = {t:.6g} s: {exc}"
    if not all(_finite(c) for c in current):
        return f"current.velocity: not finite at t = {t:.6g} s"
    return None


_BLOCK = 2000  #: rows sampled between two checks for Ctrl-C


def _sample(scenario: Scenario, loop: ClosedLoop, t: np.ndarray, dense, deadline: float):
    """``(data, problem)``: the signals at times ``t``, cut before the first row that cannot be computed.

    ``problem`` is None, or ``(status, message)`` when rows were cut: "failed"
    at a row with a value that is not finite or once the wall-time budget
    (shared with the integration) is spent, "interrupted" on Ctrl-C or SIGTERM
    (both checked between blocks of rows).
    """
    parts, problem = [], None
    try:
        for start in range(0, t.size, _BLOCK):
            if start:
                checkpoint()
                if time.perf_counter() > deadline:
                    problem = ("failed", f"time budget reached while sampling: rows after t = {t[start - 1]:.6g} s "
                               "not computed (raise simulation.max_wall_time)")
                    break
            block = t[start:start + _BLOCK]
            try:
                data = _finite_rows(_signals(loop, block, dense))
            except (ArithmeticError, ValueError, TypeError):
                data = None
            if data is None or data["t"].size < block.size:  # find the first row that fails
                data = _rows_until_failure(loop, block, dense)
                bad = block[data["t"].size] if data["t"].size < block.size else block[-1]
                problem = ("failed", blame(scenario, float(bad))
                           or f"the signals cannot be computed at t = {bad:.6g} s")
                parts.append(data)
                break
            parts.append(data)
    except KeyboardInterrupt as exc:
        consume()
        name = str(exc.args[0]) if exc.args else "the user"
        problem = ("interrupted", f"interrupted by {name} while sampling, after t = {parts[-1]['t'][-1]:.6g} s")
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}, problem


_STATE_BLOCK = 500  #: rows of a loop sampled from its own states between two checks for Ctrl-C (about 30 ms)


def _outputs(loop: ClosedLoop, t: np.ndarray, states: np.ndarray):
    """``(data, problem)``: the signals of a loop that samples its own states, in blocks of rows with a check
    for Ctrl-C between them (20,001 rows of a dynamic run take 1.3 s); cut there, "interrupted"."""
    parts, problem = [], None
    try:
        for start in range(0, t.size, _STATE_BLOCK):
            if start:
                checkpoint()
            parts.append(loop.outputs(t[start:start + _STATE_BLOCK], states[start:start + _STATE_BLOCK]))
    except KeyboardInterrupt as exc:
        consume()
        name = str(exc.args[0]) if exc.args else "the user"
        problem = ("interrupted", f"interrupted by {name} while sampling, after t = {parts[-1]['t'][-1]:.6g} s")
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}, problem


def _signals(loop: ClosedLoop, t: np.ndarray, dense) -> dict:
    with np.errstate(all="ignore"):  # a value that is not finite is found and reported, not warned about
        return loop.outputs(t, dense(t).T)


def _finite_rows(data: dict) -> dict:
    """The rows before the first one holding a value that is not finite."""
    bad = ~np.all(np.isfinite(np.column_stack(list(data.values()))), axis=1)
    if not bad.any():
        return data
    n = int(np.argmax(bad))
    return {k: v[:n] for k, v in data.items()}


def _rows_until_failure(loop: ClosedLoop, t: np.ndarray, dense) -> dict:
    rows = []
    for ti in t:
        try:
            row = _finite_rows(_signals(loop, np.array([ti]), dense))
        except (ArithmeticError, ValueError, TypeError):
            break
        if row["t"].size == 0:
            break
        rows.append(row)
    if not rows:  # not even the first row: its columns, with no row (the outputs are made for one or more)
        try:
            first = _signals(loop, t[:1], dense)
        except (ArithmeticError, ValueError, TypeError):
            first = {"t": t[:1], **{s.name: np.zeros(1) for s in loop.signals}}
        return {k: v[:0] for k, v in first.items()}
    return {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}
