"""How many output samples a run has: ``0, dt, 2 dt, ...`` up to its end (one statement for every path).

A plain-float function: :func:`auvtrack.simulation.core.sample_times` calls it, and the compiled kernels
compile it (:func:`auvtrack.simulation.compiled.statement`), so that a kernel's samples are ``simulate``'s.
"""

from __future__ import annotations

import math

__all__ = ["sample_count"]


def sample_count(t_end: float, dt: float) -> int:
    """Samples ``k dt`` (k = 0, 1, ...) up to ``t_end`` (s), inclusive within rounding (1e-12 relative, 1e-9
    of an interval), for the output interval ``dt`` (s)."""
    return int(math.floor(t_end / dt * (1.0 + 1e-12) + 1e-9)) + 1
