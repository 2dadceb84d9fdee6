"""The comparison of the REMUS 100's two control philosophies: the cascade's reference and the autopilot's run."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvtrack.simulation.simulate import simulate
from auvtrack.vehicles.remus.compare import CRUISE_SPEED, CURRENT, ReferenceModelPath, autopilot_scenario


@pytest.fixture(scope="module")
def path():
    return ReferenceModelPath((1.0, 0.0, 0.0), CRUISE_SPEED, CURRENT, 30.0, math.radians(50.0), t_end=400.0)


def test_the_path_is_the_reference_models_at_the_speed_through_the_water(path):
    p, dp, ddp, _ = path.jet(0.0)
    assert p == pytest.approx((1.0, 0.0, 0.0)) and ddp[:2] == pytest.approx((0.0, 0.0))
    assert dp == pytest.approx((CRUISE_SPEED + CURRENT[0], CURRENT[1], 30.0 * 0.02))
    t = 300.0
    p, dp, _, _ = path.jet(t)
    assert p[2] == pytest.approx(30.0 * (1 - math.exp(-0.02 * t)))
    psi = math.atan2(dp[1] - CURRENT[1], dp[0] - CURRENT[0])  # heading through the water
    a = 0.1 * t
    assert math.degrees(psi) == pytest.approx(50.0 * (1 - math.exp(-a) * (1 + a + a * a / 2)), abs=1e-9)
    assert math.hypot(dp[0] - CURRENT[0], dp[1] - CURRENT[1]) == pytest.approx(CRUISE_SPEED)


@pytest.mark.parametrize("t", [0.5, 12.0, 37.5, 150.0, 399.0, 450.0])
def test_the_paths_derivatives_are_exact(path, t):
    h = 1e-3
    now, ahead, behind = path.jet(t), path.jet(t + h), path.jet(t - h)
    for k in range(3):
        numeric = (np.array(ahead[k]) - np.array(behind[k])) / (2 * h)
        assert numeric == pytest.approx(np.array(now[k + 1]), rel=1e-6, abs=1e-9)
    arrays = path.jet(np.array([t, t + 1.0]))
    assert [a[0] for a in arrays[0]] == pytest.approx(now[0], abs=1e-12)


def test_the_autopilot_settles_from_cruise():
    r = simulate(autopilot_scenario())
    m = r.manoeuvre()
    assert r.ok and 100.0 < m["depth_m"]["settling_time_s"] < 250.0 and m["heading_deg"]["settling_time_s"] < 120.0
    assert m["fins"]["delta_s"]["time_at_limit_s"] == 0.0
    assert abs(r["n_rpm"][0] - 1200.0) < 1e-9 and r["u"][0] == pytest.approx(CRUISE_SPEED)


def test_both_philosophies_fly_the_manoeuvre():
    """The cascade tracks the reference models' path; both settle in depth and heading within the run."""
    from auvtrack.vehicles.remus.compare import compare

    runs = compare()
    (auto, a), (cascade, c) = runs["autopilot"], runs["cascade"]
    assert auto.ok and cascade.ok
    e = np.sqrt(cascade["err_x"] ** 2 + cascade["err_y"] ** 2 + cascade["err_z"] ** 2)
    assert e[cascade.t > 20.0].max() < 0.05 and e[-1] < 1e-3
    for m in (a, c):
        assert m["depth_m"]["settling_time_s"] < 250.0 and m["heading_deg"]["settling_time_s"] < 120.0
        assert m["depth_m"]["overshoot_pct"] < 1.0 and m["heading_deg"]["overshoot_pct"] < 1.0
    # the cascade's depth follows z_d, which is within 2 % of 30 m only after ln(50) / 0.02 = 195.6 s
    assert c["depth_m"]["settling_time_s"] == pytest.approx(math.log(50.0) / 0.02, abs=2.0)
    assert a["fins"]["delta_s"]["peak_deg"] < c["fins"]["delta_s"]["peak_deg"]
