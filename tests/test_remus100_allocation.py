"""REMUS 100 allocation: the forces of the allocated controls are the wanted ones, limits flagged."""

import math

import numpy as np
import pytest

from auvtrack.vehicles import remus100
from auvtrack.vehicles.remus.allocation import allocate, fin_authority, speed_for_moments

MODEL = remus100()
FIN_LIMIT = math.radians(15)


def random_flow(rng):
    nu = np.concatenate([rng.uniform(0.5, 2.5, 1), rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.2, 0.2, 3)])
    nu_r = nu.copy()
    nu_r[:3] -= np.array([*rng.uniform(-0.3, 0.3, 2), 0.0])
    return nu, nu_r


def test_allocated_controls_give_the_wanted_surge_force_and_moments():
    rng = np.random.default_rng(1)
    for _ in range(200):
        nu, nu_r = random_flow(rng)
        u_rh2, u_rv2 = nu_r[0] ** 2 + nu_r[1] ** 2, nu_r[0] ** 2 + nu_r[2] ** 2
        # half of what the fins can do at this flow, a surge force the propeller can give
        m_max = 0.8 * 0.5 * 1026 * 2 * 0.00665 * 0.7 * u_rv2 * FIN_LIMIT
        n_max = 0.8 * 0.5 * 1026 * 2 * 0.00665 * 0.5 * u_rh2 * FIN_LIMIT
        wanted = np.array([rng.uniform(-20, 35), rng.uniform(-0.5, 0.5) * m_max, rng.uniform(-0.5, 0.5) * n_max])
        out = allocate(MODEL, nu, nu_r, wanted)
        assert not out.any_saturated
        achieved = MODEL.actuator_forces(nu, nu_r, out.controls)
        assert np.allclose(achieved[[0, 4, 5]], wanted, rtol=1e-10, atol=1e-9)
        assert np.array_equal(out.tau, achieved)
        assert np.all(np.abs(out.controls) <= MODEL.limits)


def test_beyond_the_limits_the_controls_stop_there_and_say_so():
    nu = np.array([1.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    pitch_max, yaw_max = fin_authority(1.5)
    out = allocate(MODEL, nu, nu, [500.0, -2 * pitch_max, 3 * yaw_max])
    assert out.saturated.tolist() == [True, True, True]
    assert abs(out.controls[0]) == pytest.approx(FIN_LIMIT) and abs(out.controls[1]) == pytest.approx(FIN_LIMIT)
    assert out.controls[2] == 1525.0
    # at the limits the moments are the authority, with the wanted signs
    assert out.tau[4] == pytest.approx(-pitch_max, rel=1e-12) and out.tau[5] == pytest.approx(yaw_max, rel=1e-12)
    # braking: reverse thrust, clipped at -1525 rpm
    brake = allocate(MODEL, nu, nu, [-1000.0, 0.0, 0.0])
    assert brake.controls[2] == -1525.0 and brake.saturated[2]
    assert brake.controls[0] == 0.0 and brake.controls[1] == 0.0


def test_positive_rudder_turns_the_bow_to_starboard_and_positive_stern_planes_pitch_the_nose_down():
    # Published sign conventions: Y_r = -k U^2 delta_r at the tail (x = -0.8), so N = x_r Y_r > 0 for delta_r > 0;
    # Z_s = -k U^2 delta_s, M = -x_s Z_s < 0 for delta_s > 0.
    nu = np.array([1.5, 0, 0, 0, 0, 0.0])
    tau = MODEL.actuator_forces(nu, nu, [0.1, 0.1, 0.0])
    assert tau[1] < 0 and tau[5] > 0
    assert tau[2] < 0 and tau[4] < 0
    out = allocate(MODEL, nu, nu, [0.0, -1.0, 1.0])
    assert out.controls[0] > 0 and out.controls[1] > 0


def test_fin_authority_is_the_moment_at_the_limit_and_grows_with_speed_squared():
    speeds = np.array([0.0, 0.5, 1.0, 2.0])
    pitch, yaw = fin_authority(speeds)
    for u, p, y in zip(speeds, pitch, yaw):
        tau = MODEL.actuator_forces([u, 0, 0, 0, 0, 0], [u, 0, 0, 0, 0, 0], [-FIN_LIMIT, FIN_LIMIT, 0.0])
        assert p == pytest.approx(abs(tau[4]), abs=1e-12) and y == pytest.approx(abs(tau[5]), abs=1e-12)
    assert pitch[0] == 0 and yaw[0] == 0
    assert pitch[3] == pytest.approx(4 * pitch[2]) and yaw[3] == pytest.approx(4 * yaw[2])
    # the stern planes (CL 0.7) beat the rudder (CL 0.5) at equal area
    assert pitch[2] / yaw[2] == pytest.approx(0.7 / 0.5)


def test_speed_for_moments_inverts_the_authority():
    pitch, yaw = fin_authority(1.3)
    assert speed_for_moments(pitch, 0.5 * yaw) == pytest.approx(1.3)
    assert speed_for_moments(0.1 * pitch, -yaw) == pytest.approx(1.3)
    assert speed_for_moments(0.0, 0.0) == 0.0


def test_fins_without_flow_have_no_authority():
    still = np.zeros(6)
    out = allocate(MODEL, still, still, [10.0, 1.0, 0.0])
    assert out.saturated.tolist() == [False, True, False]
    assert out.tau[4] == 0.0 and out.controls[0] == 0.0
    assert out.tau[0] == pytest.approx(10.0)
