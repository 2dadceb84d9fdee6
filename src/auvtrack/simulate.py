"""Run a scenario: the integration core (:func:`auvtrack.core.solve`), then the summary step.

:func:`simulate` = build the closed loop, :func:`~auvtrack.core.solve` it
(arrays in, arrays out), :func:`summarize` it (signals, settings, status).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .actuation import OUTPUT_NAMES, VELOCITY_NAMES
from .core import Trajectory, sample_times, solve
from .errors import ConfigError
from .loop import ClosedLoop
from .result import Result
from .scenario import Scenario

__all__ = ["simulate", "summarize", "sample_times"]


def simulate(scenario: Scenario, *, progress: Callable[[float], None] | None = None) -> Result:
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
    fastest = max(scenario.gain + (scenario.dynamics.velocity_gain if scenario.dynamics is not None else ()))
    max_step = sim.max_step if sim.max_step is not None else 1.0 / fastest
    if sim.t_final / max_step > sim.max_steps:
        raise ConfigError("simulation", f"t_final / max_step = {sim.t_final / max_step:.3g} steps exceeds max_steps = "
                          f"{sim.max_steps} (max_step is 1 / max(gain) unless set): shorten the run or lower the gain")
    x0 = loop.initial_state(scenario.initial_pose)
    if scenario.dynamics is not None and scenario.dynamics.rate:
        from .dynamic_loop import SampledLoop, solve_sampled

        assert isinstance(loop, SampledLoop)
        trajectory = solve_sampled(loop, x0, sim.t_final, sim.sample, method=sim.method, rtol=sim.rtol, atol=sim.atol,
                                   max_steps=sim.max_steps, max_step=max_step, progress=progress)
    else:
        trajectory = solve(loop, x0, sim.t_final, sim.sample, method=sim.method, rtol=sim.rtol, atol=sim.atol,
                           max_steps=sim.max_steps, max_step=max_step, progress=progress)
    return summarize(scenario, loop, trajectory, max_step)


def summarize(scenario: Scenario, loop: ClosedLoop, trajectory: Trajectory, max_step: float) -> Result:
    """The summary step: signals at the samples, settings and status, as a :class:`Result`.

    Parameters
    ----------
    scenario : Scenario
        What was run.
    loop : ClosedLoop
        Its closed loop (the parts that compute the signals).
    trajectory : Trajectory
        What :func:`auvtrack.core.solve` returned for it.
    max_step : float
        The largest step the integrator was allowed, s (for the summary).
    """
    sim = scenario.simulation
    data = loop.outputs(trajectory.t, trajectory.states)
    act = scenario.actuation
    settings: dict[str, Any] = {
        "description": scenario.description,
        "actuated": [n for n, a in zip(VELOCITY_NAMES, act.ha) if a],
        "controlled": [n for n, c in zip(OUTPUT_NAMES, act.he) if c],
        "control_point": list(act.control_point),
        "gain": list(scenario.gain),
        "current_inertial": scenario.current.describe(),
        "initial_pose": list(scenario.initial_pose),
        "document": scenario.document,
        "simulation": {
            "t_final": sim.t_final,
            "rtol": sim.rtol,
            "atol": sim.atol,
            "sample": sim.sample,
            "method": sim.method,
            "max_steps": sim.max_steps,
            "max_step": max_step,
        },
    }
    if scenario.dynamics is not None:
        from .thrusters import thrust_limits

        settings["dynamics"] = scenario.dynamics.describe()
        lower, upper = thrust_limits(scenario.dynamics.thrusters)
        settings["dynamics"]["thrust_limits"] = [[float(lo), float(hi)] for lo, hi in zip(lower, upper)]
    dense = trajectory.dense
    return Result(
        scenario=scenario.name,
        data=data,
        controlled=tuple(n for n, c in zip(OUTPUT_NAMES, scenario.actuation.he) if c),
        status=trajectory.status,
        message=trajectory.message,
        nfev=trajectory.nfev,
        steps=trajectory.steps,
        wall_time=trajectory.wall_time,
        settings=settings,
        signals=loop.signals,
        dense=lambda times: loop.outputs(times, dense(times).T),
    )
