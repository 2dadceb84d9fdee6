"""Reference trajectories: values against hand formulas, derivatives against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from auvtrack.references import LectureProgramSpiral, LookAt, Reference, Spiral, Tangent

LECTURE = Spiral(radius=2.0, omega=0.1, center=(0.0, 0.0, -3.0), climb_rate=0.025)
times = st.floats(0.0, 500.0, allow_nan=False)


def central(f, t, h=1e-5):
    return (np.asarray(f(t + h)) - np.asarray(f(t - h))) / (2 * h)


def _unwrap_diff(a, b):
    return math.remainder(a - b, 2 * math.pi)


@given(times)
def test_spiral_values_are_the_lectures(t):
    (x, y, z), _, _ = LECTURE(t)
    assert x == pytest.approx(2 * math.sin(0.1 * t), abs=1e-12)
    assert y == pytest.approx(-2 * math.cos(0.1 * t), abs=1e-12)
    assert z == pytest.approx(-3 + 0.025 * t, abs=1e-12)


@given(times)
def test_spiral_first_and_second_derivatives(t):
    _, dp, ddp = LECTURE(t)
    np.testing.assert_allclose(dp, central(lambda s: LECTURE(s)[0], t), atol=1e-8)
    np.testing.assert_allclose(ddp, central(lambda s: LECTURE(s)[1], t), atol=1e-8)


@pytest.mark.parametrize("attitude", [LookAt((0.0, 0.0, 0.0)), LookAt((0.3, -0.4, 1.0)), Tangent()])
@pytest.mark.parametrize("t", [0.0, 7.3, 31.4, 77.0, 119.0, 180.0])
def test_pose_derivatives_match_central_differences(attitude, t):
    ref = Reference(LECTURE, attitude)
    eta, deta = ref(t)
    h = 1e-5
    ep, em = ref(t + h)[0], ref(t - h)[0]
    fd = [(a - b) / (2 * h) for a, b in zip(ep[:3], em[:3])] + [
        _unwrap_diff(a, b) / (2 * h) for a, b in zip(ep[3:], em[3:])
    ]
    np.testing.assert_allclose(deta, fd, atol=1e-7)


def test_lecture_look_at_roll_rate_has_the_errata_closed_form():
    ref = Reference(LECTURE, LookAt((0.0, 0.0, 0.0)))
    for t in (0.0, 50.0, 120.0, 200.0):
        _, deta = ref(t)
        assert deta[3] == pytest.approx(-80 / (t * t - 240 * t + 20800), rel=1e-12)


def test_look_at_turns_the_top_of_the_vehicle_to_the_point():
    from auvtrack.kinematics.rotations import j1

    ref = Reference(LECTURE, LookAt((0.0, 0.0, 0.0)))
    for t in (0.0, 40.0, 150.0):
        eta, _ = ref(t)
        top = j1(eta[3:]) @ [0, 0, -1]
        to_point = -np.asarray(eta[:3]) / np.linalg.norm(eta[:3])
        np.testing.assert_allclose(top, to_point, atol=1e-12)


def test_tangent_points_body_x_along_the_velocity():
    from auvtrack.kinematics.rotations import j1

    ref = Reference(LECTURE, Tangent())
    for t in (0.0, 40.0, 150.0):
        (eta, _), (_, dp, _) = ref(t), LECTURE(t)
        assert eta[4] == pytest.approx(-math.atan2(0.025, 0.2))  # descending in NED: nose down
        np.testing.assert_allclose(j1(eta[3:]) @ [1, 0, 0], np.asarray(dp) / np.linalg.norm(dp), atol=1e-12)


def test_vectorised_sample_equals_scalar_calls():
    ref = Reference(LECTURE, Tangent())
    t = np.linspace(0, 200, 11)
    eta, deta = ref.sample(t)
    assert eta.shape == deta.shape == (11, 6)
    for i, ti in enumerate(t):
        e, d = ref(float(ti))
        np.testing.assert_allclose(eta[i], e, atol=1e-12)
        np.testing.assert_allclose(deta[i], d, atol=1e-12)


def test_lecture_program_spiral_has_the_printed_derivatives():
    printed = LectureProgramSpiral(LECTURE, LookAt((0.0, 0.0, 0.0)))
    exact = Reference(LECTURE, LookAt((0.0, 0.0, 0.0)))
    for t in (0.0, 33.0, 200.0):
        (e_p, d_p), (e_x, d_x) = printed(t), exact(t)
        np.testing.assert_allclose(e_p[:5], e_x[:5], atol=1e-12)
        assert e_p[5] == pytest.approx(0.1 * t)  # psir = wmin*t, unwrapped
        assert d_p[0] == pytest.approx(2 * math.cos(0.1 * t))  # missing the factor wmin
        assert d_p[3] == pytest.approx(1 / (1 + e_p[3] ** 2))
        assert d_p[0] == pytest.approx(d_x[0] / 0.1)


ATTITUDES = [LookAt((0.0, 0.0, 0.0)), LookAt((0.3, -0.4, 1.0)), Tangent()]


@pytest.mark.parametrize("attitude", ATTITUDES + ["fixed", "expression"], ids=str)
@pytest.mark.parametrize("t", [0.0, 7.3, 31.4, 77.0, 119.0, 180.0])
def test_second_derivatives_of_the_pose_match_central_differences_of_the_rates(attitude, t):
    from auvtrack.references import ExpressionAttitude, Fixed
    from auvtrack.references.expressions import parse

    if attitude == "fixed":
        attitude = Fixed((0.1, -0.2, 0.3))
    elif attitude == "expression":
        attitude = ExpressionAttitude(parse("0.1*sin(t/5)", "phi"), parse("atan(t/50)", "theta"),
                                      parse("0.01*t**2", "psi"))
    ref = Reference(LECTURE, attitude)
    eta, deta, ddeta = ref.jet(t)
    assert (eta, deta) == ref(t)
    h = 1e-5
    fd = (np.array(ref.jet(t + h)[1]) - ref.jet(t - h)[1]) / (2 * h)
    np.testing.assert_allclose(ddeta, fd, rtol=1e-6, atol=1e-9)


def test_look_at_roll_acceleration_has_the_closed_form():
    """d/dt of the errata's dphi = -80 / (t^2 - 240 t + 20800): 80 (2 t - 240) / (...)^2."""
    ref = Reference(LECTURE, LookAt((0.0, 0.0, 0.0)))
    for t in (0.0, 50.0, 120.0, 200.0):
        q = t * t - 240 * t + 20800
        assert ref.jet(t)[2][3] == pytest.approx(80 * (2 * t - 240) / q**2, rel=1e-10, abs=1e-18)


def test_tangent_on_the_spiral_has_constant_pitch_and_heading_acceleration_zero():
    ref = Reference(LECTURE, Tangent())
    for t in (3.0, 90.0):
        _, deta, ddeta = ref.jet(t)
        assert deta[5] == pytest.approx(0.1) and ddeta[4] == pytest.approx(0.0, abs=1e-15)
        assert ddeta[5] == pytest.approx(0.0, abs=1e-15)


def test_lecture_program_second_derivative_is_that_of_its_printed_rates():
    printed = LectureProgramSpiral(LECTURE, LookAt((0.0, 0.0, 0.0)))
    h = 1e-5
    for t in (0.0, 33.0, 200.0):
        fd = (np.array(printed(t + h)[1]) - printed(t - h)[1]) / (2 * h)
        np.testing.assert_allclose(printed.jet(t)[2], fd, rtol=1e-6, atol=1e-9)
