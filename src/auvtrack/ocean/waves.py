"""A realised deep-water sea state: elevation and the orbital velocity of the water, with derivatives.

Linear (Airy) deep-water waves as a sum of N regular components (Fossen 2021, sec. 10.2; MSS
``LIBRARY/environment/waveSpectrum.m`` for the spectra). NED axes, z down, mean surface z = 0. For
component i of amplitude a_i (m), frequency w_i (rad/s), wave number k_i = w_i^2 / g (the deep-water
dispersion relation, rad/m), propagation direction chi_i (rad, from north clockwise, the direction
the wave travels towards) and phase eps_i:

    theta_i = w_i t - k_i (x cos chi_i + y sin chi_i) + eps_i
    zeta    = sum a_i cos theta_i                                  (elevation, m, positive up)

The velocity potential (z' = -z up) ``phi = -(a w / k) e^{k z'} sin theta`` satisfies Laplace's
equation, the kinematic surface condition d zeta/dt = d phi/dz' and the dynamic one
zeta = -(1/g) d phi/dt at z' = 0 when w^2 = g k. Its gradient, in NED:

    horizontal u_i  = a_i w_i e^{-k_i z} cos theta_i     along (cos chi_i, sin chi_i)
    vertical   w_i  = a_i w_i e^{-k_i z} sin theta_i     positive down (= -d zeta/dt at z = 0)

Time derivative: d theta/dt = w. Jacobian: d theta/dx = -k cos chi, d theta/dy = -k sin chi,
d e^{-kz}/dz = -k e^{-kz}; the Jacobian is symmetric (irrotational flow) with zero trace
(continuity) below the surface.

Above the mean surface (z <= 0) the decay factor is capped at 1: the velocity there is the surface
velocity, its z-derivative zero (no Wheeler stretching). The field is continuous at z = 0, its
z-derivative is not, and continuity does not hold above z = 0.

Realisation (once, with :func:`numpy.random.default_rng(seed)`, drawn in this order):

* frequencies: the spectrum's energy between the two ends is split into N bins of equal energy
  (the lowest starts where the cumulative energy is zero on a grid from 0.3 w_p, the highest ends
  where a fraction ``tail`` (default 1e-3) of m0 is left above); w_i is drawn at a uniformly random
  energy quantile inside bin i (so at random within each bin, avoiding a record that repeats);
* amplitudes a_i = sqrt(2 S dw) with S dw the bin's exact energy m0 (1 - tail) / N (so the realised
  m0 = sum a_i^2 / 2 = (1 - tail) m0);
* phases eps_i uniform in [0, 2 pi);
* directions: chi_i = chi_0 without spreading; with spreading s (an integer >= 1), drawn from
  Fossen's cos^{2s} spreading function ``D(d) = 2^{2s-1} s! (s-1)! / (pi (2s-1)!) cos^{2s} d``,
  |d| < pi / 2 (stratified in N equal-probability strata, randomly permuted over the frequencies).

Per-evaluation cost: one loop over the components (:func:`waves_at`, on the packed numbers
:attr:`SeaState.packed`; compiled by Numba for the single run and the kernels alike: about 3 us for
N = 150); keep N moderate (default 150).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import cumulative_trapezoid

from auvtrack.errors import ConfigError
from auvtrack.ocean.field import Mat3, Vec3, finite
from auvtrack.ocean.spectra import G, Spectrum

__all__ = ["SeaState", "G", "encounter_frequency", "spreading_density", "waves_at", "COMPONENT"]


COMPONENT = 8
"""Floats a component takes in :attr:`SeaState.packed`: a w, w, k, k cos chi, k sin chi, eps, cos chi, sin chi."""


def waves_at(f, a: int, t: float, x: float, y: float, z: float) -> tuple:
    """The orbital velocity, its local time derivative and its Jacobian of the sea packed at ``f[a]``.

    Parameters
    ----------
    f : ndarray
        Packed numbers: at ``a`` the number of components N, then :data:`COMPONENT` floats each
        (:attr:`SeaState.packed`).
    a : int
        Where the sea starts in ``f``.
    t : float
        Time, s.
    x, y, z : float
        Position, m, NED (z down, the mean surface at 0).

    Returns
    -------
    tuple of 15 float
        ``(vx, vy, vz)`` m/s, ``(dvx/dt, dvy/dt, dvz/dt)`` m/s^2, then the Jacobian ``dv_i / dp_j``
        (1/s) row by row: the module's equations summed over the components, with the decay
        ``e^{-k z}`` capped at 1 (and its z-derivative zero) at and above the mean surface.
    """
    n = int(f[a])
    below = z > 0.0
    vx = vy = vz = rx = ry = rz = 0.0
    jxx = jxy = jyy = jzx = jzy = jzz = 0.0
    for i in range(n):
        b = a + 1 + COMPONENT * i
        aw, w, k, kc, ks, eps, c, s = f[b], f[b + 1], f[b + 2], f[b + 3], f[b + 4], f[b + 5], f[b + 6], f[b + 7]
        theta = w * t - (kc * x + ks * y) + eps
        amp = aw * math.exp(-k * z) if below else aw
        ac = amp * math.cos(theta)
        as_ = amp * math.sin(theta)
        vx += c * ac
        vy += s * ac
        vz += as_
        rx -= w * c * as_
        ry -= w * s * as_
        rz += w * ac
        jxx += kc * c * as_
        jxy += kc * s * as_
        jyy += ks * s * as_
        jzx -= kc * ac
        jzy -= ks * ac
        jzz -= k * as_
    if below:
        jxz, jyz = jzx, jzy
    else:
        jxz = jyz = jzz = 0.0
    return (vx, vy, vz, rx, ry, rz, jxx, jxy, jxz, jxy, jyy, jyz, jzx, jzy, jzz)


_compiled: list = []


def _waves_compiled():
    """:func:`waves_at` compiled (once a process, from the disk cache after the first)."""
    if not _compiled:
        from auvtrack.simulation.compiled import called

        _compiled.append(called(waves_at))
    return _compiled[0]


def encounter_frequency(w, speed: float, heading: float, direction: float, g: float = G):
    """Frequency of encounter w_e = w - k U cos(chi - psi), k = w^2 / g (deep water), rad/s.

    Parameters
    ----------
    w : float or ndarray
        Wave frequency, rad/s.
    speed : float
        U, the vehicle's speed over ground, m/s.
    heading : float
        psi, the vehicle's heading, rad (from north, clockwise).
    direction : float
        chi, the direction the waves travel towards, rad. chi - psi = pi: head seas (w_e > w).
    """
    w = np.asarray(w, dtype=float)
    return w - (w * w / g) * speed * math.cos(direction - heading)


def spreading_density(d, s: int) -> np.ndarray:
    """Fossen's cos^{2s} directional spreading D(d), 1/rad, zero for |d| >= pi/2; integrates to 1."""
    d = np.asarray(d, dtype=float)
    norm = 2.0 ** (2 * s - 1) * math.factorial(s) * math.factorial(s - 1) / (math.pi * math.factorial(2 * s - 1))
    return np.where(np.abs(d) < 0.5 * math.pi, norm * np.cos(d) ** (2 * s), 0.0)


class SeaState:
    """A realised sea state: N deep-water components from a spectrum, a direction and a seed.

    Parameters
    ----------
    spectrum : Spectrum
        The wave spectrum (:mod:`auvtrack.ocean.spectra`).
    components : int
        N, 1 <= N <= 2000 (``<key>.components``).
    direction : float
        Mean direction chi_0 the waves travel towards, deg, from north clockwise (``<key>.direction``).
    spreading : int, optional
        s of the cos^{2s} spreading, an integer >= 1 (``<key>.spreading``); None: long-crested.
    seed : int
        Seed of the realisation, >= 0 (``<key>.seed``).
    tail : float
        Fraction of m0 left out above the highest bin, 0 < tail < 0.1 (``<key>.tail``).
    g : float
        Gravity, m/s^2.
    key : str
        Prefix of the keys named in messages.

    Attributes
    ----------
    w, k, a, chi, eps : ndarray, shape (N,)
        Frequencies (rad/s), wave numbers (rad/m), amplitudes (m), directions (rad), phases (rad).
    m0 : float
        The realised zeroth moment sum a_i^2 / 2, m^2.
    packed : ndarray, shape (1 + 8 N,)
        N, then per component the numbers :func:`waves_at` reads (:data:`COMPONENT`).
    """

    def __init__(
        self,
        spectrum: Spectrum,
        components: int = 150,
        direction: float = 0.0,
        spreading: int | None = None,
        seed: int = 0,
        *,
        tail: float = 1e-3,
        g: float = G,
        key: str = "waves",
    ):
        self.key = key
        if not isinstance(spectrum, Spectrum):
            raise ConfigError(f"{key}.spectrum", f"expected a wave spectrum, got {spectrum!r}")
        self.spectrum = spectrum
        self.components = self._integer(components, "components", 1, 2000)
        self.direction = finite(direction, f"{key}.direction")
        self.spreading = None if spreading is None else self._integer(spreading, "spreading", 1, 100)
        self.seed = self._integer(seed, "seed", 0, None)
        self.tail = finite(tail, f"{key}.tail", positive=True)
        if not self.tail < 0.1:
            raise ConfigError(f"{key}.tail", f"must be below 0.1, got {tail!r}")
        self.g = finite(g, f"{key}.g", positive=True)
        self._realise()

    def _integer(self, value: Any, name: str, lo: int, hi: int | None) -> int:
        key = f"{self.key}.{name}"
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ConfigError(key, f"expected a whole number, got {value!r}")
        if value < lo or (hi is not None and value > hi):
            span = f">= {lo}" if hi is None else f"within [{lo}, {hi}]"
            raise ConfigError(key, f"must be {span}, got {value!r}")
        return int(value)

    def _realise(self) -> None:
        n = self.components
        rng = np.random.default_rng(self.seed)
        wp = self.spectrum.peak_frequency
        grid = np.linspace(0.3 * wp, 15.0 * wp, 60001)
        cdf = cumulative_trapezoid(self.spectrum.density(grid), grid, initial=0.0)
        cdf /= cdf[-1]
        levels = (1.0 - self.tail) * (np.arange(n) + rng.random(n)) / n
        self.w = np.interp(levels, cdf, grid)
        self.m0_spectrum = self.spectrum.moment(0)
        self.a = np.full(n, math.sqrt(2.0 * self.m0_spectrum * (1.0 - self.tail) / n))
        self.eps = rng.uniform(0.0, 2.0 * math.pi, n)
        chi0 = math.radians(self.direction)
        if self.spreading is None:
            self.chi = np.full(n, chi0)
        else:
            d = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 20001)
            dcdf = cumulative_trapezoid(spreading_density(d, self.spreading), d, initial=0.0)
            dcdf /= dcdf[-1]
            strata = (rng.permutation(n) + rng.random(n)) / n
            self.chi = chi0 + np.interp(strata, dcdf, d)
        self.k = self.w**2 / self.g
        self.m0 = float(np.sum(self.a**2) / 2.0)
        c, s = np.cos(self.chi), np.sin(self.chi)
        self._kc, self._ks = self.k * c, self.k * s
        per = np.stack([self.a * self.w, self.w, self.k, self._kc, self._ks, self.eps, c, s], axis=1)
        self.packed = np.concatenate(([float(n)], per.ravel()))

    @property
    def mean(self) -> None:
        """None: waves have no mean part."""
        return None

    @property
    def hs_realised(self) -> float:
        """4 sqrt(m0) of the realisation, m."""
        return 4.0 * math.sqrt(self.m0)

    def elevation(self, t, x: float = 0.0, y: float = 0.0):
        """Surface elevation zeta (m, positive up) at time(s) t (s) and horizontal position (x, y) (m).

        ``t`` may be an array (a record): the result has its shape.
        """
        t = np.asarray(t, dtype=float)
        base = self.eps - (self._kc * x + self._ks * y)
        if t.ndim == 0:
            return float(np.dot(self.a, np.cos(self.w * float(t) + base)))
        out = np.empty(t.size)
        flat = t.ravel()
        for lo in range(0, flat.size, 4096):
            chunk = flat[lo : lo + 4096]
            out[lo : lo + chunk.size] = np.cos(np.outer(chunk, self.w) + base) @ self.a
        return out.reshape(t.shape)

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Orbital velocity (vx, vy, vz) at t (s) and p (m, NED), m/s, vz positive down.

        The same arithmetic as :meth:`evaluate` (bit for bit the velocity it returns).
        """
        return self.evaluate(t, p)[0]

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(dv/dt (m/s^2), dv/dp (1/s))`` of the orbital velocity at t and p."""
        return self.evaluate(t, p)[1:]

    def evaluate(self, t: float, p: Sequence[float]) -> tuple[Vec3, Vec3, Mat3]:
        """Velocity, its local time derivative and its spatial Jacobian, from one set of phases (:func:`waves_at`)."""
        e = _waves_compiled()(self.packed, 0, float(t), float(p[0]), float(p[1]), float(p[2]))
        return (e[0], e[1], e[2]), (e[3], e[4], e[5]), ((e[6], e[7], e[8]), (e[9], e[10], e[11]), (e[12], e[13], e[14]))

    def describe(self) -> dict:
        """The settings and realisation facts a summary.json shows."""
        return {
            "kind": "waves",
            **self.spectrum.describe(),
            "components": self.components,
            "direction": self.direction,
            "spreading": self.spreading,
            "seed": self.seed,
            "tail": self.tail,
            "m0": self.m0,
            "hs_realised": self.hs_realised,
            "frequencies": [float(self.w.min()), float(self.w.max())],
            "surface": "decay capped at 1 above z = 0 (no stretching)",
        }
