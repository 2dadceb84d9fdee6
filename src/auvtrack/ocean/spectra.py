"""Wave spectra in terms of significant wave height and peak period, with their moments.

Frequencies w in rad/s, densities S(w) in m^2 s, deep water (Fossen 2021, sec. 10.2, wave spectra; MSS
``LIBRARY/environment/waveSpectrum.m``, types 3 and 7).

* Pierson-Moskowitz (modified, in hs and w_p = 2 pi / tp):
  ``S(w) = (5/16) hs^2 w_p^4 w^-5 exp(-(5/4) (w_p / w)^4)``, whose zeroth moment is exactly
  hs^2 / 16 (its cumulative energy is ``m0 exp(-(5/4)(w_p/w)^4)``).
* JONSWAP: ``S_J(w) = A S_PM(w) gamma^r``, ``r = exp(-(w - w_p)^2 / (2 s^2 w_p^2))``, s = 0.07 for
  w <= w_p and 0.09 above. DNV-RP-C205's ``A_gamma = 1 - 0.287 ln gamma`` (MSS's conversion
  factor) gives m0 within 0.3 % of hs^2 / 16 for 1 <= gamma <= 5 and 1.8 % low at gamma = 7; by default (``normalise =
  "exact"``) A is instead computed by quadrature so that m0 = hs^2 / 16 to quadrature accuracy
  (``normalise = "dnv"`` keeps A_gamma).

Spectral moments ``m_n = int_0^inf w^n S(w) dw`` are computed with :func:`scipy.integrate.quad`.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad

from auvtrack.errors import ConfigError
from auvtrack.ocean.field import finite

__all__ = ["Spectrum", "PiersonMoskowitz", "Jonswap", "make_spectrum", "SPECTRA", "G"]

SPECTRA = ("pierson-moskowitz", "jonswap")
#: Largest significant height accepted, m: the highest sea states measured have hs under 20 m (single waves
#: about 30 m).
MAX_HS = 30.0
#: Longest peak period accepted, s: the longest swell measured has periods of 25-30 s.
MAX_TP = 30.0
#: Steepest sea accepted, hs / lambda_p with the deep-water peak wavelength lambda_p = g tp^2 / (2 pi): a wave
#: steeper than 1/7 breaks (Michell 1893); design sea states stay below 1/15 (DNV-RP-C205, sec. 3.5.5).
MAX_STEEPNESS = 1.0 / 7.0
G = 9.81
"""Acceleration of gravity, m/s^2 (MSS's value): the deep-water dispersion w^2 = g k, the steepness bound."""


class Spectrum:
    """A one-sided wave spectrum S(w) (m^2 s) of significant height hs (m) and peak period tp (s).

    Subclasses define :meth:`density`.
    """

    name = "spectrum"

    def __init__(self, hs: float, tp: float, key: str = "waves"):
        self.key = key
        self.hs = finite(hs, f"{key}.hs", positive=True)
        self.tp = finite(tp, f"{key}.tp", positive=True)
        if self.hs > MAX_HS:
            raise ConfigError(f"{key}.hs", f"{self.hs:g} m is above {MAX_HS:g} m (the highest sea states measured "
                              "have significant heights under 20 m)")
        if self.tp > MAX_TP:
            raise ConfigError(f"{key}.tp", f"{self.tp:g} s is above {MAX_TP:g} s (the longest swell has peak "
                              "periods of 25-30 s)")
        steepness = self.hs / (G * self.tp**2 / (2.0 * math.pi))
        if steepness > MAX_STEEPNESS:
            shortest = math.sqrt(2.0 * math.pi * self.hs / (G * MAX_STEEPNESS))
            raise ConfigError(f"{key}.tp", f"{self.tp:g} s with hs = {self.hs:g} m makes a sea steeper than waves can "
                              f"be (hs over the peak wavelength {steepness:.3g}, above 1/7: they break); give tp >= "
                              f"{shortest:.3g} s")

    @property
    def peak_frequency(self) -> float:
        """w_p = 2 pi / tp, rad/s."""
        return 2.0 * math.pi / self.tp

    @property
    def m0_nominal(self) -> float:
        """hs^2 / 16, m^2: the zeroth moment the spectrum is meant to have."""
        return self.hs * self.hs / 16.0

    def density(self, w) -> np.ndarray:
        """S(w), m^2 s, for w (rad/s, float or array); 0 for w <= 0."""
        raise NotImplementedError

    def moment(self, n: int = 0) -> float:
        """m_n = int_0^inf w^n S(w) dw (m^2 rad^n / s^n), by adaptive quadrature.

        Split at w_p / 2, w_p and 2 w_p so that the peak is resolved; converges for n < 4
        (the tail decays as w^-5).
        """
        wp = self.peak_frequency

        def f(w: float) -> float:
            return float(w**n * self.density(w))

        edges = [0.0, 0.5 * wp, wp, 2.0 * wp]
        total = sum(quad(f, a, b, limit=200, epsabs=0.0, epsrel=1e-11)[0] for a, b in zip(edges[:-1], edges[1:]))
        return total + quad(f, edges[-1], math.inf, limit=200, epsabs=0.0, epsrel=1e-11)[0]

    def describe(self) -> dict:
        """The settings and realisation facts a summary.json shows."""
        return {"spectrum": self.name, "hs": self.hs, "tp": self.tp}


def _pm(hs: float, wp: float, w: np.ndarray) -> np.ndarray:
    out = np.zeros_like(w)
    pos = w > 0.0
    x = w[pos]
    out[pos] = (5.0 / 16.0) * hs * hs * wp**4 * x**-5 * np.exp(-1.25 * (wp / x) ** 4)
    return out


class PiersonMoskowitz(Spectrum):
    """Modified Pierson-Moskowitz spectrum in hs (m) and tp (s) (MSS waveSpectrum type 3, T0 = tp).

    Parameters
    ----------
    hs : float
        Significant wave height, m, > 0 (``<key>.hs``).
    tp : float
        Peak (modal) period, s, > 0 (``<key>.tp``).
    key : str
        Prefix of the keys named in messages.
    """

    name = "pierson-moskowitz"

    def density(self, w) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        return _pm(self.hs, self.peak_frequency, np.atleast_1d(w)).reshape(w.shape)


class Jonswap(Spectrum):
    """JONSWAP spectrum in hs (m), tp (s) and peak enhancement gamma (MSS waveSpectrum type 7).

    Parameters
    ----------
    hs, tp : float
        As :class:`PiersonMoskowitz`.
    gamma : float
        Peak enhancement factor, 1 <= gamma <= 7 (``<key>.gamma``; DNV's range of validity; 3.3 is
        the mean JONSWAP value, 1 gives Pierson-Moskowitz).
    normalise : {"exact", "dnv"}
        "exact": scale so that m0 = hs^2 / 16 (quadrature at construction); "dnv": the factor
        A_gamma = 1 - 0.287 ln gamma (``<key>.normalise``).
    key : str
        Prefix of the keys named in messages.

    Attributes
    ----------
    a_gamma : float
        DNV's 1 - 0.287 ln gamma.
    scale : float
        The factor A in use.
    """

    name = "jonswap"

    def __init__(self, hs: float, tp: float, gamma: float = 3.3, normalise: str = "exact", key: str = "waves"):
        super().__init__(hs, tp, key)
        self.gamma = finite(gamma, f"{key}.gamma")
        if not 1.0 <= self.gamma <= 7.0:
            raise ConfigError(f"{key}.gamma", f"must be within [1, 7] (DNV-RP-C205), got {gamma!r}")
        if normalise not in ("exact", "dnv"):
            raise ConfigError(f"{key}.normalise", f"expected 'exact' or 'dnv', got {normalise!r}")
        self.normalise = normalise
        self.a_gamma = 1.0 - 0.287 * math.log(self.gamma)
        self.scale = 1.0
        if normalise == "exact":
            self.scale = self.m0_nominal / self.moment(0)
        else:
            self.scale = self.a_gamma

    def density(self, w) -> np.ndarray:
        w = np.asarray(w, dtype=float)
        x = np.atleast_1d(w)
        wp = self.peak_frequency
        s = np.where(x <= wp, 0.07, 0.09)
        r = np.exp(-((x - wp) ** 2) / (2.0 * s * s * wp * wp))
        return (self.scale * _pm(self.hs, wp, x) * self.gamma**r).reshape(w.shape)

    def describe(self) -> dict:
        """The settings and realisation facts a summary.json shows."""
        return {**super().describe(), "gamma": self.gamma, "normalise": self.normalise, "scale": self.scale}


def make_spectrum(
    name: str, hs: float, tp: float, gamma: float | None = None, normalise: str = "exact", key: str = "waves"
) -> Spectrum:
    """The spectrum called ``name`` (``"jonswap"`` or ``"pierson-moskowitz"``).

    Raises
    ------
    ConfigError
        ``<key>.spectrum`` for another name, ``<key>.gamma`` given with Pierson-Moskowitz.
    """
    if name == "jonswap":
        return Jonswap(hs, tp, 3.3 if gamma is None else gamma, normalise, key)
    if name == "pierson-moskowitz":
        if gamma is not None:
            raise ConfigError(f"{key}.gamma", "gamma belongs to the JONSWAP spectrum, not Pierson-Moskowitz")
        return PiersonMoskowitz(hs, tp, key)
    raise ConfigError(f"{key}.spectrum", f"expected one of {', '.join(SPECTRA)}, got {name!r}")
