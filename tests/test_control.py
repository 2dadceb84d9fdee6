"""The kinematic law (eq. 19-38) and its closed loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvtrack import Actuation, ClosedLoop, ConstantCurrent, KinematicController
from auvtrack.kinematics.rotations import j1, jacobian, point_velocity_matrix
from auvtrack.references import LookAt, Reference, Spiral, Tangent

SPIRAL = Reference(Spiral(), LookAt())
pose = st.tuples(*[st.floats(-3, 3)] * 3, st.floats(-1, 1), st.floats(-1.2, 1.2), st.floats(-3, 3))


def output_rate(loop: ClosedLoop, t: float, x: np.ndarray) -> np.ndarray:
    """d/dt eta_E through the plant: finite difference of E's pose along the flow, frozen input."""
    dx = np.asarray(loop(t, x))
    r_e = np.asarray(loop.controller.actuation.control_point)
    h = 1e-6
    head = lambda y: np.concatenate([y[:3] + j1(y[3:]) @ r_e, y[3:]])  # noqa: E731
    return (head(x + h * dx) - head(x - h * dx)) / (2 * h)


@settings(max_examples=40)
@given(pose, st.floats(0, 100))
def test_fully_actuated_outputs_obey_the_linearised_law(x, t):
    """With the law applied, d/dt eta_E = deta_d + Lambda (eta_d - eta_E) exactly (eq. 16, 23)."""
    a = Actuation.from_names("u v w p q r", "x y z phi theta psi", (0.5, 0.1, -0.2))
    lam = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    c = KinematicController(a, lam, SPIRAL, ConstantCurrent((0.3, -0.2, 0.1)))
    x = np.array(x)
    eta_d, deta_d = SPIRAL(t)
    cmd = c.command(t, x)
    expected = np.array(deta_d) + lam * cmd.error
    np.testing.assert_allclose(output_rate(ClosedLoop(c), t, x), expected, rtol=1e-6, atol=1e-6)


@settings(max_examples=40)
@given(pose, st.floats(0, 100))
def test_underactuated_position_of_e_obeys_the_law_in_a_current(x, t):
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    c = KinematicController(a, 10.0, SPIRAL, ConstantCurrent((0.1, 0.05, 0.0)))
    x = np.array(x)
    _, deta_d = SPIRAL(t)
    cmd = c.command(t, x)
    np.testing.assert_allclose(output_rate(ClosedLoop(c), t, x)[:3], np.array(deta_d[:3]) + 10 * cmd.error,
                               rtol=1e-6, atol=1e-6)
    # Unactuated velocities are zero relative to the water; V_adr = V_adt - V_curr (eq. 38).
    np.testing.assert_array_equal(cmd.nu_water[[1, 2, 3]], 0.0)
    np.testing.assert_allclose(cmd.v_adr, cmd.v_adt - np.array([cmd.current_body[0], 0, 0]))
    np.testing.assert_allclose(cmd.current_body, j1(x[3:]).T @ [0.1, 0.05, 0.0])


@settings(max_examples=30)
@given(pose, st.floats(0, 100))
def test_eq37_equals_the_general_law_for_block_masks(x, t):
    """Eq. (37) with J[he, he] against the general (J S)[he, ha]^-1 form, computed here from scratch."""
    a = Actuation.from_names("u q r", "x y z", (0.5, 0.0, 0.0))
    cur = ConstantCurrent((0.2, -0.1, 0.05))
    c = KinematicController(a, 10.0, SPIRAL, cur)
    x = np.array(x)
    cmd = c.command(t, x)
    eta_d, deta_d = SPIRAL(t)
    head = x[:3] + j1(x[3:]) @ [0.5, 0, 0]
    u = np.array(deta_d[:3]) + 10 * (np.array(eta_d[:3]) - head)
    js = (jacobian(x[3:]) @ point_velocity_matrix([0.5, 0, 0]))[:3]
    vu = np.array([*(j1(x[3:]).T @ cur.velocity)[1:], 0.0])  # v, w over ground; p = 0
    expected = np.linalg.solve(js[:, [0, 4, 5]], u - js[:, [1, 2, 3]] @ vu)
    np.testing.assert_allclose(cmd.v_adt, expected, rtol=1e-9, atol=1e-9)


def test_non_block_masks_use_the_exact_general_law():
    """x, y, z, psi with u, v, w, r (a 4-DOF ROV): eq. (37) with J[he, he] would be wrong; ours tracks."""
    a = Actuation.from_names("u v w r", "x y z psi", (0.5, 0, 0))
    assert not a.block_complete
    ref = Reference(Spiral(), Tangent())
    c = KinematicController(a, 5.0, ref, ConstantCurrent((0.1, 0, 0)))
    x = np.array([-0.5, 0, 0, 0.0, 0.0, 0.0])
    for t in (0.0, 3.0):
        cmd = c.command(t, x)
        _, deta_d = ref(t)
        rate = output_rate(ClosedLoop(c), t, x)[[0, 1, 2, 5]]
        np.testing.assert_allclose(rate, np.array(deta_d)[[0, 1, 2, 5]] + 5 * cmd.error, atol=1e-6)


def test_exponential_decay_rate_equals_lambda(run_scenario):
    """With exact feedforward e(t) = e0 exp(-lambda t): fit the rate from a simulation."""
    res = run_scenario("exercise1", t_final=2.0, sample=0.01)
    t = res.t
    norm = np.linalg.norm(res.columns([f"err_{n}" for n in ("x", "y", "z", "phi", "theta", "psi")]), axis=1)
    window = (t > 0.05) & (norm > 1e-7)
    slope = np.polyfit(t[window], np.log(norm[window]), 1)[0]
    assert -slope == pytest.approx(10.0, rel=0.01)


def test_gain_per_output_gives_one_rate_per_output(run_scenario):
    import auvtrack

    sc = auvtrack.load("exercise3").with_simulation(t_final=1.5, sample=0.01)
    from dataclasses import replace

    sc = replace(sc, gain=(2.0, 4.0, 8.0), initial_pose=(-1.5, 0.7, 0.4, 0.0, 0.0, 0.0))
    res = auvtrack.simulate(sc)
    for name, lam in zip("xyz", (2.0, 4.0, 8.0)):
        e = np.abs(res[f"err_{name}"])
        window = (res.t > 0.1) & (e > 1e-8)
        slope = np.polyfit(res.t[window], np.log(e[window]), 1)[0]
        assert -slope == pytest.approx(lam, rel=0.01), name


@pytest.mark.parametrize("gain, text", [(0.0, "> 0"), ([1.0, 2.0], "expected one number or 3"),
                                        (math.nan, "finite")])
def test_bad_gains_are_refused(gain, text):
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    with pytest.raises(ValueError, match=text):
        KinematicController(a, gain, SPIRAL)
