"""Sea current models: the water's velocity over ground, inertial axes.

The controller and the plant turn it into body axes at each instant,
``v_c^B = J1(attitude)^T v_c^I`` (the current entries of eq. 2 and 4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ConstantCurrent", "ExpressionCurrent"]


@dataclass(frozen=True)
class ConstantCurrent:
    """A uniform, steady current.

    Parameters
    ----------
    velocity : sequence of 3 float
        (vx, vy, vz) of the water in the inertial NED frame, m/s.
    """

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        v = np.asarray(self.velocity, dtype=float)
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ValueError(f"current velocity must be 3 finite numbers, got {self.velocity!r}")
        object.__setattr__(self, "velocity", tuple(float(c) for c in v))

    def __call__(self, t) -> tuple:
        """Inertial current at time ``t`` (float or array of shape (n,)), m/s."""
        if isinstance(t, (float, int)):
            return self.velocity
        zero = np.zeros_like(np.asarray(t, dtype=float))
        return tuple(zero + c for c in self.velocity)

    def describe(self) -> list:
        """The velocity as written in a scenario file."""
        return list(self.velocity)


class ExpressionCurrent:
    """A current whose inertial components are expressions of t (numbers allowed).

    Parameters
    ----------
    components : sequence of 3 sympy.Expr
        (vx, vy, vz) of the water, inertial NED, m/s.
    texts : sequence of 3
        The entries as written, for the summary.
    """

    def __init__(self, components, texts):
        from .expressions import CompiledVector

        self.texts = list(texts)
        self._f = CompiledVector(components, 0, [f"current.velocity[{i}]" for i in range(3)])

    def __call__(self, t) -> tuple:
        return self._f(t)

    def check(self, times) -> None:
        self._f.check_finite(times, [f"current.velocity[{i}]" for i in range(3)])

    def describe(self) -> list:
        return self.texts
