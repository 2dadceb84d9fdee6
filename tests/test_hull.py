"""Hull hydrodynamics against limits and closed forms: the sphere's added mass, head-on drag, pure cross-flow."""

import math

import numpy as np
import pytest

from auvtrack.vehicles.hull import CrossFlowDrag, hoerner_cross_flow_coefficient, hull_lift_drag, spheroid_k_factors


def test_k_factors_tend_to_the_sphere_and_the_needle():
    # a sphere's added mass is half its displaced mass in every direction, with no added inertia
    k1, k2, kp = spheroid_k_factors(1.0, 0.999)
    assert k1 == pytest.approx(0.5, abs=2e-3) and k2 == pytest.approx(0.5, abs=2e-3)
    assert kp == pytest.approx(0.0, abs=2e-3)
    # a slender body: nothing along its axis, the displaced mass across it (2-D cylinder)
    k1, k2, kp = spheroid_k_factors(1.0, 0.01)
    assert k1 < 1e-3 and k2 == pytest.approx(1.0, abs=1e-3) and kp == pytest.approx(1.0, abs=1e-2)
    with pytest.raises(ValueError):
        spheroid_k_factors(1.0, 1.0)


def test_k_factors_of_the_remus_spheroid_lie_between():
    k1, k2, kp = spheroid_k_factors(0.8, 0.095)
    assert 0 < k1 < 0.1 < 0.9 < k2 < 1 and 0.8 < kp < 1


def test_head_on_the_hull_has_the_frontal_drag_and_no_lift():
    # alpha = 0: CD = CD_0 = Cd pi b^2 / S, so the drag is 1/2 rho U^2 Cd (pi b^2), Allen et al.'s Cd = 0.42
    s, b, u = 0.7 * 1.6 * 0.19, 0.095, 2.0
    x, z = hull_lift_drag(u, 0.0, u, rho=1026.0, span=0.19, area=s, cd0=0.42 * math.pi * b**2 / s)
    assert x == pytest.approx(-0.5 * 1026.0 * u**2 * 0.42 * math.pi * b**2, rel=1e-12) and z == 0.0


def test_lift_opposes_the_heave_flow_and_drag_opposes_the_motion():
    s = 0.2128
    for alpha in np.radians([-10, -3, 3, 10]):
        u, w = math.cos(alpha), math.sin(alpha)
        x, z = hull_lift_drag(u, w, 1.0, rho=1026.0, span=0.19, area=s, cd0=0.056)
        assert x * u + z * w < 0                 # the force takes energy out of the flow
        assert np.sign(z) == -np.sign(w)         # and pushes against the heave velocity


def test_pure_sway_cross_flow_is_the_riemann_sum_over_21_stations():
    cf = CrossFlowDrag(1.6, 0.19, 0.19, rho=1026.0)
    assert cf.coefficient == pytest.approx(hoerner_cross_flow_coefficient(1.0, 1.0))
    assert 1.0836 < cf.coefficient < 1.2108      # between the digitised points around B/2T = 0.5
    y, n = cf(0.3, 0.0)
    # 21 stations each weighted L/20: 1.05 L of hull (the published sum), symmetric about O
    assert y == pytest.approx(-0.5 * 1026.0 * 0.19 * cf.coefficient * 0.3 * 0.3 * 1.05 * 1.6, rel=1e-12)
    assert n == pytest.approx(0.0, abs=1e-12)
    # pure yaw: no net side force, a yaw moment against r
    y, n = cf(0.0, 0.2)
    assert y == pytest.approx(0.0, abs=1e-12) and n < 0
