"""The filter against independent truth: exact mechanisation, Jacobians, delayed fixes, biases, SPD covariance."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from auvtrack.attitude.quaternion import rotation_entries
from auvtrack.navigation import models
from auvtrack.navigation.error_state import NavState, difference, inject
from auvtrack.navigation.eskf import Eskf
from auvtrack.navigation.measure import Measurement, SensorData, measure
from auvtrack.navigation.replay import replay, true_state
from auvtrack.navigation.second_order import second_order
from auvtrack.navigation.sensors import CompassSpec, DepthSpec, DvlSpec, GnssSpec, ImuSpec, SensorSuite, UsblSpec
from navigation.helpers import helix

QUIET = {"accel_noise": 0.0, "gyro_noise": 0.0, "accel_bias_walk": 0.0, "gyro_bias_walk": 0.0}


def pure_ins_error(rate: float) -> float:
    truth = helix()
    sensors = SensorSuite(imu=ImuSpec(rate=rate, **QUIET), dvl=None, depth=None, compass=None)
    data = measure(sensors, truth, 0.0, 20.0)
    run = replay(truth, sensors, 20.0, initial=true_state(truth, data.imu, 0.0), data=data, every=10)
    return float(np.abs(run.error).max())


def test_noise_free_pure_ins_follows_the_truth_to_second_order():
    """No aiding, exact start, noise-free IMU (biases known): after 20 s of helix (roll, pitch, turn) the
    largest error is below 1e-4 (m, m/s, rad) at 100 Hz and falls 4 times when the IMU step halves."""
    coarse, fine = pure_ins_error(50.0), pure_ins_error(100.0)
    assert fine < 1e-4
    assert 3.5 < coarse / fine < 4.5, coarse / fine


def test_noise_free_aided_filter_stays_on_the_truth():
    """Noise-free measurements (every aid), exact start, the filter tuned for the default sensors: 20 s of
    helix keep every error below 2e-5 (the mechanisation's discretisation, corrected by the aids)."""
    truth = helix()
    quiet = SensorSuite(imu=ImuSpec(rate=50.0, **QUIET), dvl=DvlSpec(noise=0.0), depth=DepthSpec(noise=0.0),
                        compass=CompassSpec(noise=0.0), usbl=UsblSpec(sigma_0=0.0, k_r=0.0))
    data = measure(quiet, truth, 0.0, 20.0)
    run = replay(truth, SensorSuite(imu=ImuSpec(rate=50.0), usbl=UsblSpec()), 20.0,
                 initial=true_state(truth, data.imu, 0.0), data=data, every=10)
    assert np.abs(run.error).max() < 2e-5
    assert run.nees.max() < 1e-2


@pytest.mark.parametrize("sensor", ["dvl", "compass", "depth", "usbl"])
def test_jacobians_against_finite_differences_of_the_injected_state(sensor):
    """H dx = h(x (+) dx) - h(x) to first order, each of the 15 directions (central differences)."""
    rng = np.random.default_rng(1)
    x = inject(NavState.of([3.0, -2.0, 40.0], [1.2, 0.3, -0.1], [1.0, 0.0, 0.0, 0.0], [0.01, 0.0, 0.0]),
               rng.normal(0.0, 0.4, 15))
    lever = np.array([0.5, 0.2, -0.3])
    w_m = np.array([0.02, -0.05, 0.1])
    sensors = SensorSuite(dvl=DvlSpec(lever_arm=tuple(lever)), usbl=UsblSpec())
    f = Eskf(sensors, x)
    f.propagate(np.concatenate([[0.0, 0.0, -9.81], w_m]), 1e-12)

    def h(state: NavState) -> np.ndarray:
        R = np.array(rotation_entries(*state.q.tolist()))
        if sensor == "dvl":
            return models.dvl(R, state.v, w_m - state.b_g, lever)
        if sensor == "compass":
            return np.atleast_1d(models.heading(R))
        return state.p[2:3] if sensor == "depth" else state.p

    H = f._model(Measurement(sensor, 0.0, h(f.state), 0.0))[1]
    eps = 1e-6
    numeric = np.stack([(h(inject(f.state, eps * e)) - h(inject(f.state, -eps * e))) / (2 * eps) for e in np.eye(15)],
                       axis=1)
    assert np.abs(H - numeric).max() < 1e-6


def test_delayed_usbl_fix_equals_the_fix_applied_at_its_measurement_time():
    """The history re-filters: fixes delivered 0.5 s late give the estimate of fixes on time (to 1e-9)."""
    truth = helix()
    sensors = SensorSuite(imu=ImuSpec(rate=50.0), usbl=UsblSpec(delay=0.5, rate=1.0))
    data = measure(sensors, truth, 0.0, 12.0)
    order = ["dvl", "depth", "compass", "usbl"]
    on_time = SensorData(data.imu, sorted((dataclasses.replace(m, arrival=m.time) for m in data.aiding),
                                          key=lambda m: (m.arrival, order.index(m.sensor))))
    late, prompt = (replay(truth, sensors, 12.0, data=d, every=600) for d in (data, on_time))
    usbl = [m for m in data.aiding if m.sensor == "usbl"]
    assert len(late.innovations["usbl"]) == len(usbl) == 11 and late.dropped == 0
    assert np.abs(late.error[-1] - prompt.error[-1]).max() < 1e-9
    assert np.abs(late.covariance[-1] - prompt.covariance[-1]).max() < 1e-12
    assert [i.nis for i in late.innovations["usbl"]] == pytest.approx([i.nis for i in prompt.innovations["usbl"]])


def test_a_fix_older_than_the_history_is_dropped():
    sensors = SensorSuite(usbl=UsblSpec(delay=0.5))
    f = Eskf(sensors, NavState.of([0, 0, 10], [0, 0, 0], [1, 0, 0, 0]), history=1.0)
    for _ in range(300):
        f.propagate([0.0, 0.0, -9.81, 0.0, 0.0, 0.0], 0.01)
    assert f.update_usbl(Measurement("usbl", 0.5, np.array([0.0, 0.0, 10.0]), 3.0)) is None and f.dropped == 1
    with pytest.raises(ValueError, match="expected a 'gnss' Measurement"):
        f.update_gnss(Measurement("usbl", 3.0, np.zeros(3), 3.0))


@pytest.mark.parametrize("biases", [
    ((0.1, 0.3, -0.1), (0.05, 0.1, -0.05), 0.3, 0.1),  # MSS SIMaidedINSquat.m's (large: a test only)
    (None, None, None, None),  # the tactical-grade defaults
])
def test_biases_converge_within_three_sigma(biases):
    """60 s of the helix (rolling 0.3 rad, pitching 0.2 rad, turning) with DVL, depth, compass and USBL."""
    ba, bg, ba_sd, bg_sd = biases
    imu = ImuSpec(rate=50.0) if ba is None else ImuSpec(rate=50.0, accel_bias=ba, gyro_bias=bg, accel_bias_sd=ba_sd,
                                                        gyro_bias_sd=bg_sd)
    run = replay(helix(roll=0.3, pitch=0.2), SensorSuite(imu=imu, usbl=UsblSpec()), 60.0, every=100)
    err, sd = run.error[-1, 9:], run.sd[-1, 9:]
    assert np.all(np.abs(err) <= 3.0 * sd), err / sd
    if ba is not None:
        assert np.all(sd[:3] < 0.01) and np.all(sd[3:] < 1e-3)  # learnt: from 0.3 and 0.1 down
        assert np.abs(run.b_a[-1] - ba).max() < 0.005 and np.abs(run.b_g[-1] - bg).max() < 1e-4


def test_covariance_stays_symmetric_positive_definite_over_a_long_run():
    """10 minutes, every aid including GNSS at the surface, sampled every 10 s."""
    truth = helix(z0=5.0, climb=0.02)  # reaches the surface (z < 0.5 m) after 225 s
    sensors = SensorSuite(imu=ImuSpec(rate=10.0), dvl=DvlSpec(rate=2.0, seabed_depth=40.0), depth=DepthSpec(rate=1.0),
                          compass=CompassSpec(rate=2.0), usbl=UsblSpec(), gnss=GnssSpec())
    run = replay(truth, sensors, 600.0, every=100)
    assert len(run.innovations["gnss"]) > 300
    for P in run.covariance:
        assert np.array_equal(P, P.T)
        assert np.linalg.eigvalsh(P).min() > 0.0
    assert difference(*(np.zeros(3),) * 2, [1, 0, 0, 0], *(np.zeros(3),) * 2, *(np.zeros(3),) * 2, [1, 0, 0, 0],
                      *(np.zeros(3),) * 2).shape == (15,)


def test_second_order_term_of_a_level_tilt_error_against_monte_carlo():
    """Level and unaccelerated (f = -g a), the vertical quadratic term is g |dtheta_perp|^2 / 2: for dtheta
    ~ N(0, diag(s1^2, s2^2, s3^2)) its mean is g (s1^2 + s2^2) / 2 and its variance g^2 (s1^4 + s2^4) / 2; both
    against 200,000 draws of the exact ``R_hat (Exp(dtheta) - I - [dtheta]x) f`` (vertical part), and at an
    attitude with roll and pitch."""
    g = 9.81
    sd = np.array([0.02, 0.01, 0.005])
    P_th = np.diag(sd**2)
    mean, var = second_order(np.eye(3), np.array([0.0, 0.0, -g]), P_th)
    assert mean == pytest.approx(g * (sd[0] ** 2 + sd[1] ** 2) / 2, rel=1e-12)
    assert var == pytest.approx(g**2 * (sd[0] ** 4 + sd[1] ** 4) / 2, rel=1e-12)
    rng = np.random.default_rng(3)
    R = Rotation.from_euler("ZYX", [0.7, 0.1, 0.15]).as_matrix()
    f = R.T @ np.array([0.05, -0.08, -g])  # a small horizontal acceleration
    dth = rng.normal(0.0, sd, (200_000, 3))
    exact = np.einsum("nij,j->ni", Rotation.from_rotvec(dth).as_matrix() - np.eye(3), f)
    exact -= np.cross(dth, f)  # [dtheta]x f, the linear term
    s = (exact @ R.T)[:, 2]
    mean, var = second_order(R, f, P_th)
    assert mean == pytest.approx(s.mean(), rel=0.01)
    assert var == pytest.approx(s.var(), rel=0.03)
