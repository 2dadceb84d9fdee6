"""Helpers of the dynamics tests: a float right-hand side, free oscillations, the energy balance."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from auvtrack.kinematics.rotations import j1


def pose_rate(eta, nu) -> list[float]:
    """eta_dot = J(eta) nu on floats (the same as kinematics.jacobian, without building arrays)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = j1(eta[3:6]).tolist()
    u, v, w, p, q, r = nu
    sf, cf, tt, ct = math.sin(eta[3]), math.cos(eta[3]), math.tan(eta[4]), math.cos(eta[4])
    return [r00 * u + r01 * v + r02 * w, r10 * u + r11 * v + r12 * w, r20 * u + r21 * v + r22 * w,
            p + (sf * q + cf * r) * tt, cf * q - sf * r, (sf * q + cf * r) / ct]


def closed_rhs(model, tau=(0.0,) * 6, current=None, extra=None):
    """f(t, x) of (eta, nu) under constant tau, with optional extra states."""
    tau = list(tau)

    def f(t, x):
        x = x.tolist()
        eta, nu = x[:6], x[6:12]
        out = pose_rate(eta, nu) + model.acceleration_list(eta, nu, tau, current)
        return out + extra(nu) if extra else out
    return f


def free_frequency(model, axis: int, amplitude: float = 0.01) -> float:
    """Angular frequency of a free small oscillation of phi (axis 3) or theta (axis 4), no damping."""
    eta0 = np.zeros(6)
    eta0[axis] = amplitude

    f = closed_rhs(model)
    guess = 2 * np.pi / np.sqrt(abs(model.weight * (model.r_g[2] - model.r_b[2]) / model.mass_matrix[axis, axis]))
    sol = solve_ivp(f, (0, 4.3 * guess), np.concatenate([eta0, np.zeros(6)]), method="DOP853", rtol=1e-11,
                    atol=1e-13, dense_output=True)
    t = np.linspace(0, 4.3 * guess, 2000)
    y = sol.sol(t)[axis]
    roots = [brentq(lambda s: sol.sol(s)[axis], t[k], t[k + 1]) for k in range(len(t) - 1) if y[k] * y[k + 1] < 0]
    return np.pi / np.mean(np.diff(roots))


def energy_balance(model, x0, t_end: float, samples: int = 400):
    """Kinetic plus potential energy, and the integral of nu^T D(nu) nu, along a passive motion from x0.

    Returns
    -------
    energy, dissipated : ndarray, shape (samples,)
        J, at evenly spaced times from 0 to t_end (no thrust, no current).
    """
    d_lin, d_quad = model.linear_damping.tolist(), model.quadratic_damping.tolist()

    def dissipation(nu):  # nu^T (D_lin + D_quad diag(|nu|)) nu, summed by hand
        return [sum(nu[i] * (d_lin[i][j] + d_quad[i][j] * abs(nu[j])) * nu[j] for i in range(6) for j in range(6))]

    f = closed_rhs(model, extra=dissipation)
    sol = solve_ivp(f, (0, t_end), list(x0) + [0.0], method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    x = sol.sol(np.linspace(0, t_end, samples))
    energy = np.array([model.kinetic_energy(x[6:12, k]) + model.potential_energy(x[:6, k]) for k in range(samples)])
    return energy, x[12]
