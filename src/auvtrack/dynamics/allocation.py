"""Thrust allocation: thruster forces f for a required generalized force tau, within limits.

Given the thrust configuration matrix B (6 x n, :mod:`auvtrack.kinematics.thrusters`),
limits ``lower <= f <= upper`` and positive weights w:

1. When the least weighted-norm solution of ``B f = tau`` (a weighted
   pseudo-inverse, precomputed) lies within the limits, it is the answer: the
   fast path, one 6-by-n product.
2. Otherwise, if some f within the limits still gives ``B f = tau`` (redundant
   thrusters can share the load differently), the least weighted-norm such f:
   a quadratic programme, solved by DAQP through ``qpsolvers``.
3. Otherwise the bounded least-squares best fit ``min |B f - tau|`` within the
   limits (``scipy.optimize.lsq_linear``), flagged as saturated; of the best
   fits (several when B has a null space) the least weighted-norm one, by the
   quadratic programme of 2 with tau replaced by the best achievable
   ``B f`` (which is unique).

The limits always hold: the result is clipped to them (a no-op up to round-off).
A request outside the range of B (e.g. a sway force for thrusters that cannot
push sideways) is treated through its least-squares projection onto that
range; the part outside is not counted as saturation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from operator import mul

import numpy as np
import qpsolvers
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import lsq_linear

from auvtrack.errors import ConfigError
from auvtrack.kinematics.thrusters import configuration_matrix, thrust_limits

__all__ = ["Allocation", "Allocator"]


@dataclass(frozen=True)
class Allocation:
    """The result of one allocation.

    Attributes
    ----------
    forces : ndarray, shape (n,)
        Thruster forces f, N, within the limits.
    tau : ndarray, shape (6,)
        Generalized force they give, ``B f``: body axes, N and N m about O.
    saturated : bool
        The limits prevented the request (its projection onto the range of B).
    """

    forces: NDArray
    tau: NDArray
    saturated: bool


class Allocator:
    """Allocation for one thruster set, with the pseudo-inverse precomputed.

    Parameters
    ----------
    matrix : array_like, shape (6, n)
        Thrust configuration matrix B (``tau = B f``).
    lower, upper : array_like, shape (n,)
        Thrust limits, N; ``-inf``/``inf`` where there is none; lower < upper.
    weights : array_like, shape (n,), optional
        Positive weights w of the norm ``sum w_i f_i^2`` that is minimised
        (default ones).
    tol : float
        Relative tolerance on ``|B f - tau|`` (to ``1 + |tau|``) under which a
        request counts as met.

    Raises
    ------
    ConfigError
        ``matrix``, ``lower``, ``upper`` or ``weights`` of the wrong shape,
        non-finite B, ``lower >= upper`` or non-positive weights.
    """

    def __init__(self, matrix: ArrayLike, lower: ArrayLike, upper: ArrayLike, weights: ArrayLike | None = None,
                 tol: float = 1e-9):
        b = np.array(matrix, dtype=float)
        if b.ndim != 2 or b.shape[0] != 6 or b.shape[1] == 0 or not np.all(np.isfinite(b)):
            raise ConfigError("matrix", f"expected a finite 6 x n matrix with n >= 1, got shape {b.shape}")
        n = b.shape[1]
        lo, hi = np.array(lower, dtype=float), np.array(upper, dtype=float)
        for name, value in (("lower", lo), ("upper", hi)):
            if value.shape != (n,) or np.any(np.isnan(value)):
                raise ConfigError(name, f"expected {n} numbers (one per thruster), got shape {value.shape}")
        if np.any(lo >= hi):
            raise ConfigError("lower", f"must be below upper for every thruster: {lo.tolist()} vs {hi.tolist()}")
        w = np.ones(n) if weights is None else np.array(weights, dtype=float)
        if w.shape != (n,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ConfigError("weights", f"expected {n} finite numbers > 0")
        self.matrix, self.lower, self.upper, self.weights, self.tol = b, lo, hi, w, float(tol)
        scale = 1.0 / np.sqrt(w)
        # Least weighted-norm solution of B f = tau: f = W^-1/2 pinv(B W^-1/2) tau.
        self.pseudo_inverse = scale[:, None] * np.linalg.pinv(b * scale[None, :])
        self.projection = b @ self.pseudo_inverse  # orthogonal projection onto range(B)
        # The QP's equality block: independent combinations of B's rows only (full row rank, as DAQP wants).
        u, sv, _ = np.linalg.svd(b, full_matrices=False)
        self.rank = int(np.sum(sv > sv[0] * 1e-12)) if sv[0] > 0 else 0
        self._basis = u[:, :self.rank].T
        self._rows = self._basis @ b
        self._hessian, self._zeros = np.diag(w), np.zeros(n)
        self._qp_lower = np.where(np.isfinite(lo), lo, -1e20)
        self._qp_upper = np.where(np.isfinite(hi), hi, 1e20)
        for a in (self.matrix, self.lower, self.upper, self.weights, self.pseudo_inverse, self.projection):
            a.flags.writeable = False
        self._pinv_rows, self._b_rows = self.pseudo_inverse.tolist(), b.tolist()
        self._lower_list, self._upper_list = lo.tolist(), hi.tolist()

    @classmethod
    def from_thrusters(cls, thrusters, weights: ArrayLike | None = None, tol: float = 1e-9) -> Allocator:
        """Allocator for :class:`~auvtrack.kinematics.thrusters.Thruster` objects: B and limits from them."""
        lower, upper = thrust_limits(thrusters)
        return cls(configuration_matrix(thrusters), lower, upper, weights, tol)

    def _met(self, f: NDArray, target: NDArray) -> bool:
        return bool(np.linalg.norm(self.matrix @ f - target) <= self.tol * (1.0 + np.linalg.norm(target)))

    def _least_norm(self, target: NDArray) -> NDArray | None:
        """Least weighted-norm f within the limits with ``B f = target``; None if there is none."""
        f = qpsolvers.solve_qp(self._hessian, self._zeros, A=self._rows, b=self._basis @ target,
                               lb=self._qp_lower, ub=self._qp_upper, solver="daqp")
        if f is None:
            return None
        f = np.clip(f, self.lower, self.upper)
        return f if self._met(f, target) else None

    def __call__(self, tau: ArrayLike) -> Allocation:
        """Allocate ``tau`` (shape (6,), body axes, N and N m about O): see the module's steps."""
        tau = np.asarray(tau, dtype=float)
        if tau.shape != (6,):
            raise ValueError(f"tau must have shape (6,), got {tau.shape}")
        f = self.pseudo_inverse @ tau
        target = self.projection @ tau
        if np.all(f >= self.lower) and np.all(f <= self.upper):
            return Allocation(f, self.matrix @ f, False)
        exact = self._least_norm(target)
        if exact is not None:
            return Allocation(exact, self.matrix @ exact, False)
        lo, hi = self.lower, self.upper
        fit = lsq_linear(self.matrix, target, bounds=(lo, hi), method="bvls", tol=1e-12).x
        fit = np.clip(fit, lo, hi)
        if self.rank < len(fit):  # several best fits: the least-norm one reaching the same B f
            best = self._least_norm(self.matrix @ fit)
            if best is not None:
                fit = best
        achieved = self.matrix @ fit
        return Allocation(fit, achieved, not self._met(fit, target))

    def allocate_list(self, tau: Sequence[float]) -> tuple[list[float], list[float], bool]:
        """:meth:`__call__` for a right-hand side: lists of floats in and out, ``(forces, tau, saturated)``.

        Within the limits this is the pseudo-inverse product in plain Python
        (no arrays built); otherwise it falls back to :meth:`__call__`.
        """
        f = [sum(map(mul, row, tau)) for row in self._pinv_rows]
        if all(lo <= x <= hi for lo, x, hi in zip(self._lower_list, f, self._upper_list)):
            return f, [sum(map(mul, row, f)) for row in self._b_rows], False
        out = self(np.array(tau, dtype=float))
        return out.forces.tolist(), out.tau.tolist(), out.saturated
