"""Step-by-step integration with SciPy's ODE solvers, stoppable and interruptible.

This is the loop of :func:`scipy.integrate.solve_ivp` (same solver classes,
same tolerances, same dense output), driven here so that a run can report
progress, stop at gimbal lock with the exact time, and keep what it computed
when it fails or is interrupted with Ctrl-C, which ``solve_ivp`` cannot.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, DenseOutput, OdeSolution, Radau
from scipy.optimize import brentq

from auvtrack.simulation.guard import Guard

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


def _past_limit(t, piece, sign, limit):
    return sign * piece(t)[4] - limit


class Projected(DenseOutput):
    """A step's dense output with the states bounded by stops held within them.

    Parameters
    ----------
    piece : DenseOutput
        The solver's interpolant over one step.
    stops : sequence of (int, float, float)
        ``(index, lower, upper)`` of each bounded state.
    """

    def __init__(self, piece: DenseOutput, stops):
        super().__init__(piece.t_old, piece.t)
        self.piece = piece
        self.index = np.array([i for i, _, _ in stops], dtype=int)
        self.lower = np.array([lo for _, lo, _ in stops], dtype=float)
        self.upper = np.array([hi for _, _, hi in stops], dtype=float)

    def _call_impl(self, t):
        y = self.piece(t)
        y[self.index] = np.clip(y[self.index].T, self.lower, self.upper).T
        return y


def project(y: np.ndarray, stops) -> bool:
    """Clip the bounded entries of ``y`` onto their stops, in place; True when one was past a stop."""
    moved = False
    for i, lo, hi in stops:
        if not lo <= y[i] <= hi:
            y[i] = min(hi, max(lo, y[i]))
            moved = True
    return moved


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
    stops=(),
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
    stops : sequence of (int, float, float), optional
        ``(index, lower, upper)`` of states bounded by physical stops (a lagged actuator's: the plant's
        ``stops``). The plant's rate points back inside beyond a stop, but an explicit step toward a
        command at the stop extrapolates past it (RK23 at rtol 1e-2: 0.45 N past a 25 N thruster's
        limit): a step that ends past a stop is projected onto it and the solver restarts there, and the
        dense output holds these states within their stops, so every sample is within them. A state
        that never reaches a stop is untouched, bit for bit.

    Returns
    -------
    Integration
    """
    t0, tf = float(t_span[0]), float(t_span[1])
    ts = [t0]
    pieces = []
    solver = None
    guard = Guard(max_wall_time, max_steps, pitch_limit, progress,
                  budget_hint="raise simulation.max_wall_time, or try another simulation.method, a smaller gain or "
                              "a smoother reference",
                  steps_hint="a stiff problem? try a smaller gain, looser tolerances or method = 'Radau'")
    guard.t_end = t0
    stops = tuple(stops)
    nfev = 0
    with guard.watching():
        solver = METHODS[method](fun, t0, np.asarray(x0, dtype=float), tf, rtol=rtol, atol=atol, max_step=max_step)
        while solver.status == "running":
            t_prev = solver.t
            step_message = solver.step()
            if solver.status == "failed":
                guard.fail(f"solver failed at t = {solver.t:.6g} s: {step_message}")
                break
            piece = solver.dense_output()
            if stops:
                piece = Projected(piece, stops)
                y = np.array(solver.y, dtype=float)
                if project(y, stops) and solver.status == "running":  # restart from the state at its stops
                    nfev += solver.nfev
                    solver = METHODS[method](fun, solver.t, y, tf, rtol=rtol, atol=atol, max_step=max_step)
            ts.append(solver.t)
            pieces.append(piece)
            guard.t_end = solver.t
            if abs(solver.y[4]) >= pitch_limit:  # the exact time J2 went singular, from the dense output
                sign = math.copysign(1.0, solver.y[4])
                t_lock = brentq(_past_limit, t_prev, solver.t, args=(piece, sign, pitch_limit), xtol=1e-12)
                guard.gimbal_lock(sign * pitch_limit, t_lock)
                break
            if not guard.go_on(solver.t, len(pieces), more=solver.status == "running"):
                break
    solution = OdeSolution(ts, pieces) if pieces else None
    nfev += solver.nfev if solver else 0
    return Integration(solution, guard.t_end, guard.status, guard.message, nfev, len(pieces))
