"""Sea current models: the water's velocity over ground, inertial axes.

Each model is a :class:`~auvtrack.simulation.blocks.Current`.

The controller and the plant turn it into body axes at each instant,
``v_c^B = J1(attitude)^T v_c^I`` (the current entries of eq. 2 and 4).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from auvtrack.errors import ConfigError

__all__ = ["ConstantCurrent", "ExpressionCurrent", "MAX_CURRENT", "check_sea_speed"]


#: Fastest current accepted, m/s. The fastest tidal currents on record run at about 11 m/s (Saltstraumen,
#: Norway, up to 40 km/h); ocean currents such as the Gulf Stream at 2.5 m/s; a steady current beyond this
#: is a typing error (1e8 m/s was accepted and run), not a sea.
MAX_CURRENT = 15.0


def check_sea_speed(speed: float, key: str, when: str = "") -> None:
    """Refuse a water speed beyond :data:`MAX_CURRENT`, naming ``key`` (every kind of current checks its speeds).

    Parameters
    ----------
    speed : float
        The speed, m/s (finite, >= 0).
    key : str
        The dotted key (``"current.velocity"``, ``"current.speed_target"``).
    when : str
        Where it was found, for the message (``" at t = 3 s"``).
    """
    if speed > MAX_CURRENT:
        raise ConfigError(key, f"a current of {speed:g} m/s{when} is beyond any in the sea (at most "
                          f"{MAX_CURRENT:g} m/s: the fastest tidal races run at about 11 m/s)")


@dataclass(frozen=True)
class ConstantCurrent:
    """A uniform, steady current.

    Parameters
    ----------
    velocity : sequence of 3 float
        (vx, vy, vz) of the water in the inertial NED frame, m/s.

    Raises
    ------
    ConfigError
        Naming ``velocity`` unless it is 3 finite numbers.
    """

    velocity: tuple[float, ...] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        try:
            v = np.asarray(self.velocity, dtype=float)
        except (TypeError, ValueError):
            v = np.array([math.nan])
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ConfigError("current.velocity", f"expected 3 finite numbers (m/s), got {self.velocity!r}")
        check_sea_speed(float(np.linalg.norm(v)), "current.velocity")
        object.__setattr__(self, "velocity", tuple(float(c) for c in v))

    def __call__(self, t) -> tuple:
        """Inertial current at time ``t`` (float or array of shape (n,)), m/s."""
        if isinstance(t, (float, int)):
            return self.velocity
        zero = np.zeros_like(np.asarray(t, dtype=float))
        return tuple(zero + c for c in self.velocity)

    def rate(self, t: float) -> tuple[float, float, float]:
        """Its time derivative: zero, m/s^2."""
        return (0.0, 0.0, 0.0)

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

    The expressions are compiled when built and again, once, after being
    unpickled (compiled functions do not pickle).
    """

    def __init__(self, components: Sequence, texts: Sequence):
        if len(components) != 3 or len(texts) != 3:
            raise ConfigError("current.velocity", f"expected 3 components, got {len(components)}")
        self.texts = list(texts)
        self.components = tuple(components)
        self._keys = [f"current.velocity[{i}]" for i in range(3)]
        self._cache: dict = {}
        self._get(0)

    def _get(self, order: int):
        f = self._cache.get(order)
        if f is None:
            from auvtrack.references.expressions import CompiledVector

            f = self._cache[order] = CompiledVector(self.components, order, self._keys)
        return f

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_cache": {}}

    def __call__(self, t) -> tuple:
        return self._get(0)(t)

    def rate(self, t: float) -> tuple[float, float, float]:
        """d/dt of the velocity, exact (SymPy), m/s^2."""
        v = self._get(1)(float(t))
        return v[3], v[4], v[5]

    def check(self, times) -> None:
        self._get(0).check_finite(times, self._keys)

    def describe(self) -> list:
        return self.texts
