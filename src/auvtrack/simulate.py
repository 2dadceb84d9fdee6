"""Run a scenario: integrate the closed loop and sample its signals into a Result."""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from .actuation import OUTPUT_NAMES, VELOCITY_NAMES
from .errors import ConfigError
from .integrate import integrate
from .plant import ClosedLoop
from .result import Result
from .scenario import Scenario

__all__ = ["simulate", "sample_times"]


def sample_times(t_end: float, dt: float) -> np.ndarray:
    """``0, dt, 2 dt, ...`` up to ``t_end`` (inclusive within rounding), shape (n,)."""
    n = int(math.floor(t_end / dt * (1.0 + 1e-12) + 1e-9))
    t = np.arange(n + 1) * dt
    return np.minimum(t, t_end)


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
    controller = scenario.controller()
    plant = ClosedLoop(controller)
    sim = scenario.simulation
    max_step = sim.max_step if sim.max_step is not None else 1.0 / max(scenario.gain)
    if sim.t_final / max_step > sim.max_steps:
        raise ConfigError("simulation", f"t_final / max_step = {sim.t_final / max_step:.3g} steps exceeds max_steps = "
                          f"{sim.max_steps} (max_step is 1 / max(gain) unless set): shorten the run or lower the gain")
    start = time.perf_counter()
    run = integrate(
        plant,
        (0.0, sim.t_final),
        scenario.initial_pose,
        method=sim.method,
        rtol=sim.rtol,
        atol=sim.atol,
        max_steps=sim.max_steps,
        max_step=max_step,
        progress=progress,
    )
    wall = time.perf_counter() - start

    if run.solution is None:
        solution = _constant(np.asarray(scenario.initial_pose, dtype=float))
        t = np.zeros(1)
    else:
        solution = run.solution
        t = sample_times(run.t_end, sim.sample)
    data = sample_signals(scenario, plant, t, solution(t).T)
    act = scenario.actuation
    settings = {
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
    return Result(
        scenario=scenario.name,
        data=data,
        controlled=tuple(n for n, c in zip(OUTPUT_NAMES, scenario.actuation.he) if c),
        status=run.status,
        message=run.message,
        nfev=run.nfev,
        steps=run.steps,
        wall_time=wall,
        settings=settings,
        dense=lambda times: sample_signals(scenario, plant, times, solution(times).T),
    )


def _constant(pose: np.ndarray):
    return lambda times: np.repeat(pose[:, None], np.size(times), axis=1)


def sample_signals(scenario: Scenario, plant: ClosedLoop, t: np.ndarray, states: np.ndarray) -> dict:
    """All columns of the result at times ``t`` (n,) for CG poses ``states`` (n, 6)."""
    controller = plant.controller
    data = {"t": t}
    for i, name in enumerate(("x", "y", "z", "phi", "theta", "psi")):
        data[name] = states[:, i]
    head = plant.head_position(states)
    data["xe"], data["ye"], data["ze"] = head.T
    eta_d, _ = scenario.reference.sample(t)
    eta_e = np.column_stack([head, states[:, 3:]])
    err = eta_d - eta_e
    err[:, 3:] = np.remainder(err[:, 3:] + np.pi, 2 * np.pi) - np.pi
    ref = eta_e + err  # angles on the branch nearest the vehicle's own
    for i, name in enumerate(("xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref")):
        data[name] = ref[:, i]
    commands = [controller.command(ti, xi) for ti, xi in zip(t.tolist(), states)]
    nu = np.array([c.nu_water for c in commands]).reshape(-1, 6)
    vc = np.array([c.current_body for c in commands]).reshape(-1, 3)
    for i, name in enumerate(("u", "v", "w", "p", "q", "r")):
        data[name] = nu[:, i]
    data["u_c"], data["v_c"], data["w_c"] = vc.T
    for i, name in enumerate(OUTPUT_NAMES):
        data[f"err_{name}"] = err[:, i]
    return data
