"""J1, J2, their inverses and S(r_E) (eq. 6-10), checked against independent truth."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from auvtrack.kinematics.rotations import j1, j2, j2_inv, jacobian, jacobian_inv, point_velocity_matrix, skew

angle = st.floats(-math.pi, math.pi, allow_nan=False)
pitch = st.floats(-1.55, 1.55, allow_nan=False)  # away from +-90 deg
vec = st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3)


@given(angle, pitch, angle)
def test_j1_is_a_rotation(phi, theta, psi):
    r = j1([phi, theta, psi])
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert abs(np.linalg.det(r) - 1.0) < 1e-12


@given(angle, pitch, angle)
def test_j1_matches_scipy_intrinsic_zyx(phi, theta, psi):
    # Independent truth: SciPy's rotation with intrinsic z-y-x angles (psi, theta, phi).
    expected = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    np.testing.assert_allclose(j1([phi, theta, psi]), expected, atol=1e-12)


@given(angle, pitch, angle)
def test_j2_times_its_closed_form_inverse_is_identity(phi, theta, psi):
    a = [phi, theta, psi]
    np.testing.assert_allclose(j2(a) @ j2_inv(a), np.eye(3), atol=1e-9)
    np.testing.assert_allclose(jacobian(a) @ jacobian_inv(a), np.eye(6), atol=1e-9)


@given(angle, pitch, angle)
def test_j2_determinant_is_one_over_cos_theta(phi, theta, psi):
    assert math.isclose(np.linalg.det(j2([phi, theta, psi])), 1 / math.cos(theta), rel_tol=1e-9)


@settings(max_examples=30)
@given(angle, pitch, angle, vec)
def test_j2_maps_body_rates_to_euler_rates(phi, theta, psi, omega):
    # Finite differences of R(t) = J1(eta(t)) with deta = J2 omega must give R skew(omega).
    eta = np.array([phi, theta, psi])
    omega = np.array(omega) / 10
    h = 1e-6
    deta = j2(eta) @ omega
    dr = (j1(eta + h * deta) - j1(eta - h * deta)) / (2 * h)
    np.testing.assert_allclose(dr, j1(eta) @ skew(omega), atol=1e-6)


@given(vec, vec, vec)
def test_s_gives_velocity_of_the_point(r_e, v1, omega):
    s = point_velocity_matrix(r_e)
    v = s @ np.concatenate([v1, omega])
    np.testing.assert_allclose(v[:3], np.array(v1) + np.cross(omega, r_e), atol=1e-9)
    np.testing.assert_allclose(v[3:], omega)


def test_hand_values_at_a_known_attitude():
    # psi = 90 deg only: body x points east (inertial y), body y (starboard) points south (-x).
    r = j1([0.0, 0.0, math.pi / 2])
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(r @ [0, 1, 0], [-1, 0, 0], atol=1e-15)
    # theta = 90 deg nose up: body x points up, i.e. -z in NED.
    np.testing.assert_allclose(j1([0.0, math.pi / 2, 0.0]) @ [1, 0, 0], [0, 0, -1], atol=1e-15)


def test_vectorised_over_a_stack_of_attitudes():
    a = np.random.default_rng(1).uniform(-1, 1, size=(5, 4, 3))
    out = j1(a)
    assert out.shape == (5, 4, 3, 3)
    np.testing.assert_allclose(out[2, 3], j1(a[2, 3]))
    assert jacobian(a).shape == (5, 4, 6, 6)

