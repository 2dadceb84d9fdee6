"""The built-in scenarios end to end: the lecture program as printed and the three exercises."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvtrack
from auvtrack import Actuation, ClosedLoop, KinematicController
from auvtrack.references import Attitude, Reference, Spiral
from auvtrack.simulation.integrate import integrate


def test_builtin_names():
    assert {"lecture-program", "exercise1", "exercise2", "exercise3"} <= set(auvtrack.builtin_names())


def test_lecture_program_lags_by_the_errata_offsets(run_scenario):
    res = run_scenario("lecture-program")
    assert res.ok and res.t[-1] == 200.0
    lag = np.hypot(res["err_x"], res["err_y"])
    late = res.t > 50
    # errata bug 2: r |1 - wmin| / lambda = 2 * 0.9 / 10 = 0.18 m, for ever.
    np.testing.assert_allclose(lag[late], 0.18, rtol=0.02)
    # errata bug 3: roll keeps an offset of about 0.062 rad at the end.
    assert res["err_phi"][-1] == pytest.approx(-0.062, abs=0.002)
    # The offset is (printed - exact) dphi / lambda at every instant: check it along the run.
    t = res.t[late]
    phi_r = np.arctan2(2.0, -3 + 0.025 * t)
    predicted = (-80 / (t * t - 240 * t + 20800) - 1 / (1 + phi_r**2)) / 10
    np.testing.assert_allclose(res["err_phi"][late], predicted, atol=2e-3)
    # theta_ref = 0 keeps the J' bug invisible: pitch stays 0.
    assert np.abs(res["theta"]).max() < 1e-12
    # Its own loose tolerances (RK45, 1e-3, 1e-6, as ode45's defaults): visibly looser than a tight run of
    # the same program, yet far inside the errata's 0.18 m lag.
    sim = res.settings["simulation"]
    assert (sim["method"], sim["rtol"], sim["atol"]) == ("RK45", 1e-3, 1e-6)
    tight = run_scenario("lecture-program", method="DOP853", rtol=1e-11, atol=1e-11, sample=5.0)
    every = slice(None, None, 50)  # t = 0, 5, 10, ... in the 0.1 s samples
    np.testing.assert_array_equal(res.t[every], tight.t)
    gap = np.abs(res.columns(["xe", "ye", "ze"])[every] - tight.columns(["xe", "ye", "ze"])).max()
    assert 1e-7 < gap < 1e-2


@pytest.mark.parametrize("name", ["exercise1", "exercise3"])
def test_exercises_track_position_to_the_integrator_tolerance(run_scenario, name):
    res = run_scenario(name)
    assert res.ok
    m = res.metrics()["position_error_m"]
    assert m["max_last_90pct"] < 1e-8
    assert m["final"] < 1e-8


def test_exercise1_tracks_all_angles(run_scenario):
    res = run_scenario("exercise1")
    for n in ("phi", "theta", "psi"):
        assert res.metrics()[f"{n}_error_rad"]["max_last_90pct"] < 1e-8


def test_exercise2_looks_straight_ahead_with_nonzero_pitch(run_scenario):
    res = run_scenario("exercise2")
    assert res.ok
    m = res.metrics()
    assert m["position_error_m"]["max_last_90pct"] < 1e-8
    for n in ("phi", "theta", "psi"):
        assert m[f"{n}_error_rad"]["max_last_90pct"] < 1e-8
    late = res.t > 20
    np.testing.assert_allclose(res["theta"][late], -math.atan2(0.025, 0.2), atol=1e-8)
    # Body x along the velocity of E over ground: heading psi = atan2(dy, dx) of the path.
    dx, dy = np.gradient(res["xe"], res.t), np.gradient(res["ye"], res.t)
    heading = np.arctan2(dy, dx)[late][5:-5]
    np.testing.assert_allclose(np.remainder(res["psi"][late][5:-5] - heading + np.pi, 2 * np.pi) - np.pi, 0,
                               atol=1e-3)


def test_exercise3_roll_drifts_freely_by_the_internal_dynamics(run_scenario):
    res = run_scenario("exercise3")
    # Roll is unactuated (p = 0 relative to water) and uncontrolled: it moves only through
    # phi_dot = q sin(phi) tan(theta) + r cos(phi) tan(theta). Check that relation on the samples.
    phi, th = res["phi"], res["theta"]
    rate = np.tan(th) * (res["q"] * np.sin(phi) + res["r"] * np.cos(phi))
    mid = slice(50, -50)
    fd = np.gradient(phi, res.t)
    np.testing.assert_allclose(fd[mid], rate[mid], atol=2e-3 * max(1.0, np.abs(rate[mid]).max()))
    assert np.ptp(phi) > 0.1  # it does drift
    np.testing.assert_array_equal(res["p"], 0.0)
    np.testing.assert_array_equal(res["v"], 0.0)
    np.testing.assert_array_equal(res["w"], 0.0)
    # The current seen in body axes is the inertial (0.1, 0.05, 0) rotated.
    speed = np.sqrt(res["u_c"] ** 2 + res["v_c"] ** 2 + res["w_c"] ** 2)
    np.testing.assert_allclose(speed, math.hypot(0.1, 0.05), rtol=1e-12)


class _PitchRamp(Attitude):
    """theta_ref = 0.2 t: reaches gimbal lock at t = (pi/2) / 0.2 = 7.85 s."""

    def __call__(self, t, p, dp, ddp):
        z = 0.0 * t
        return (z, 0.2 * t, z), (z, 0.2 + z, z)


def test_gimbal_lock_stops_the_run_with_time_and_angle():
    a = Actuation.from_names("u v w p q r", "x y z phi theta psi", (0.5, 0, 0))
    c = KinematicController(a, 10.0, Reference(Spiral(), _PitchRamp()))
    run = integrate(ClosedLoop(c), (0.0, 20.0), [0.0, -2.0, -3.0, 0, 0, 0], method="DOP853", rtol=1e-10, atol=1e-10)
    assert run.status == "failed"
    assert "gimbal lock" in run.message and "89.9 deg" in run.message
    # Starting on the reference with exact feedforward, theta = 0.2 t: it crosses at (89.9 deg) / 0.2.
    assert run.t_end == pytest.approx(math.radians(89.9) / 0.2, abs=1e-8)
    assert f"t = {run.t_end:.6g} s" in run.message
    assert abs(run.solution(run.t_end)[4]) == pytest.approx(math.radians(89.9), abs=1e-9)


def test_lecture_program_equals_a_line_by_line_transliteration_of_the_matlab(run_scenario):
    """Independent truth: the MATLAB program as a plain NumPy RHS (9 states), both integrated tightly."""
    from scipy.integrate import solve_ivp

    from matlab_transliteration import S0, kinematic_auv

    sol = solve_ivp(kinematic_auv, (0, 200), S0, method="DOP853", rtol=1e-11, atol=1e-11, dense_output=True)
    res = run_scenario("lecture-program", method="DOP853", rtol=1e-11, atol=1e-11, sample=5.0)
    ref = sol.sol(res.t)
    np.testing.assert_allclose(res.columns(["x", "y", "z", "phi", "theta", "psi"]), ref[:6].T, atol=1e-7)
    np.testing.assert_allclose(res.columns(["xe", "ye", "ze"]), ref[6:].T, atol=1e-7)
