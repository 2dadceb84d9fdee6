"""Consistency of a filter: NEES, NIS and their two-sided chi-square tests over N runs.

Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to Tracking and Navigation* (2001),
sec. 5.4.2 (NEES) and 5.4.3 (NIS). For one run, ``eps_k = dx_k^T P_k^-1 dx_k`` with dx_k the
true error (:func:`auvtrack.navigation.error_state.difference`: truth minus estimate, the attitude
as the rotation vector ``Log(q_hat^* (x) q)`` of the filter's local convention) is chi-square with
n degrees of freedom when the filter is consistent; over N independent runs ``N eps_bar_k`` is
chi-square with N n degrees of freedom, so the averaged ``eps_bar_k`` should lie in
``[chi2.ppf(a/2, N n) / N, chi2.ppf(1 - a/2, N n) / N]`` (a = 1 - confidence) for about the
``confidence`` fraction of the samples k. The NIS ``nu^T S^-1 nu`` of an update is tested alike
with n the measurement's dimension.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import gammaincinv

__all__ = ["normalised_square", "nees", "nis", "chi2_interval", "fraction_inside", "ConsistencyCheck", "check_runs"]


def normalised_square(x: ArrayLike, covariance: ArrayLike) -> NDArray:
    """``x^T C^-1 x`` per sample: x of shape (..., n), C of shape (..., n, n); shape (...)."""
    xs = np.asarray(x, dtype=float)
    c = np.asarray(covariance, dtype=float)
    return np.einsum("...i,...i->...", xs, np.linalg.solve(c, xs[..., None])[..., 0])


def nees(error: ArrayLike, covariance: ArrayLike) -> NDArray:
    """The normalised estimation error squared, shape (...), of true errors (..., 15) and P (..., 15, 15)."""
    return normalised_square(error, covariance)


def nis(residual: ArrayLike, S: ArrayLike) -> NDArray:
    """The normalised innovation squared, shape (...), of innovations (..., m) and their S (..., m, m)."""
    return normalised_square(residual, S)


def chi2_interval(dof: int, runs: int, confidence: float = 0.95) -> tuple[float, float]:
    """The two-sided ``confidence`` interval of a statistic averaged over ``runs`` runs, each chi-square(dof)."""
    a = 1.0 - confidence
    # the chi-square quantile, as scipy.stats.chi2.ppf computes it, without importing scipy.stats (0.3 s)
    return (2.0 * float(gammaincinv(0.5 * runs * dof, 0.5 * a)) / runs,
            2.0 * float(gammaincinv(0.5 * runs * dof, 1.0 - 0.5 * a)) / runs)


def fraction_inside(values: ArrayLike, low: float, high: float) -> float:
    """The fraction of the samples inside ``[low, high]`` (NaN samples ignored)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(np.mean((v >= low) & (v <= high))) if v.size else float("nan")


@dataclass(frozen=True)
class ConsistencyCheck:
    """The averaged statistic per sample, its interval, and the fraction of samples inside (and above)."""

    mean: NDArray
    low: float
    high: float
    inside: float
    above: float


def check_runs(values: ArrayLike, dof: int, confidence: float = 0.95) -> ConsistencyCheck:
    """The chi-square test of a statistic over runs: ``values`` of shape (runs, samples), each chi-square(dof)."""
    v = np.asarray(values, dtype=float)
    mean = v.mean(axis=0)
    low, high = chi2_interval(dof, v.shape[0], confidence)
    finite = mean[np.isfinite(mean)]
    return ConsistencyCheck(mean, low, high, fraction_inside(mean, low, high),
                            float(np.mean(finite > high)) if finite.size else float("nan"))
