"""The dynamic law's feedforward (D2) and computed torque (D3), against independent truth."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvtrack import Actuation, ConstantCurrent, KinematicController
from auvtrack.kinematics import j2, j2_rate, jacobian
from auvtrack.references import LookAt, Reference, Spiral
from auvtrack.velocity_control import ComputedTorque, force_basis, kinematic_law_rate

MASKS = [
    ("u v w p q r", "x y z phi theta psi"),
    ("u q r", "x y z"),  # Exercise 3
    ("u v w r", "x y z psi"),  # he splits the angle block: the general form of eq. (37)
    ("u w q", "x z theta"),
]
R_E = (0.5, 0.1, -0.2)


def reference(t):
    """A smooth reference pose with exact first and second derivatives (sinusoids)."""
    amp = np.array([2.0, 1.5, 0.5, 0.3, 0.2, 1.0])
    w = np.array([0.3, 0.2, 0.5, 0.7, 0.4, 0.1])
    c = np.array([0.0, 1.0, 2.0, 0.5, 0.3, 0.0])
    return amp * np.sin(w * t + c), amp * w * np.cos(w * t + c), -amp * w * w * np.sin(w * t + c)


def current(t):
    """A time-varying current over ground and its exact rate, inertial, m/s."""
    return (np.array([0.1, 0.05, 0.02]) + np.array([0.05, -0.03, 0.01]) * np.sin(0.8 * t),
            np.array([0.05, -0.03, 0.01]) * 0.8 * np.cos(0.8 * t))


def law(actuation, t, eta, nu_r, lam=(1.0, 2.0, 3.0, 1.5, 2.5, 0.5)):
    k = len(actuation.actuated)
    return kinematic_law_rate(actuation, np.asarray(lam[:k]), eta, nu_r, *reference(t), *current(t))


state = st.tuples(
    st.floats(0, 50),
    st.lists(st.floats(-1, 1), min_size=6, max_size=6),
    st.lists(st.floats(-1, 1), min_size=6, max_size=6),
    st.lists(st.floats(-1, 1), min_size=6, max_size=6),
)


@pytest.mark.parametrize("masks", MASKS, ids=lambda m: f"{m[0]}/{m[1]}")
@settings(max_examples=25, deadline=None)
@given(state)
def test_rate_equals_finite_difference_along_the_motion(masks, s):
    """drift + coupling @ nu_r_dot[hu] is the derivative of V_adr along any motion (chain rule)."""
    t, eta, nu_r, nu_r_dot = (np.asarray(v, dtype=float) for v in s)
    eta = eta * [3, 3, 3, 0.8, 0.8, 3]
    nu_r_dot = 2 * nu_r_dot
    a = Actuation.from_names(*masks, R_E)
    rot = jacobian(eta[3:])
    nu = nu_r + np.concatenate([rot[:3, :3].T @ current(t)[0], np.zeros(3)])
    eta_dot = rot @ nu

    def v_adr(h):
        return law(a, t + h, eta + h * eta_dot, nu_r + h * nu_r_dot).v_adr

    h = 1e-5
    fd = (v_adr(h) - v_adr(-h)) / (2 * h)
    r = law(a, t, eta, nu_r)
    exact = r.drift + r.coupling @ nu_r_dot[list(a.unactuated)]
    np.testing.assert_allclose(exact, fd, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("masks", MASKS[:2], ids=lambda m: f"{m[0]}/{m[1]}")
@settings(max_examples=25, deadline=None)
@given(st.floats(0, 100), st.lists(st.floats(-1, 1), min_size=6, max_size=6))
def test_v_adr_equals_the_kinematic_controller_when_unactuated_velocities_are_zero(masks, t, pose):
    """With nu_r[hu] = 0 (the kinematic model's assumption) V_adr is that of control.KinematicController."""
    pose = np.asarray(pose) * [3, 3, 3, 0.8, 0.8, 3]
    a = Actuation.from_names(*masks, R_E)
    ref = Reference(Spiral(), LookAt())
    cur = (0.1, 0.05, -0.02)
    k = len(a.actuated)
    expected = KinematicController(a, 2.0, ref, ConstantCurrent(cur)).command(t, pose)
    eta_d, deta_d = (np.asarray(v) for v in ref(t))
    nu_r = np.zeros(6)
    nu_r[list(a.actuated)] = 7.0  # the law does not read the actuated entries
    r = kinematic_law_rate(a, np.full(k, 2.0), pose, nu_r, eta_d, deta_d, np.zeros(6), cur)
    np.testing.assert_allclose(r.v_adr, expected.v_adr, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(r.error, expected.error, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.2, 1.2), min_size=3, max_size=3), st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_j2_rate_is_the_derivative_of_j2(att, rate):
    att, rate = np.asarray(att), np.asarray(rate)
    h = 1e-6
    fd = (j2(att + h * rate) - j2(att - h * rate)) / (2 * h)
    np.testing.assert_allclose(j2_rate(att, rate), fd, rtol=1e-6, atol=1e-7)


def _random_spd(rng, n=6):
    a = rng.normal(size=(n, n))
    return a @ a.T + n * np.eye(n)


@pytest.mark.parametrize("masks", MASKS[:2], ids=lambda m: f"{m[0]}/{m[1]}")
def test_computed_torque_gives_the_requested_actuated_accelerations(masks):
    """M^-1 (tau - n) satisfies (D1) with the unactuated accelerations it causes itself."""
    rng = np.random.default_rng(1)
    a = Actuation.from_names(*masks, R_E)
    k = len(a.actuated)
    act, un = list(a.actuated), list(a.unactuated)
    for _ in range(20):
        mass = _random_spd(rng)
        basis = np.eye(6)[:, act] if k < 6 else None
        ct = ComputedTorque(a, rng.uniform(0.5, 3, size=k), mass, basis)
        eta, nu_r, bias = rng.normal(size=6) * 0.5, rng.normal(size=6), rng.normal(size=6) * 10
        r = law(a, rng.uniform(0, 20), eta, nu_r)
        tau = ct(r, nu_r, bias)
        acc = np.linalg.solve(mass, tau - bias)
        v_adr_dot = r.drift + r.coupling @ acc[un]
        np.testing.assert_allclose(acc[act], v_adr_dot + ct.gain * (r.v_adr - nu_r[act]), rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(tau[un], 0.0, atol=1e-9)  # only the forces the thrusters can make


def test_force_basis_spans_the_thrusters_range():
    from auvtrack.thrusters import PRESETS, configuration_matrix

    b = configuration_matrix(PRESETS["four-thruster"])
    g = force_basis(b)
    assert g.shape == (6, 3)
    np.testing.assert_allclose(g.T @ g, np.eye(3), atol=1e-12)
    # Its range is surge, pitch and yaw (Figure 6): the projector onto it is diag(1, 0, 0, 0, 1, 1).
    np.testing.assert_allclose(g @ g.T, np.diag([1.0, 0, 0, 0, 1, 1]), atol=1e-12)


def test_too_few_thruster_forces_is_refused():
    from auvtrack.errors import NotRealizableError
    from auvtrack.thrusters import PRESETS, configuration_matrix

    a = Actuation.from_names("u v w p q r", "x y z phi theta psi", R_E)
    with pytest.raises(NotRealizableError, match="span 5 independent forces but 6"):
        ComputedTorque(a, 1.0, np.eye(6), force_basis(configuration_matrix(PRESETS["six-thruster"])))


@pytest.mark.parametrize("masks", MASKS, ids=lambda m: f"{m[0]}/{m[1]}")
def test_float_kernel_equals_the_numpy_statement(masks):
    """velocity_kernel.DynamicLawKernel computes the same tau, V_adr and error as the NumPy law."""
    from auvtrack.velocity_kernel import DynamicLawKernel

    rng = np.random.default_rng(2)
    a = Actuation.from_names(*masks, R_E)
    k = len(a.actuated)
    lam, kv = rng.uniform(0.5, 3, size=k), rng.uniform(0.5, 3, size=k)
    mass = _random_spd(rng)
    basis = np.linalg.qr(rng.normal(size=(6, k)))[0] if k < 6 else np.eye(6)
    kernel = DynamicLawKernel(a, lam, kv, np.linalg.inv(mass), basis)
    ct = ComputedTorque(a, kv, mass, basis)
    for _ in range(20):
        t = rng.uniform(0, 30)
        eta, nu_r, bias = rng.normal(size=6) * 0.6, rng.normal(size=6), rng.normal(size=6) * 10
        ref, cur = reference(t), current(t)
        r = kinematic_law_rate(a, lam, eta, nu_r, *ref, *cur)
        tau, v_adr, err = kernel(eta.tolist(), nu_r.tolist(), *(x.tolist() for x in ref), *(x.tolist() for x in cur),
                                 bias.tolist())
        np.testing.assert_allclose(v_adr, r.v_adr, rtol=1e-11, atol=1e-11)
        np.testing.assert_allclose(err, r.error, rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(tau, ct(r, nu_r, bias), rtol=1e-9, atol=1e-9)


# ------------------------------------------------------------------ closed loop with a known model
def _model():
    """A REMUS-like hull about O with the CG below it (numbers of dynamics.md, rounded)."""
    from auvtrack.vehicles.rigid_body import coriolis_from_mass, restoring_forces, rigid_body_mass

    m, r_g = 31.0, np.array([0.0, 0.0, 0.02])
    mass = rigid_body_mass(m, [0.11, 3.45, 3.45], r_g) + np.diag([0.9, 29.0, 29.0, 0.03, 4.9, 4.9])
    d_lin, d_quad = np.diag([1.5, 2.0, 40.0, 0.5, 10.0, 5.0]), np.diag([3.0, 60.0, 60.0, 0.1, 5.0, 5.0])
    weight = m * 9.81

    def bias(eta, nu_r):
        return (coriolis_from_mass(mass, nu_r) @ nu_r + (d_lin + d_quad * np.abs(nu_r)) @ nu_r
                + restoring_forces(eta[3:], weight, weight, r_g, np.zeros(3)))

    return mass, bias


def test_closed_loop_velocity_error_decays_at_kv_and_e_converges():
    """Exact model, no limits: V_adr - nu_r[ha] = z(0) exp(-K_v t) (fit within 1 %) and E's error -> 0."""
    from scipy.integrate import solve_ivp

    from auvtrack.velocity_kernel import DynamicLawKernel

    a = Actuation.from_names("u q r", "x y z", (0.5, 0.0, 0.0))
    mass, bias = _model()
    lam, kv = np.array([1.0, 1.0, 1.0]), np.array([2.0, 1.5, 3.0])
    kernel = DynamicLawKernel(a, lam, kv, np.linalg.inv(mass), np.eye(6)[:, [0, 4, 5]])

    def tau_of(t, x):
        eta, nu_r = x[:6], x[6:]
        ref, cur = reference(t), current(t)
        return kernel(eta.tolist(), nu_r.tolist(), *(v.tolist() for v in ref), *(v.tolist() for v in cur),
                      bias(eta, nu_r).tolist())

    def f(t, x):
        eta, nu_r = x[:6], x[6:]
        tau = np.asarray(tau_of(t, x)[0])
        nu = nu_r + np.concatenate([jacobian(eta[3:])[:3, :3].T @ current(t)[0], np.zeros(3)])
        return np.concatenate([jacobian(eta[3:]) @ nu, np.linalg.solve(mass, tau - bias(eta, nu_r))])

    x0 = np.array([0.5, 0.3, -0.2, 0.1, -0.1, 0.2, 0.8, 0.05, -0.05, 0.0, 0.1, -0.1])
    t = np.linspace(0, 20, 201)
    sol = solve_ivp(f, (0, 20), x0, t_eval=t, rtol=1e-9, atol=1e-10, method="DOP853")
    assert sol.success
    z = np.array([np.asarray(tau_of(tk, xk)[1]) - xk[6:][[0, 4, 5]] for tk, xk in zip(t, sol.y.T)])
    err = np.array([tau_of(tk, xk)[2] for tk, xk in zip(t, sol.y.T)])
    window = (t > 1) & (t < 6)
    for i in range(3):
        assert abs(z[0, i]) > 1e-2
        rate = -np.polyfit(t[window], np.log(np.abs(z[window, i])), 1)[0]
        assert rate == pytest.approx(kv[i], rel=0.01)
    assert np.linalg.norm(err[-1]) < 1e-6
    assert np.linalg.norm(err[0]) > 0.1
