"""Water fields: the water's velocity as a function of time and position, with its derivatives.

A :class:`WaterField` generalises today's :class:`~auvtrack.simulation.blocks.Current` (a function
of time only) to fields that vary with position: depth profiles, waves. Everything is in the inertial
NED frame: x north, y east, z down (m), the mean sea surface at z = 0, velocities in m/s.

How a field enters the models (Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control,
2nd ed., 2021: the relative-velocity equations of motion, ch. 8 (underwater vehicles) and sec. 10.3
(ocean currents)):

    nu_c     = J1(eta)^T v_w(t, p)                        (linear part; angular part zero)
    d/dt v_w = dv_w/dt + (dv_w/dp) p'                     (the rate the vehicle meets)

:meth:`WaterField.gradient` returns the two pieces of the second line, the local time derivative
dv_w/dt and the spatial Jacobian dv_w/dp, so the loop forms the convective rate with the vehicle's
own p'. For a body much smaller than the wavelength (REMUS 100: 1.6 m; an 8 s wave is 100 m long)
the water's velocity and acceleration at the body's centre stand for the whole body: the usual
long-wave approximation, in which the Froude-Krylov and added-mass loads appear through M_A and the
rate of nu_c.

The per-evaluation arithmetic of the fields is written on floats with :mod:`math` where possible
(so it can be compiled with Numba later); realisations (random grids, spectra, splines) are made
once, at construction, with NumPy and SciPy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.ocean.currents import check_sea_speed
from auvtrack.rules import check_magnitude, check_magnitudes

__all__ = ["WaterField", "Sum", "Uniform", "TimeCurrent", "Vec3", "Mat3", "ZERO3", "ZERO33", "vector3", "finite"]

Vec3 = tuple[float, float, float]
"""A 3-vector of floats, inertial NED."""

Mat3 = tuple[Vec3, Vec3, Vec3]
"""A 3x3 matrix as a tuple of 3 rows; ``J[i][j] = d v_i / d p_j``."""

ZERO3: Vec3 = (0.0, 0.0, 0.0)
ZERO33: Mat3 = (ZERO3, ZERO3, ZERO3)


@runtime_checkable
class WaterField(Protocol):
    """The water's velocity over ground at time ``t`` and position ``p``, inertial NED.

    Attributes
    ----------
    mean : WaterField or None
        The field without its random or wave part (what a controller told ``water = "mean"``
        knows); ``None`` when that part is all there is (waves alone).
    """

    @property
    def mean(self) -> WaterField | None:
        """The deterministic part of the field, or None."""
        ...

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Water velocity (vx, vy, vz), m/s, inertial NED (vz positive down), at time t (s) and p (m)."""
        ...

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(dv/dt, dv/dp)``: local time derivative (m/s^2) and spatial Jacobian (1/s, rows i = d v_i)."""
        ...

    def describe(self) -> dict:
        """What a summary.json shows of the field (kind and settings)."""
        ...


def vector3(value: Any, key: str, what: str = "m/s") -> Vec3:
    """Three finite floats from ``value``, or a ConfigError naming ``key``.

    Parameters
    ----------
    value : sequence of 3 numbers
        The entry as written.
    key : str
        Full dotted key for the message (``"current.mean"``).
    what : str
        Unit, for the message.
    """
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(key, f"expected 3 finite numbers ({what}), got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ConfigError(key, f"expected 3 finite numbers ({what}), got {value!r}")
    check_magnitudes(key, v)
    return (float(v[0]), float(v[1]), float(v[2]))


def finite(value: Any, key: str, *, positive: bool = False, nonnegative: bool = False) -> float:
    """One finite float of a sane magnitude (optionally > 0 or >= 0), or a ConfigError naming ``key``.

    The magnitude rule is the scenario reader's (:func:`auvtrack.rules.check_magnitude`), so that a constructor
    refuses what a file does: a ``ChangingCurrent(speed_rate=1e300)`` built in Python was accepted, then its
    sub-steps never ended.
    """
    if isinstance(value, bool):
        raise ConfigError(key, f"expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(key, f"expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ConfigError(key, f"expected a finite number, got {value!r}")
    if positive and not x > 0.0:
        raise ConfigError(key, f"must be positive, got {value!r}")
    if nonnegative and not x >= 0.0:
        raise ConfigError(key, f"must not be negative, got {value!r}")
    return check_magnitude(key, x)


class Uniform:
    """A uniform, steady water velocity (the constant current as a field).

    Parameters
    ----------
    velocity : sequence of 3 float
        (vx, vy, vz), m/s, inertial NED.
    key : str
        Dotted key for messages.
    """

    def __init__(self, velocity: Sequence[float] = ZERO3, key: str = "current.velocity"):
        self.value = vector3(velocity, key)
        check_sea_speed(math.sqrt(sum(c * c for c in self.value)), key)

    @property
    def mean(self) -> Uniform:
        """Itself: nothing random."""
        return self

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Water velocity, m/s, inertial NED: the same everywhere, always."""
        return self.value

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """Zero rate and zero Jacobian."""
        return ZERO3, ZERO33

    def describe(self) -> dict:
        """``{"kind": "constant", "velocity": [vx, vy, vz]}``."""
        return {"kind": "constant", "velocity": list(self.value)}


class TimeCurrent:
    """Today's :class:`~auvtrack.simulation.blocks.Current` (a function of t only) as a field.

    Parameters
    ----------
    current : Current
        Has ``__call__(t) -> (vx, vy, vz)``, ``rate(t)`` and ``describe()``.
    """

    def __init__(self, current: Any):
        self.current = current

    @property
    def mean(self) -> TimeCurrent:
        """Itself (a Current has no random part it could drop)."""
        return self

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """The current at t, m/s, inertial NED; the same everywhere."""
        v = self.current(float(t))
        return (float(v[0]), float(v[1]), float(v[2]))

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(current.rate(t), 0)``."""
        r = self.current.rate(float(t))
        return (float(r[0]), float(r[1]), float(r[2])), ZERO33

    def describe(self) -> dict:
        """``{"kind": "time", "velocity": <the current's own description>}``."""
        return {"kind": "time", "velocity": self.current.describe()}


class Sum:
    """The sum of water fields (a profile plus a Gauss-Markov gust plus waves).

    Velocity, rate and Jacobian are the sums of the parts'; the mean is the sum of the parts'
    means (parts whose mean is None drop out; None if all do).

    Parameters
    ----------
    parts : sequence of WaterField
        At least one.
    key : str
        Dotted key for messages.
    """

    def __init__(self, parts: Sequence[WaterField], key: str = "current"):
        parts = tuple(parts)
        if not parts:
            raise ConfigError(key, "a sum of water fields needs at least one part")
        for i, f in enumerate(parts):
            if not isinstance(f, WaterField):
                raise ConfigError(f"{key}[{i}]", f"not a water field: {f!r}")
        self.parts = parts

    @property
    def mean(self) -> WaterField | None:
        """The sum of the parts' means (None if no part has one)."""
        means = [m for m in (f.mean for f in self.parts) if m is not None]
        if not means:
            return None
        return means[0] if len(means) == 1 else Sum(means)

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Sum of the parts' velocities, m/s, inertial NED."""
        vx = vy = vz = 0.0
        for f in self.parts:
            a, b, c = f.velocity(t, p)
            vx += a
            vy += b
            vz += c
        return (vx, vy, vz)

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """Sums of the parts' rates (m/s^2) and Jacobians (1/s)."""
        dt = [0.0, 0.0, 0.0]
        jac = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        for f in self.parts:
            r, j = f.gradient(t, p)
            for i in range(3):
                dt[i] += r[i]
                for k in range(3):
                    jac[i][k] += j[i][k]
        return (dt[0], dt[1], dt[2]), (
            (jac[0][0], jac[0][1], jac[0][2]),
            (jac[1][0], jac[1][1], jac[1][2]),
            (jac[2][0], jac[2][1], jac[2][2]),
        )

    def describe(self) -> dict:
        """``{"kind": "sum", "parts": [<each part's description>]}``."""
        return {"kind": "sum", "parts": [f.describe() for f in self.parts]}
