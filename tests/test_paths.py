"""The other paths and attitudes: exact derivatives against finite differences, hand values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvtrack.errors import ConfigError
from auvtrack.references import (
    ExpressionAttitude,
    ExpressionPath,
    Fixed,
    Waypoints,
    circle,
    helix,
    lemniscate,
    line,
)
from auvtrack.references.expressions import parse

PATHS = {
    "helix": helix(1.5, 0.8, 0.3, (1.0, -2.0, 5.0), 0.4),
    "circle": circle(2.0, -0.2, (0.0, 0.0, 3.0)),
    "lemniscate": lemniscate(4.0, 0.15, (1.0, 1.0, 2.0), 0.3),
    "line": line((1.0, 2.0, 3.0), (0.5, -0.2, 0.1)),
    "waypoints": Waypoints([[0, 0, 0], [5, 0, 1], [5, 5, 2], [0, 5, 1], [-3, 2, 0]], speed=0.5),
    "waypoints-rounded": Waypoints([[0, 0, 0], [8, 0, 1], [8, 5, 2], [0, 5, 1], [-3, 2, 0]], speed=0.5,
                                   turn_radius=2.0),
    "expression": ExpressionPath(parse("a*sin(t/3)", "x", {"a": 2.0}), parse("t**2/40", "y"), parse("cos(t)", "z")),
}


@pytest.mark.parametrize("name", PATHS)
@pytest.mark.parametrize("t", [0.3, 4.1, 17.7, 33.0, 61.0])
def test_derivatives_match_central_differences(name, t):
    path = PATHS[name]
    h = 1e-5
    p, dp, ddp = path(t)
    (pp, dpp, _), (pm, dpm, _) = path(t + h), path(t - h)
    np.testing.assert_allclose(dp, (np.array(pp) - pm) / (2 * h), rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(ddp, (np.array(dpp) - dpm) / (2 * h), rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("name", PATHS)
def test_vectorised_equals_scalar(name):
    path = PATHS[name]
    t = np.linspace(0.0, 70.0, 9)
    arrays = path(t)
    for i, ti in enumerate(t):
        for got, want in zip(arrays, path(float(ti))):
            np.testing.assert_allclose([g[i] for g in got], want, atol=1e-12)


def test_helix_hand_values():
    p, dp, _ = PATHS["helix"](0.0)
    np.testing.assert_allclose(p, [1.0 + 1.5 * math.cos(0.4), -2.0 + 1.5 * math.sin(0.4), 5.0])
    # One turn (2 pi / omega) descends by the pitch.
    p1, _, _ = PATHS["helix"](2 * math.pi / 0.3)
    assert p1[2] - 5.0 == pytest.approx(0.8)
    np.testing.assert_allclose(dp[2], 0.8 * 0.3 / (2 * math.pi))


def test_lemniscate_is_a_figure_eight():
    path = PATHS["lemniscate"]
    t = np.linspace(0, 2 * math.pi / 0.15, 2001)
    x, y, z = path(t)[0]
    assert np.ptp(x) == pytest.approx(8.0, rel=1e-3)  # from -a to a around the centre
    assert np.all(z == 2.0)
    # Passes through its centre twice per period, crossing itself.
    near = np.hypot(x - 1.0, y - 1.0) < 0.05
    assert near.any()


def test_waypoints_pass_through_the_points_and_are_c2():
    wp = PATHS["waypoints"]
    for knot, point in zip(wp.knots, wp.points):
        np.testing.assert_allclose(wp(float(knot))[0], point, atol=1e-12)
    eps = 1e-9
    for knot in wp.knots[1:-1]:
        _, d_l, dd_l = wp(float(knot) - eps)
        _, d_r, dd_r = wp(float(knot) + eps)
        np.testing.assert_allclose(dd_l, dd_r, atol=1e-6)  # second derivative continuous
        np.testing.assert_allclose(d_l, d_r, atol=1e-6)
    # Mean speed along the way is the requested one (chord-length knots).
    t = np.linspace(0, wp.t_end, 20001)
    p = np.column_stack(wp(t)[0])
    length = np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
    assert length / wp.t_end == pytest.approx(0.5, rel=0.1)
    # After the last point: straight on with the end velocity.
    p_end, v_end, _ = wp(wp.t_end)
    p_after, v_after, a_after = wp(wp.t_end + 10)
    np.testing.assert_allclose(p_after, np.array(p_end) + 10 * np.array(v_end), atol=1e-9)
    np.testing.assert_allclose(a_after, 0.0)


def test_rounded_corners_run_straight_on_the_lines_and_turn_on_arcs_of_the_radius():
    """A lawnmower with turn_radius R: straight within 10 cm on the lines, curvature 1/R mid-turn, speed held."""
    corners = [[0, 0, 10], [200, 0, 10], [200, 80, 10], [0, 80, 10], [0, 160, 10], [200, 160, 10]]
    wp = Waypoints(corners, 1.5, turn_radius=40.0)
    assert wp.waypoints.tolist() == corners and len(wp.points) > len(corners)
    t = np.linspace(0.0, wp.t_end, 20001)
    p, dp, ddp = (np.column_stack(v) for v in wp(t))
    speed = np.linalg.norm(dp, axis=1)
    curvature = np.linalg.norm(np.cross(dp, ddp), axis=1) / speed**3
    assert speed.min() > 1.49 and speed.max() < 1.51
    first_line = (p[:, 0] < 160.0) & (p[:, 1] < 40.0)
    assert np.abs(p[first_line, 1]).max() < 0.1
    middle = np.argmin(np.hypot(p[:, 0] - 240.0, p[:, 1] - 40.0))  # the middle of the first turn, at x = 200 + R
    assert curvature[middle] == pytest.approx(1 / 40.0, rel=0.02)
    assert 1 / curvature.max() > 0.75 * 40.0 and np.abs(p[:, 2] - 10.0).max() < 1e-9
    # Without the radius the spline through the corners overshoots them and the speed varies.
    plain = Waypoints(corners, 1.5)
    q, dq, _ = (np.column_stack(v) for v in plain(np.linspace(0.0, plain.t_end, 20001)))
    assert q[:, 0].max() > 205.0 and np.linalg.norm(dq, axis=1).max() > 1.8


@pytest.mark.parametrize("radius, key", [(50.0, "reference.turn_radius"), (-1.0, "reference.turn_radius")])
def test_a_turn_radius_too_large_or_negative_is_refused(radius, key):
    with pytest.raises(ConfigError) as info:
        Waypoints([[0, 0, 0], [200, 0, 0], [200, 80, 0], [0, 80, 0]], 1.5, turn_radius=radius)
    assert info.value.key == key
    with pytest.raises(ConfigError) as info:
        Waypoints([[0, 0, 0], [10, 0, 0], [0, 0, 0]], 1.5, turn_radius=1.0)
    assert info.value.key == "reference.points"


def test_fixed_and_expression_attitudes():
    ang, rate = Fixed((0.1, -0.2, 3.0))(5.0, None, None, None)
    assert ang == (0.1, -0.2, 3.0) and rate == (0.0, 0.0, 0.0)
    att = ExpressionAttitude(parse("0.1*sin(t)", "phi"), parse("0", "theta"), parse("0.05*t", "psi"))
    ang, rate = att(2.0, None, None, None)
    np.testing.assert_allclose(ang, [0.1 * math.sin(2.0), 0.0, 0.1])
    np.testing.assert_allclose(rate, [0.1 * math.cos(2.0), 0.0, 0.05])


@pytest.mark.parametrize("name", PATHS)
@pytest.mark.parametrize("t", [0.3, 4.1, 17.7, 33.0, 61.0])
def test_third_derivative_matches_central_differences_of_the_second(name, t):
    path = PATHS[name]
    h = 1e-5
    p, dp, ddp, dddp = path.jet(t, 3)
    assert (p, dp, ddp) == path(t)
    fd = (np.array(path.jet(t + h, 3)[2]) - path.jet(t - h, 3)[2]) / (2 * h)
    np.testing.assert_allclose(dddp, fd, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("name", PATHS)
def test_third_derivative_vectorised_equals_scalar(name):
    path = PATHS[name]
    t = np.linspace(0.0, 70.0, 9)
    arrays = path.jet(t, 3)[3]
    for i, ti in enumerate(t):
        np.testing.assert_allclose([a[i] for a in arrays], path.jet(float(ti), 3)[3], atol=1e-12)


def test_spiral_jerk_hand_values():
    from auvtrack.references import Spiral

    r, w = 2.0, 0.1
    jx, jy, jz = Spiral(radius=r, omega=w, center=(0.0, 0.0, -3.0), climb_rate=0.025).jet(7.0, 3)[3]
    assert (jx, jy, jz) == pytest.approx((-r * w**3 * math.cos(0.7), -r * w**3 * math.sin(0.7), 0.0), abs=1e-15)
