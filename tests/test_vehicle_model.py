"""The generic 6-DOF model against its matrix form, energy balance, linearised oscillations and Galilean invariance."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from auvtrack.errors import ConfigError
from auvtrack.kinematics.rotations import j1, jacobian
from auvtrack.vehicles.model import VehicleModel
from dynamics_helpers import closed_rhs, energy_balance, free_frequency

six = st.lists(st.floats(-2, 2), min_size=6, max_size=6).map(np.array)


@lru_cache
def random_model(seed: int, *, full: bool = True, neutral: bool = False, damping: bool = True) -> VehicleModel:
    """A vehicle with full (coupled) added mass and damping matrices, O away from the CG."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(6, 6))
    added = a @ a.T * 2 if full else rng.uniform(1, 20, 6)
    lin = rng.normal(size=(6, 6))
    lin = lin @ lin.T if full else rng.uniform(0, 10, 6)  # symmetric PSD: dissipative
    quad = rng.uniform(0, 30, 6)
    return VehicleModel(25.0, [0.4, 2.5, 2.7], [0.05, -0.02, 0.04] if not neutral else [0.0, 0.0, 0.04],
                        [0.0, 0.0, -0.01] if neutral else [0.03, 0.01, -0.02], gravity=9.81,
                        buoyancy=None if neutral else 240.0, added_mass=added,
                        linear_damping=lin if damping else np.zeros(6), quadratic_damping=quad if damping else 0 * quad)


@pytest.mark.parametrize("full", [True, False])
@given(eta=six, nu=six, tau=six)
@settings(max_examples=25, deadline=None)
def test_fast_kernels_equal_the_matrix_form(full, eta, nu, tau):
    model = random_model(3, full=full)
    m = model.mass_matrix
    expected = model.coriolis(nu) @ nu + model.damping(nu) @ nu + model.restoring(eta)
    np.testing.assert_allclose(model.forces(eta, nu), expected, atol=1e-10)
    np.testing.assert_allclose(m @ model.relative_acceleration(eta, nu, tau), tau - expected, atol=1e-9)
    assert np.allclose(m, m.T) and np.all(np.linalg.eigvalsh(m) > 0)


@given(nu=six)
@settings(max_examples=25, deadline=None)
def test_coriolis_does_no_work(nu):
    model = random_model(4, damping=False, neutral=True)
    level = np.zeros(6)
    c_nu = model.forces(level, nu) - model.restoring(level)
    assert abs(nu @ c_nu) < 1e-11 * (1 + nu @ model.mass_matrix @ nu)
    c = model.coriolis(nu)
    np.testing.assert_allclose(c, -c.T, atol=1e-12)


def test_a_passive_vehicle_loses_energy_at_the_rate_of_its_damping():
    model = random_model(5, neutral=True)
    x0 = [0, 0, 5, 0.4, -0.3, 1.0, 0.8, -0.5, 0.3, 0.6, -0.4, 0.5]
    energy, dissipated = energy_balance(model, x0, 20.0)
    assert np.all(np.diff(energy) < 1e-12)  # monotone
    assert energy[0] - energy[-1] > 0.5 * energy[0]  # and really dissipating
    np.testing.assert_allclose(energy[0] - energy, dissipated, atol=1e-8 * energy[0])


def test_the_potential_energy_is_the_work_of_the_restoring_forces():
    # dU/dt along any motion equals nu^T g(eta), W != B and CG and CB anywhere.
    model = random_model(6)
    rng = np.random.default_rng(0)
    for _ in range(20):
        eta, nu = rng.normal(size=6), rng.normal(size=6)
        h = 1e-6
        eta_dot = jacobian(eta[3:]) @ nu
        du = (model.potential_energy(eta + h * eta_dot) - model.potential_energy(eta - h * eta_dot)) / (2 * h)
        assert du == pytest.approx(nu @ model.restoring(eta), abs=1e-6)


def test_small_roll_and_pitch_oscillate_at_the_metacentric_frequency():
    # O at the CG, CB 3 cm above it, neutrally buoyant, no damping: w = sqrt(W (z_g - z_b) / M_ii).
    model = VehicleModel(20.0, [0.3, 1.8, 2.0], [0, 0, 0], [0, 0, -0.03], added_mass=[5, 12, 12, 0.05, 1.1, 1.1])
    bg = model.r_g[2] - model.r_b[2]
    for axis in (3, 4):
        expected = np.sqrt(model.weight * bg / model.mass_matrix[axis, axis])
        assert free_frequency(model, axis) == pytest.approx(expected, rel=1e-4)


def test_with_o_above_the_cg_roll_couples_with_sway_as_the_linearisation_says():
    # O 2 cm above the CG (a hull model's CO): M_24 = -m z_g couples sway and roll, and with sway free
    # the roll inertia is M_44 - M_24^2 / M_22 (and pitch: M_55 - M_15^2 / M_11).
    model = VehicleModel(31.0, [0.11, 4.0, 4.0], [0, 0, 0.02], [0, 0, 0], added_mass=[1.5, 29, 29, 0.03, 3.3, 3.3])
    m, w_bg = model.mass_matrix, model.weight * 0.02
    assert m[1, 3] == pytest.approx(-31.0 * 0.02)
    roll = np.sqrt(w_bg / (m[3, 3] - m[1, 3] ** 2 / m[1, 1]))
    pitch = np.sqrt(w_bg / (m[4, 4] - m[0, 4] ** 2 / m[0, 0]))
    assert free_frequency(model, 3) == pytest.approx(roll, rel=1e-4)
    assert free_frequency(model, 4) == pytest.approx(pitch, rel=1e-4)


def test_a_constant_current_carries_the_motion_relative_to_the_water():
    # Galilean invariance: with a uniform constant current v_c the motion is the still-water motion
    # (from the same relative velocity) carried along by v_c t.
    model = random_model(7)
    vc = np.array([0.3, -0.2, 0.1])
    tau = np.array([5.0, -3.0, 2.0, 0.5, -0.4, 0.8])
    eta0 = np.array([1.0, 2.0, 3.0, 0.2, -0.1, 0.7])
    nu_r0 = np.array([0.5, 0.1, -0.2, 0.3, 0.2, -0.4])

    def f(current):
        return closed_rhs(model, tau, current)

    nu0 = nu_r0 + np.concatenate([j1(eta0[3:]).T @ vc, np.zeros(3)])
    kw = dict(method="DOP853", rtol=1e-11, atol=1e-12)
    still = solve_ivp(f(None), (0, 8), np.concatenate([eta0, nu_r0]), **kw).y[:, -1]
    moving = solve_ivp(f(vc.tolist()), (0, 8), np.concatenate([eta0, nu0]), **kw).y[:, -1]
    np.testing.assert_allclose(moving[:3], still[:3] + 8 * vc, atol=1e-8)
    np.testing.assert_allclose(moving[3:6], still[3:6], atol=1e-8)
    nu_c = np.concatenate([j1(moving[3:6]).T @ vc, np.zeros(3)])
    np.testing.assert_allclose(moving[6:] - nu_c, still[6:], atol=1e-8)


def test_a_changing_current_adds_its_rate_in_body_axes():
    # nu_dot - nu_r_dot = d/dt (J1(eta(t))^T v_c(t)) along the motion, differentiated numerically.
    model = random_model(8)
    rng = np.random.default_rng(1)
    for _ in range(10):
        eta, nu, tau = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
        vc, vc_dot = rng.normal(size=3), rng.normal(size=3)
        h = 1e-6
        eta_dot = jacobian(eta[3:]) @ nu

        def nu_c1(s, eta=eta, eta_dot=eta_dot, vc=vc, vc_dot=vc_dot):
            return j1(eta[3:] + s * eta_dot[3:]).T @ (vc + s * vc_dot)

        expected = (nu_c1(h) - nu_c1(-h)) / (2 * h)
        nu_r = nu - np.concatenate([nu_c1(0.0), np.zeros(3)])
        diff = model.acceleration(eta, nu, tau, vc, vc_dot) - model.relative_acceleration(eta, nu_r, tau)
        np.testing.assert_allclose(diff[:3], expected, atol=1e-7)
        np.testing.assert_allclose(diff[3:], 0, atol=1e-12)


@pytest.mark.parametrize("kwargs, key", [
    (dict(mass=0.0), "mass"),
    (dict(mass=-3), "mass"),
    (dict(inertia=[1, -1, 1]), "inertia"),
    (dict(added_mass=[-100, 0, 0, 0, 0, 0]), "added_mass"),
    (dict(added_mass=np.triu(np.ones((6, 6)))), "added_mass"),
    (dict(linear_damping=[1, 2, 3]), "linear_damping"),
    (dict(quadratic_damping=[-1, 0, 0, 0, 0, 0]), "quadratic_damping"),
    (dict(buoyancy=100.0, volume=0.01), "buoyancy"),
    (dict(volume=0.0), "volume"),
    (dict(r_g=[0, 0]), "r_g"),
])
def test_constructor_names_the_bad_argument(kwargs, key):
    args = dict(mass=10.0, inertia=[1, 1, 1]) | kwargs
    with pytest.raises(ConfigError) as err:
        VehicleModel(**args)
    assert err.value.key == key


def test_buoyancy_from_volume_and_default_neutral():
    assert VehicleModel(10.0, [1, 1, 1], volume=0.01, rho=1000, gravity=9.8).buoyancy == pytest.approx(98.0)
    neutral = VehicleModel(10.0, [1, 1, 1], gravity=9.8)
    assert neutral.buoyancy == neutral.weight == pytest.approx(98.0)


def test_a_scaled_model_scales_each_part():
    model = random_model(9)
    s = model.scaled(mass=1.2, added_mass=0.8, damping=1.5, buoyancy=0.9)
    np.testing.assert_allclose(s.mass_matrix, 1.2 * model.rigid_body_mass + 0.8 * model.added_mass)
    np.testing.assert_allclose(s.damping([0.3, 0.2, -0.1, 0.1, 0.4, -0.2]),
                               1.5 * model.damping([0.3, 0.2, -0.1, 0.1, 0.4, -0.2]))
    assert s.weight == pytest.approx(1.2 * model.weight) and s.buoyancy == pytest.approx(0.9 * model.buoyancy)
    with pytest.raises(ConfigError) as err:
        model.scaled(damping=0.0)
    assert err.value.key == "damping"


_STILL = {"eta": [0.0] * 6, "nu": [0.0] * 6, "tau": [0.0] * 6}
_RELATIVE = {"eta": [0.0] * 6, "nu_r": [0.0] * 6, "tau": [0.0] * 6}


@pytest.mark.parametrize("method, args, bad", [
    ("acceleration", _STILL, ("tau", [0.0, 0.0])),
    ("acceleration", _STILL, ("eta", np.zeros(5))),
    ("acceleration", _STILL, ("current_inertial", [0.1, float("nan"), 0])),
    ("relative_acceleration", _RELATIVE, ("tau", np.array([0.0] * 5 + [np.inf]))),
    ("relative_acceleration", _RELATIVE, ("nu_r", np.zeros((6, 1)))),
    ("forces", {"eta": [0.0] * 6, "nu_r": [0.0] * 6}, ("nu_r", [0.0] * 7)),
])
def test_the_array_api_refuses_a_wrong_shape_or_a_non_finite_value_naming_the_argument(method, args, bad):
    from auvtrack import vehicles

    model = vehicles.get("bluerov2-heavy").model
    args = dict(args)
    args[bad[0]] = bad[1]
    with pytest.raises(ValueError, match=rf"^{bad[0]}: expected \d finite numbers"):
        getattr(model, method)(**args)
