"""The pure integration core: ``f(t, x)`` and ``x0`` in, sampled states out.

No scenario, no signals, no files: a batch runner, a sweep or a test calls
:func:`solve` with any right-hand side (a :class:`~auvtrack.simulation.loop.ClosedLoop`
or a plain function) and gets arrays back. :mod:`auvtrack.simulation.simulate` adds the
summary step (signals, metrics, settings) on top.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.simulation.integrate import integrate
from auvtrack.simulation.sampling import sample_count

__all__ = ["Trajectory", "solve", "sample_times"]


def sample_times(t_end: float, dt: float) -> NDArray:
    """``0, dt, 2 dt, ...`` up to ``t_end`` (inclusive within rounding), shape (n,)."""
    t = np.arange(sample_count(t_end, dt)) * dt
    return np.minimum(t, t_end)


@dataclass
class Trajectory:
    """Outcome of :func:`solve`.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times, s: 0, dt, 2 dt, ... up to ``t_end``.
    states : ndarray, shape (n, nx)
        The state at each sample.
    dense : callable
        ``dense(times)`` with ``times`` of shape (m,) gives the states, shape
        (nx, m), from the integrator's dense output, for any time in
        ``[0, t_end]``.
    t_end : float
        Last time with a valid state, s.
    status : str
        ``"ok"``, ``"failed"`` or ``"interrupted"``.
    message : str
    nfev, steps : int
        Right-hand-side evaluations and accepted steps.
    wall_time : float
        Seconds spent integrating.
    """

    t: NDArray
    states: NDArray
    dense: Callable[[NDArray], NDArray]
    t_end: float
    status: str
    message: str
    nfev: int
    steps: int
    wall_time: float


def solve(
    fun: Callable[[float, NDArray], Sequence[float]],
    x0: ArrayLike,
    t_final: float,
    sample: float,
    *,
    method: str = "DOP853",
    rtol: float = 1e-9,
    atol: float = 1e-9,
    max_steps: int = 500_000,
    max_step: float = math.inf,
    max_wall_time: float = math.inf,
    progress: Callable[[float], None] | None = None,
    stops=(),
) -> Trajectory:
    """Integrate ``dx/dt = fun(t, x)`` from ``x(0) = x0`` and sample it every ``sample`` s.

    Parameters
    ----------
    fun : callable
        Right-hand side; ``x[4]`` is the pitch angle (the run stops at gimbal lock).
    x0 : array_like, shape (nx,)
    t_final, sample : float
        End time and output interval, s.
    method, rtol, atol, max_steps, max_step, max_wall_time
        As in :func:`auvtrack.simulation.integrate.integrate`.
    progress : callable, optional
        Called with the simulated time after each step.
    stops : sequence of (int, float, float), optional
        States bounded by physical stops, as in :func:`auvtrack.simulation.integrate.integrate`.

    Returns
    -------
    Trajectory
        Sampled up to ``t_final``, or to the time of a failure or interruption
        (a single sample at t = 0 if not one step was taken).
    """
    x0 = np.asarray(x0, dtype=float)
    start = time.perf_counter()
    run = integrate(fun, (0.0, t_final), x0, method=method, rtol=rtol, atol=atol, max_steps=max_steps,
                    max_step=max_step, max_wall_time=max_wall_time, progress=progress, stops=stops)
    wall = time.perf_counter() - start
    if run.solution is None:
        dense: Callable[[NDArray], NDArray] = _Constant(x0)
        t = np.zeros(1)
    else:
        dense = run.solution
        t = sample_times(run.t_end, sample)
    return Trajectory(t, dense(t).T, dense, run.t_end, run.status, run.message, run.nfev, run.steps, wall)


class _Constant:
    """The dense output of a run that took no step: ``x0`` at every time."""

    def __init__(self, x0: NDArray):
        self.x0 = x0

    def __call__(self, times: NDArray) -> NDArray:
        return np.repeat(self.x0[:, None], np.size(times), axis=1)
