"""Allocation: exact and least-norm when feasible, limits always, best fit no worse than independent solvers."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import minimize

from auvtrack.dynamics.allocation import Allocator
from auvtrack.errors import ConfigError
from auvtrack.kinematics.thrusters import Thruster, configuration_matrix


def random_case(rng, n: int):
    b = rng.normal(size=(6, n))
    upper = rng.uniform(5, 40, n)
    lower = -rng.uniform(5, 40, n)
    return b, lower, upper


def kkt_violation(b, lower, upper, f, tau, weights=None) -> float:
    """How far f is from optimal for min |B f - tau|^2 within the box (0 at the optimum)."""
    g = b.T @ (b @ f - tau)
    at_lo, at_hi = np.isclose(f, lower, atol=1e-9), np.isclose(f, upper, atol=1e-9)
    bad = np.where(at_lo, np.minimum(g, 0), np.where(at_hi, np.maximum(g, 0), g))
    return float(np.abs(bad).max())


def brute_force_best_fit(b, lower, upper, tau) -> float:
    """Exact bounded least squares by enumerating which thrusters sit at a limit (3^n cases)."""
    n = b.shape[1]
    best = np.inf
    for choice in itertools.product((0, 1, 2), repeat=n):
        f = np.where(np.array(choice) == 0, lower, upper).astype(float)
        free = np.array(choice) == 2
        if free.any():
            rhs = tau - b[:, ~free] @ f[~free]
            f[free] = np.linalg.lstsq(b[:, free], rhs, rcond=None)[0]
            if np.any(f < lower - 1e-12) or np.any(f > upper + 1e-12):
                continue
        best = min(best, float(np.linalg.norm(b @ f - tau)))
    return best


def slsqp_least_norm(b, lower, upper, tau, x0):
    """Independent least-norm solver: SLSQP with the equality B f = tau and the bounds."""
    return minimize(lambda f: f @ f, x0, jac=lambda f: 2 * f, method="SLSQP", bounds=list(zip(lower, upper)),
                    constraints=[{"type": "eq", "fun": lambda f: b @ f - tau, "jac": lambda f: b}],
                    options={"ftol": 1e-12, "maxiter": 500})


def slsqp_best_fit(b, lower, upper, tau, x0) -> float:
    """Independent bounded least squares by SLSQP: the residual |B f - tau| it reaches."""
    ref = minimize(lambda f: 0.5 * np.sum((b @ f - tau) ** 2), x0, jac=lambda f: b.T @ (b @ f - tau),
                   method="SLSQP", bounds=list(zip(lower, upper)), options={"ftol": 1e-14, "maxiter": 500})
    return float(np.linalg.norm(b @ ref.x - tau))


def test_within_limits_it_is_the_least_norm_solution_in_closed_form():
    rng = np.random.default_rng(0)
    for n in (6, 8):
        b, _, _ = random_case(rng, n)
        w = rng.uniform(0.5, 2.0, n)
        alloc = Allocator(b, -1e3 * np.ones(n), 1e3 * np.ones(n), weights=w)
        tau = rng.normal(size=6)
        out = alloc(tau)
        winv = np.diag(1 / w)
        expected = winv @ b.T @ np.linalg.solve(b @ winv @ b.T, tau)  # least weighted norm, Lagrange
        np.testing.assert_allclose(out.forces, expected, atol=1e-10)
        np.testing.assert_allclose(out.tau, tau, atol=1e-10)
        assert not out.saturated


def test_feasible_requests_are_met_exactly_with_the_least_norm_within_limits():
    # Hundreds of random redundant sets; tau made from forces inside the limits, so always feasible.
    rng = np.random.default_rng(1)
    for k in range(200):
        b, lower, upper = random_case(rng, 8)
        alloc = Allocator(b, lower, upper)
        f_true = rng.uniform(lower, upper) * rng.uniform(0.3, 1.0)
        tau = b @ f_true
        out = alloc(tau)
        assert np.all(out.forces >= lower) and np.all(out.forces <= upper)
        np.testing.assert_allclose(out.tau, tau, atol=1e-8 * (1 + np.linalg.norm(tau)))
        assert not out.saturated
        if k < 40:  # independent least-norm solver: SLSQP with the equality and the bounds
            ref = slsqp_least_norm(b, lower, upper, tau, f_true)
            assert ref.success
            assert out.forces @ out.forces <= ref.x @ ref.x * (1 + 1e-7) + 1e-9


def test_infeasible_requests_are_the_best_fit_no_worse_than_independent_solvers():
    rng = np.random.default_rng(2)
    saturated = 0
    for k in range(200):
        n = (4, 5, 6, 8)[k % 4]
        b, lower, upper = random_case(rng, n)
        alloc = Allocator(b, lower, upper)
        tau = rng.normal(size=6) * rng.uniform(10, 300)
        out = alloc(tau)
        assert np.all(out.forces >= lower) and np.all(out.forces <= upper)
        np.testing.assert_allclose(out.tau, b @ out.forces, atol=1e-12 * (1 + np.linalg.norm(tau)))
        target = alloc.projection @ tau
        residual = np.linalg.norm(out.tau - tau)
        assert kkt_violation(b, lower, upper, out.forces, tau) < 1e-7 * (1 + np.linalg.norm(tau))
        saturated += out.saturated
        if out.saturated:
            assert np.linalg.norm(out.tau - target) > 1e-6
        if n == 4:
            assert residual <= brute_force_best_fit(b, lower, upper, tau) * (1 + 1e-9) + 1e-9
        elif k % 12 in (1, 2, 3):
            x0 = np.clip(alloc.pseudo_inverse @ tau, lower, upper)
            assert residual <= slsqp_best_fit(b, lower, upper, tau, x0) * (1 + 1e-9) + 1e-9
    assert saturated > 120  # the cases really were infeasible


def test_four_aft_thrusters_surge_saturates_at_four_times_the_limit():
    # Figure 6 layout by hand: 150 N of surge with 25 N thrusters gives 100 N, the moments stay zero.
    thrusters = [Thruster((-0.6, y, z), (1, 0, 0), 25.0, -20.0) for y, z in
                 ((-0.15, 0), (0.15, 0), (0, -0.15), (0, 0.15))]
    alloc = Allocator.from_thrusters(thrusters)
    out = alloc([150.0, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(out.forces, 25.0)
    np.testing.assert_allclose(out.tau, [100, 0, 0, 0, 0, 0], atol=1e-9)
    assert out.saturated
    # 2 N m of yaw: a port thruster pushing forward turns the bow to starboard, N = 0.15 (f1 - f2) = 2,
    # shared equally (the least norm).
    out = alloc([0, 0, 0, 0, 0, 2.0])
    np.testing.assert_allclose(out.forces, [2 / 0.3, -2 / 0.3, 0, 0], atol=1e-12)
    assert not out.saturated
    # A sway request cannot be met by any forces: projected away, not counted as saturation.
    out = alloc([10.0, 5.0, 0, 0, 0, 0])
    np.testing.assert_allclose(out.tau, [10, 0, 0, 0, 0, 0], atol=1e-9)
    assert not out.saturated
    assert np.all(out.forces <= 25) and np.all(out.forces >= -20)


def test_reverse_limit_redistributes_to_the_redundant_thrusters():
    # Two thrusters on one axis, the second weak astern: -30 N splits -15/-15 unbounded, but thruster 2
    # stops at -5, so thruster 1 takes -25 (the least-norm feasible solution, not clipping).
    thrusters = [Thruster((0, 0, 0), (1, 0, 0), 30.0), Thruster((0, 0, 0), (1, 0, 0), 30.0, -5.0)]
    out = Allocator.from_thrusters(thrusters)([-30.0, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(out.forces, [-25.0, -5.0], atol=1e-9)
    assert not out.saturated


@pytest.mark.parametrize("args, key", [
    ((np.ones((5, 3)), -np.ones(3), np.ones(3)), "matrix"),
    ((np.ones((6, 3)), -np.ones(2), np.ones(3)), "lower"),
    ((np.ones((6, 3)), np.ones(3), np.ones(3)), "lower"),
    ((np.ones((6, 3)), -np.ones(3), np.ones(3), [1, 0, 1]), "weights"),
])
def test_constructor_names_the_bad_argument(args, key):
    with pytest.raises(ConfigError) as err:
        Allocator(*args)
    assert err.value.key == key


def test_unlimited_thrusters_allocate_by_pseudo_inverse():
    th = [Thruster((0, 0.2, 0), (1, 0, 0)), Thruster((0, -0.2, 0), (1, 0, 0))]
    alloc = Allocator.from_thrusters(th)
    out = alloc([1000.0, 0, 0, 0, 0, 100.0])
    np.testing.assert_allclose(configuration_matrix(th) @ out.forces, [1000, 0, 0, 0, 0, 100], atol=1e-9)


def test_the_list_kernel_gives_the_same_allocation():
    rng = np.random.default_rng(3)
    b, lower, upper = random_case(rng, 8)
    alloc = Allocator(b, lower, upper)
    for scale in (1.0, 300.0):  # within limits (fast path) and saturated (fallback)
        tau = rng.normal(size=6) * scale
        forces, achieved, saturated = alloc.allocate_list(tau.tolist())
        out = alloc(tau)
        np.testing.assert_allclose(forces, out.forces, atol=1e-12)
        np.testing.assert_allclose(achieved, out.tau, atol=1e-12)
        assert saturated == out.saturated == (scale > 1)
