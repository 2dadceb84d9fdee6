"""The rigid body: M_RB against the parallel-axis theorem, C skew-symmetric, g(eta) against a hand sum."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from auvtrack.kinematics.rotations import j1
from auvtrack.vehicles.rigid_body import coriolis_from_mass, restoring_forces, rigid_body_mass

vec = st.lists(st.floats(-2, 2), min_size=3, max_size=3).map(np.array)


@given(vec, st.floats(1, 50), st.lists(st.floats(0.1, 5), min_size=3, max_size=3))
@settings(max_examples=50, deadline=None)
def test_mass_matrix_is_the_kinetic_energy_of_moving_points(r_g, m, d):
    # Kinetic energy of O's motion: 1/2 m |v_G|^2 + 1/2 w^T I_CG w with v_G = v + w x r_g.
    mm = rigid_body_mass(m, d, r_g)
    rng = np.random.default_rng(0)
    nu = rng.normal(size=6)
    v_g = nu[:3] + np.cross(nu[3:], r_g)
    energy = 0.5 * m * v_g @ v_g + 0.5 * nu[3:] @ np.diag(d) @ nu[3:]
    assert np.isclose(0.5 * nu @ mm @ nu, energy, rtol=1e-12, atol=1e-12)
    assert np.allclose(mm, mm.T)
    assert np.all(np.linalg.eigvalsh(mm) > 0)


@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6))
@settings(max_examples=50, deadline=None)
def test_coriolis_is_skew_and_does_no_work(nu):
    nu = np.array(nu)
    mm = rigid_body_mass(20.0, [1.0, 2.0, 3.0], [0.1, -0.05, 0.2])
    mm += np.diag([5.0, 9.0, 9.0, 0.1, 1.5, 1.5])
    c = coriolis_from_mass(mm, nu)
    assert np.allclose(c, -c.T)
    assert abs(nu @ c @ nu) < 1e-12 * (1 + nu @ nu) * 50


def test_rigid_body_coriolis_equals_newton_euler():
    # For M_RB, C(nu) nu is the d/dt of momentum in rotating axes: w x p, w x h + v x p.
    m, rg, d = 7.0, np.array([0.1, 0.2, -0.3]), np.array([0.5, 0.7, 0.9])
    mm = rigid_body_mass(m, d, rg)
    nu = np.array([0.3, -0.2, 0.5, 0.4, -0.6, 0.8])
    p = (mm @ nu)[:3]
    h = (mm @ nu)[3:]
    expected = np.concatenate([np.cross(nu[3:], p), np.cross(nu[3:], h) + np.cross(nu[:3], p)])
    assert np.allclose(coriolis_from_mass(mm, nu) @ nu, expected)


@given(st.floats(-1.5, 1.5), st.floats(-1.4, 1.4), st.floats(-3, 3), vec, vec)
@settings(max_examples=50, deadline=None)
def test_restoring_forces_are_weight_and_buoyancy_turned_into_body_axes(phi, theta, psi, r_g, r_b):
    w, b = 300.0, 290.0
    r = j1(np.array([phi, theta, psi]))
    f_w = r.T @ np.array([0.0, 0.0, w])  # weight pulls down (+z NED)
    f_b = r.T @ np.array([0.0, 0.0, -b])
    force = f_w + f_b
    moment = np.cross(r_g, f_w) + np.cross(r_b, f_b)
    g = restoring_forces([phi, theta, psi], w, b, r_g, r_b)
    assert np.allclose(g, -np.concatenate([force, moment]), atol=1e-10)
