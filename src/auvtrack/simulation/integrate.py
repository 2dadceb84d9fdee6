"""Step-by-step integration with SciPy's ODE solvers, stoppable and interruptible.

This is the loop of :func:`scipy.integrate.solve_ivp` (same solver classes,
same tolerances, same dense output), driven here so that a run can report
progress, stop at gimbal lock with the exact time, and keep what it computed
when it fails or is interrupted with Ctrl-C, which ``solve_ivp`` cannot.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, OdeSolution, Radau
from scipy.optimize import brentq

from auvtrack.errors import SimulationFailed

__all__ = ["METHODS", "Integration", "integrate"]

METHODS = {"RK45": RK45, "RK23": RK23, "DOP853": DOP853, "Radau": Radau, "BDF": BDF, "LSODA": LSODA}


@dataclass
class Integration:
    """Outcome of :func:`integrate`.

    Attributes
    ----------
    solution : scipy.integrate.OdeSolution or None
        Dense output over ``[t0, t_end]``; None if not one step was taken.
    t_end : float
        Last time with a valid state, s.
    status : str
        ``"ok"``, ``"failed"`` or ``"interrupted"``.
    message : str
        Why the run stopped, for humans.
    nfev, steps : int
        Right-hand-side evaluations and accepted steps.
    """

    solution: OdeSolution | None
    t_end: float
    status: str
    message: str
    nfev: int
    steps: int


def gimbal_lock_message(theta: float, t_end: float) -> str:
    """What a run stopped at gimbal lock says: the pitch limit reached, ``theta`` (rad), at ``t_end`` (s)."""
    return (f"gimbal lock: theta reached {math.degrees(theta):.4g} deg at t = {t_end:.6g} s "
            "(J2 is singular at theta = +-90 deg)")


def _past_limit(t, piece, sign, limit):
    return sign * piece(t)[4] - limit


def integrate(
    fun: Callable,
    t_span: tuple[float, float],
    x0,
    *,
    method: str = "RK45",
    rtol: float = 1e-3,
    atol: float = 1e-6,
    pitch_limit: float = math.radians(89.9),
    max_steps: int = 500_000,
    max_step: float = math.inf,
    max_wall_time: float = math.inf,
    progress: Callable[[float], None] | None = None,
) -> Integration:
    """Integrate ``dx/dt = fun(t, x)`` for a 6-state pose with pitch at index 4.

    Parameters
    ----------
    fun : callable ``fun(t, x) -> array_like, shape (6,)``
    t_span : (float, float)
        Start and end time, s.
    x0 : array_like, shape (6,)
        Initial CG pose.
    method : str
        A :data:`METHODS` key (the methods of ``solve_ivp``).
    rtol, atol : float
        Solver tolerances, as in ``solve_ivp``.
    pitch_limit : float
        |theta| (rad) at which the run stops: J2 is singular at +-90 deg.
    max_step : float
        Largest step, s (as in ``solve_ivp``).
    max_steps : int
        Stop (status "failed") after this many steps: a guard against a stiff
        problem (a huge gain) taking for ever with an explicit method.
    max_wall_time : float
        Stop (status "failed") once this many seconds of wall time are spent.
    progress : callable, optional
        Called with the current time after each accepted step.

    Returns
    -------
    Integration
    """
    t0, tf = float(t_span[0]), float(t_span[1])
    ts = [t0]
    pieces = []
    status, message, t_end = "ok", "completed", t0
    solver = None
    deadline = time.perf_counter() + max_wall_time
    try:
        solver = METHODS[method](fun, t0, np.asarray(x0, dtype=float), tf, rtol=rtol, atol=atol, max_step=max_step)
        while solver.status == "running":
            t_prev = solver.t
            step_message = solver.step()
            if solver.status == "failed":
                status, message = "failed", f"solver failed at t = {solver.t:.6g} s: {step_message}"
                break
            piece = solver.dense_output()
            ts.append(solver.t)
            pieces.append(piece)
            t_end = solver.t
            if abs(solver.y[4]) >= pitch_limit:
                sign = math.copysign(1.0, solver.y[4])
                t_end = brentq(_past_limit, t_prev, solver.t, args=(piece, sign, pitch_limit), xtol=1e-12)
                status = "failed"
                message = gimbal_lock_message(sign * pitch_limit, t_end)
                break
            if len(pieces) >= max_steps and solver.status == "running":
                status = "failed"
                message = (f"step limit reached: {max_steps} steps by t = {t_end:.6g} s (a stiff problem? try a "
                           "smaller gain, looser tolerances or method = 'Radau')")
                break
            if time.perf_counter() > deadline and solver.status == "running":
                status = "failed"
                message = (f"time budget reached: {max_wall_time:g} s of integration by t = {t_end:.6g} s "
                           f"({len(pieces)} steps; raise simulation.max_wall_time, or try a smaller gain or a "
                           "smoother reference)")
                break
            if progress is not None:
                progress(solver.t)
    except SimulationFailed as exc:
        status, message = "failed", str(exc)
    except (ArithmeticError, ValueError) as exc:  # e.g. a reference expression out of its domain
        status, message = "failed", f"evaluation failed after t = {t_end:.6g} s: {exc}"
    except KeyboardInterrupt as exc:
        who = f"by {exc.args[0]}" if exc.args and str(exc.args[0]).startswith("SIG") else "by the user"
        status, message = "interrupted", f"interrupted {who} at t = {t_end:.6g} s"
    solution = OdeSolution(ts, pieces) if pieces else None
    return Integration(solution, t_end, status, message, solver.nfev if solver else 0, len(pieces))
