"""The dynamic plant: Fossen's model in relative velocity, with the current and thruster lags."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from auvtrack.dynamics.plant import DynamicPlant
from auvtrack.kinematics.rotations import j1
from auvtrack.kinematics.thrusters import Thruster
from auvtrack.ocean.currents import ConstantCurrent
from auvtrack.vehicles.model import VehicleModel


def hull(**kw):
    args = dict(mass=31.0, inertia=[0.11, 3.45, 3.45], r_g=[0.0, 0.0, 0.02], added_mass=[0.9, 29, 29, 0.03, 4.9, 4.9],
                linear_damping=[1.5, 20, 40, 0.5, 10, 5], quadratic_damping=[3, 60, 60, 0.1, 5, 5])
    args.update(kw)
    return VehicleModel(**args)


def test_relative_velocity_state_gives_fossens_acceleration_over_ground():
    """nu_r_dot of the plant plus nu_c_dot equals VehicleModel.acceleration (nu over ground, same tau)."""
    rng = np.random.default_rng(3)
    current = (0.3, -0.2, 0.1)
    plant = DynamicPlant(hull(), ConstantCurrent(current))
    model = plant.model
    for _ in range(10):
        eta, nu_r, tau = rng.normal(size=6) * 0.5, rng.normal(size=6) * 0.5, rng.normal(size=6) * 10
        dx = np.asarray(plant.rhs(0.0, list(eta) + list(nu_r), list(tau)))
        nu_c1 = j1(eta[3:]).T @ current
        nu = nu_r + np.concatenate([nu_c1, np.zeros(3)])
        nu_c_dot = np.concatenate([-np.cross(nu_r[3:], nu_c1), np.zeros(3)])
        np.testing.assert_allclose(dx[6:] + nu_c_dot, model.acceleration(eta, nu, tau, current), rtol=1e-10,
                                   atol=1e-10)
        # eta_dot = J (nu_r + nu_c): the position moves with the water as well.
        np.testing.assert_allclose(dx[:3], j1(eta[3:]) @ nu[:3], rtol=1e-12, atol=1e-12)


def test_a_passive_vehicle_at_rest_in_the_water_drifts_with_the_current():
    """Neutral buoyancy, CG under CB, level, nu_r = 0, no thrust: x(t) = x0 + v_c t exactly."""
    current = (0.1, 0.05, -0.02)
    plant = DynamicPlant(hull(), ConstantCurrent(current))
    x0 = plant.initial_state([1.0, 2.0, 3.0, 0.0, 0.0, 0.4])
    sol = solve_ivp(lambda t, x: plant.rhs(t, x.tolist(), [0.0] * 6), (0, 20), x0, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(sol.y[:3, -1], np.array([1.0, 2.0, 3.0]) + 20 * np.array(current), atol=1e-9)
    np.testing.assert_allclose(sol.y[6:, -1], 0.0, atol=1e-10)


def test_thruster_time_constant_is_a_first_order_lag():
    """f(t) = f_cmd (1 - exp(-t/T)) for a step command; tau = B f."""
    th = (Thruster((-0.6, 0.0, 0.0), (1.0, 0.0, 0.0), max_thrust=50.0, time_constant=0.5),
          Thruster((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), max_thrust=50.0))
    plant = DynamicPlant(hull(), ConstantCurrent(), th)
    assert plant.state_names[-1] == "thrust_1" and len(plant.state_names) == 13
    x0 = plant.initial_state([0.0] * 6)
    sol = solve_ivp(lambda t, x: plant.rhs(t, x.tolist(), [20.0, 5.0]), (0, 1.0), x0, rtol=1e-10, atol=1e-12,
                    dense_output=True)
    for t in (0.1, 0.5, 1.0):
        assert sol.sol(t)[12] == pytest.approx(20.0 * (1 - np.exp(-t / 0.5)), rel=1e-7)
    x = sol.y[:, -1].tolist()
    np.testing.assert_allclose(plant.tau(x, [20.0, 5.0]), [x[12], 0, 5.0, 0, 0, 0], atol=1e-12)
