"""How a run stops, decided once for every driver: gimbal lock, the step limit, the wall-time budget, Ctrl-C.

The three drivers (:func:`~auvtrack.simulation.integrate.integrate`, SciPy's stepping;
:func:`~auvtrack.simulation.held.solve_held`, RK4 steps under a zero-order hold;
:func:`~auvtrack.simulation.sampled.solve_sampled`, a solver per hold interval) advance the
state their own way and ask one :class:`Guard` after each step whether to go on. Its
:meth:`Guard.watching` turns what a right-hand side raises on purpose (a singular law, an expression
out of its domain, Ctrl-C or SIGTERM at a safe point) into the run's status and message, so that what
was computed is kept.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from auvtrack.errors import SimulationFailed

__all__ = ["Guard", "gimbal_lock_message"]


def gimbal_lock_message(theta: float, t_end: float) -> str:
    """What a run stopped at gimbal lock says: the pitch limit reached, ``theta`` (rad), at ``t_end`` (s)."""
    return (f"gimbal lock: theta reached {math.degrees(theta):.4g} deg at t = {t_end:.6g} s "
            "(J2 is singular at theta = +-90 deg; [simulation] attitude = \"quaternion\" has no such singularity)")


class Guard:
    """The limits of one run and its outcome so far.

    Parameters
    ----------
    max_wall_time : float
        Seconds of wall time the run may take; then it ends "failed".
    max_steps : int
        Steps it may take; then it ends "failed".
    pitch_limit : float
        |theta| (rad) at which it stops: J2 is singular at +-90 deg.
    progress : callable, optional
        Called with the simulated time after each step.
    budget_hint, steps_hint : str
        What the budget and step-limit messages advise, in parentheses after the facts.

    Attributes
    ----------
    status, message : str
        ``"ok"``/``"completed"`` until a limit or an exception says otherwise.
    t_end : float
        The last time with a valid state, s (the driver keeps it up to date).
    """

    def __init__(self, max_wall_time: float = math.inf, max_steps: int = 500_000,
                 pitch_limit: float = math.radians(89.9), progress: Callable[[float], None] | None = None, *,
                 budget_hint: str = "raise simulation.max_wall_time", steps_hint: str = "a stiff problem?"):
        self.start = time.perf_counter()
        self.deadline = self.start + max_wall_time
        self.max_wall_time = max_wall_time
        self.max_steps = max_steps
        self.pitch_limit = pitch_limit
        self.progress = progress
        self.budget_hint, self.steps_hint = budget_hint, steps_hint
        self.status, self.message, self.t_end = "ok", "completed", 0.0

    @property
    def ok(self) -> bool:
        """True while the run may go on."""
        return self.status == "ok"

    @property
    def left(self) -> float:
        """Seconds of the wall-time budget left."""
        return self.deadline - time.perf_counter()

    @property
    def wall_time(self) -> float:
        """Seconds since the run started."""
        return time.perf_counter() - self.start

    def fail(self, message: str) -> bool:
        """End the run as failed with ``message``; returns False (go on: no)."""
        self.status, self.message = "failed", message
        return False

    def gimbal_lock(self, theta: float, t: float) -> bool:
        """Whether |theta| (rad) at ``t`` (s) has reached the pitch limit; if so the run ends there, failed."""
        if abs(theta) < self.pitch_limit:
            return False
        self.t_end = t
        self.fail(gimbal_lock_message(theta, t))
        return True

    def budget_message(self, t: float, steps: int, what: str = "steps") -> str:
        """The message of a spent wall-time budget at ``t`` (s) after ``steps``."""
        return (f"time budget reached: {self.max_wall_time:g} s of integration by t = {t:.6g} s ({steps} {what}; "
                f"{self.budget_hint})")

    def go_on(self, t: float, steps: int, more: bool = True, what: str = "steps") -> bool:
        """After a step to ``t`` (s), ``steps`` in all: within the step limit and the budget? Reports progress.

        ``more`` is False after the last step: no limit is then reached.
        """
        self.t_end = t
        if more and steps >= self.max_steps:
            return self.fail(f"step limit reached: {self.max_steps} steps by t = {t:.6g} s ({self.steps_hint})")
        if more and time.perf_counter() > self.deadline:
            return self.fail(self.budget_message(t, steps, what))
        if self.progress is not None:
            self.progress(t)
        return True

    @contextmanager
    def watching(self) -> Iterator[Guard]:
        """Run the driver's loop; a failure raised on purpose or an interruption becomes the outcome."""
        try:
            yield self
        except SimulationFailed as exc:
            self.fail(str(exc))
        except (ArithmeticError, ValueError) as exc:  # e.g. a reference expression out of its domain
            self.fail(f"evaluation failed after t = {self.t_end:.6g} s: {exc}")
        except KeyboardInterrupt as exc:
            who = f"by {exc.args[0]}" if exc.args and str(exc.args[0]).startswith("SIG") else "by the user"
            self.status, self.message = "interrupted", f"interrupted {who} at t = {self.t_end:.6g} s"
