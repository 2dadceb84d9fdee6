"""A first-order Gauss-Markov current, per component, realised before the run and splined.

Each inertial component is ``v_k(t) = mean_k + x_k(t)`` with x the first-order Gauss-Markov
(Ornstein-Uhlenbeck) process ``x' = -x / T + w`` (Fossen 2021, sec. 10.3, the current as a
first-order Gauss-Markov process; MSS ``LIBRARY/environment/oceanCurrents.m`` bounds it), w white
noise of the intensity that gives the stationary variance sigma^2: autocorrelation
``sigma^2 exp(-|tau| / T)``.

Realisation (once, at construction):

* a grid t_j = j h, h = T / 20 (``STEPS_PER_TIME_CONSTANT``), covering [0, duration];
  at most ``max_nodes`` nodes per component (default 200 001; a longer record is refused naming
  ``<key>.duration``, never silently coarsened);
* the exact discretisation ``x_{j+1} = e^{-h/T} x_j + sigma sqrt(1 - e^{-2h/T}) n_j`` with
  ``x_0 ~ N(0, sigma^2)`` (the stationary distribution) and n_j standard normal, from
  ``numpy.random.default_rng`` on the j-th child of ``SeedSequence(seed)`` for component j, so the
  components are independent, a longer duration extends a record without changing its start, and
  the same seed gives the same numbers bit for bit;
* clipped to the bounds at the nodes;
* interpolated with :class:`scipy.interpolate.CubicSpline` (not-a-knot, C2), so the velocity and
  the rate are the value and the exact derivative of one smooth function. The spline smooths the
  process between nodes (at h = T/20 its variance stays within a per cent of sigma^2). A C2 spline
  through clipped nodes rings past the bounds (by ~0.15 sigma), so a component with finite bounds
  is interpolated with :class:`scipy.interpolate.PchipInterpolator` instead (C1, never leaves the
  range of its two nodes, so the bounds hold at every t).

Beyond the realised record (t < 0 or t > the last node) the velocity is held at its end value and
the rate is zero (documented choice: hold, not refuse, so that an integrator probing slightly past
t_final does not fail).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

from auvtrack.errors import ConfigError
from auvtrack.ocean._ppoly import PiecewiseCubic
from auvtrack.ocean.currents import check_sea_speed
from auvtrack.ocean.field import Mat3, Uniform, Vec3, finite, vector3

__all__ = ["GaussMarkovCurrent", "STEPS_PER_TIME_CONSTANT", "MAX_NODES", "realise_gauss_markov"]

STEPS_PER_TIME_CONSTANT = 20
MAX_NODES = 200_001


def realise_gauss_markov(sigma: float, time_constant: float, h: float, n: int, rng: np.random.Generator) -> np.ndarray:
    """n samples, step h, of the zero-mean first-order Gauss-Markov process (exact discretisation).

    Parameters
    ----------
    sigma : float
        Stationary standard deviation (unit of the result).
    time_constant : float
        T, s, > 0.
    h : float
        Grid step, s.
    n : int
        Number of samples, >= 1.
    rng : numpy.random.Generator
        Draws x_0 then n_0 ... n_{n-2}, standard normal, in that order.

    Returns
    -------
    ndarray, shape (n,)
        x_0 ~ N(0, sigma^2); x_{j+1} = a x_j + sigma sqrt(1 - a^2) n_j, a = exp(-h / T).
    """
    draws = rng.standard_normal(n)
    a = math.exp(-h / time_constant)
    b = sigma * math.sqrt(-math.expm1(-2.0 * h / time_constant))
    x0 = sigma * draws[0]
    if n == 1:
        return np.array([x0])
    from scipy.signal import lfilter  # scipy.signal (and scipy.stats with it) only for a run that draws a gust

    # x_j = a x_{j-1} + b n_{j-1}, j >= 1: a first-order recursive filter whose state starts at a x_0.
    rest, _ = lfilter([1.0], [1.0, -a], b * draws[1:], zi=[a * x0])
    return np.concatenate(([x0], rest))


def _per_component(value: Any, key: str, *, positive: bool, unit: str) -> Vec3:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        x = finite(value, key, positive=positive, nonnegative=not positive)
        return (x, x, x)
    v = vector3(value, key, unit)
    for c in v:
        if positive and not c > 0.0:
            raise ConfigError(key, f"each entry must be positive, got {value!r}")
        if not positive and c < 0.0:
            raise ConfigError(key, f"no entry may be negative, got {value!r}")
    return v


def _bound(value: Any, key: str) -> Vec3:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        v = np.array([math.nan])
    if v.shape != (3,) or np.any(np.isnan(v)):
        raise ConfigError(key, f"expected [lower, upper], each 3 numbers (m/s, +-inf allowed), got {value!r}")
    return (float(v[0]), float(v[1]), float(v[2]))


class GaussMarkovCurrent:
    """A current whose inertial components are first-order Gauss-Markov processes about a mean.

    Parameters
    ----------
    mean : sequence of 3 float
        Mean velocity (vx, vy, vz), m/s, inertial NED (``<key>.mean``).
    sigma : float or sequence of 3 float
        Stationary standard deviation per component, m/s, >= 0 (``<key>.sigma``); 0 keeps a
        component at its mean.
    time_constant : float or sequence of 3 float
        T per component, s, > 0 (``<key>.time_constant``).
    duration : float
        Length of the record to realise, s, > 0 (``<key>.duration``; the run's final time).
    seed : int
        Seed of the realisation, >= 0 (``<key>.seed``).
    bounds : (sequence of 3, sequence of 3), optional
        Lower and upper velocity per component, m/s (``<key>.bounds``), lower <= mean <= upper
        (+-inf allowed); the nodes are clipped to them and a bounded component is PCHIP-interpolated.
    max_nodes : int
        Largest number of grid nodes per component.
    key : str
        Prefix of the keys named in messages.

    Raises
    ------
    ConfigError
        Naming the key of any setting that is not of the form above, or ``<key>.duration`` when
        ``duration / (T / 20) + 1`` exceeds ``max_nodes``.
    """

    def __init__(
        self,
        mean: Sequence[float],
        sigma: float | Sequence[float],
        time_constant: float | Sequence[float],
        duration: float,
        seed: int = 0,
        bounds: tuple[Sequence[float], Sequence[float]] | None = None,
        *,
        max_nodes: int = MAX_NODES,
        key: str = "current",
    ):
        self.key = key
        self.mean_velocity = vector3(mean, f"{key}.mean")
        self.sigma = _per_component(sigma, f"{key}.sigma", positive=False, unit="m/s")
        check_sea_speed(float(np.linalg.norm(self.mean_velocity)), f"{key}.mean")
        for i, value in enumerate(self.sigma):  # a stationary spread beyond the fastest sea is no sea either
            check_sea_speed(float(value), f"{key}.sigma" if len(set(self.sigma)) == 1 else f"{key}.sigma[{i}]")
        self.time_constant = _per_component(time_constant, f"{key}.time_constant", positive=True, unit="s")
        self.duration = finite(duration, f"{key}.duration", positive=True)
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ConfigError(f"{key}.seed", f"expected a whole number >= 0, got {seed!r}")
        self.seed = int(seed)
        self.bounds = self._bounds(bounds)
        streams = np.random.SeedSequence(self.seed).spawn(3)
        pieces: list[Any] = []
        self.steps: list[float] = []
        self.interpolation: list[str] = []
        for k in range(3):
            T = self.time_constant[k]
            h = T / STEPS_PER_TIME_CONSTANT
            n = math.ceil(self.duration / h) + 1
            if n > max_nodes:
                raise ConfigError(
                    f"{key}.duration",
                    f"{self.duration:g} s needs {n} grid nodes at T/{STEPS_PER_TIME_CONSTANT} = {h:g} s "
                    f"(time_constant[{k}] = {T:g} s); at most {max_nodes} are realised: "
                    f"shorten the run or lengthen the time constant",
                )
            self.steps.append(h)
            if self.sigma[k] == 0.0:
                pieces.append(self.mean_velocity[k])
                self.interpolation.append("constant")
                continue
            n = max(n, 4)
            x = self.mean_velocity[k] + realise_gauss_markov(self.sigma[k], T, h, n, np.random.default_rng(streams[k]))
            t = h * np.arange(n)
            lo, hi = (-math.inf, math.inf) if self.bounds is None else (self.bounds[0][k], self.bounds[1][k])
            if math.isfinite(lo) or math.isfinite(hi):
                spline = PchipInterpolator(t, np.clip(x, lo, hi))
                self.interpolation.append("pchip")
            else:
                spline = CubicSpline(t, x)
                self.interpolation.append("cubic")
            pieces.append((spline.x, spline.c, float(np.clip(x[-1], lo, hi))))
        self._cubic = PiecewiseCubic(pieces)
        self._pieces = pieces

    def _bounds(self, bounds: Any) -> tuple[Vec3, Vec3] | None:
        key = f"{self.key}.bounds"
        if bounds is None:
            return None
        try:
            lo, hi = bounds
        except (TypeError, ValueError):
            raise ConfigError(key, f"expected [lower, upper], each 3 numbers (m/s), got {bounds!r}") from None
        lo, hi = _bound(lo, key), _bound(hi, key)
        for k in range(3):
            if not lo[k] <= self.mean_velocity[k] <= hi[k]:
                raise ConfigError(
                    key,
                    f"component {k}: the mean {self.mean_velocity[k]:g} m/s is not within [{lo[k]:g}, {hi[k]:g}]",
                )
        return lo, hi

    @property
    def mean(self) -> Uniform:
        """The mean velocity as a uniform, steady field."""
        return Uniform(self.mean_velocity, f"{self.key}.mean")

    @property
    def end(self) -> float:
        """Last realised time, s (>= duration); beyond it the velocity is held."""
        ends = [p[0][-1] for p in self._pieces if not isinstance(p, float)]
        return float(max(ends)) if ends else math.inf

    def nodes(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Grid times (s) and clipped node values (m/s) of component k (empty for sigma = 0)."""
        p = self._pieces[k]
        if isinstance(p, float):
            return np.empty(0), np.empty(0)
        return p[0], np.append(p[1][3], p[2])

    @property
    def cubic(self) -> PiecewiseCubic:
        """The three piecewise cubics of t (s) it evaluates (their ``packed`` numbers: what a kernel reads)."""
        return self._cubic

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Water velocity at t (s), m/s, inertial NED; uniform in space."""
        return self._cubic(float(t))[0]

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(dv/dt, 0)``: the spline's exact derivative (m/s^2), zero beyond the record."""
        return self._cubic(float(t))[1], ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

    def describe(self) -> dict:
        """The settings and realisation facts a summary.json shows."""
        return {
            "kind": "gauss-markov",
            "mean": list(self.mean_velocity),
            "sigma": list(self.sigma),
            "time_constant": list(self.time_constant),
            "bounds": None if self.bounds is None else [list(self.bounds[0]), list(self.bounds[1])],
            "seed": self.seed,
            "duration": self.duration,
            "grid_step": list(self.steps),
            "interpolation": list(self.interpolation),
            "beyond_record": "held",
        }
