"""Monte Carlo consistency of the filter (Bar-Shalom et al. 2001, sec. 5.4): NEES and NIS over 30 seeds.

30 runs of 30 s along the helix with every underwater aid (DVL 5 Hz, depth 2 Hz, compass 5 Hz, USBL
1 Hz delayed 0.5 s), the IMU at 20 Hz (to keep the test fast; the mechanisation is the same at any
rate), turn-on biases and initial errors drawn from the filter's own P0 per seed. The averaged
NEES (15 dof) and each sensor's averaged NIS must lie in their two-sided 95 % chi-square
intervals for >= 90 % of the samples after the first 10 s; the same filter with its process
noise scaled down 100 times must fail the NEES test over 10 of the seeds (so the test can fail).

Depth and compass only (no DVL, no USBL): the tilt is then unobserved and keeps P0's 1 deg, whose
second-order vertical acceleration ``g |dtheta_perp|^2 / 2`` (1.5e-3 m/s^2 a degree squared) the
depth sensor resolves within seconds; the filter carries it as a consider parameter
(:mod:`auvtrack.navigation.eskf`). 30 runs of 10 s: the averaged NEES must lie in its 95 %
interval (15 dof, 450 over the runs: [13.10, 17.02]) for >= 90 % of the samples (without the
consider parameter it leaves it after 3 s and reaches 77 at 10 s). Over a minute the vertical
channel starts to observe the tilt (through the horizontal acceleration) and the Gaussian
surrogate of the quadratic leaves an excess (averaged NEES about 20 at 60 s, against 236 without
it), not tested here.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from auvtrack.navigation.consistency import check_runs, chi2_interval, fraction_inside, nees, nis
from auvtrack.navigation.eskf import initial_covariance
from auvtrack.navigation.measure import measure
from auvtrack.navigation.replay import perturbed, replay, true_state
from auvtrack.navigation.sensors import CompassSpec, DepthSpec, ImuSpec, SensorSuite, UsblSpec
from navigation.helpers import helix

#: One worker: the module's fixtures (long runs) are made once.
pytestmark = pytest.mark.xdist_group("nav-monte-carlo")

RUNS, T_FINAL, SKIP = 30, 30.0, 10.0
#: Seeds of the over-confident filter: its averaged NEES is far above the interval, so 10 show it.
OVERCONFIDENT_RUNS = 10


def _seeded(truth, base: SensorSuite, seed: int, rng: np.random.Generator, t_final: float):
    """One seed's sensors (turn-on biases drawn from their sd), measurements, P0 and initial estimate (from P0)."""
    imu = dataclasses.replace(base.imu, accel_bias=rng.normal(0.0, base.imu.accel_bias_sd),
                              gyro_bias=rng.normal(0.0, base.imu.gyro_bias_sd))
    sensors = dataclasses.replace(base, seed=seed, imu=imu)
    data = measure(sensors, truth, 0.0, t_final)
    p0 = initial_covariance(sensors)
    return sensors, data, p0, perturbed(true_state(truth, data.imu, 0.0), p0, rng)


@pytest.fixture(scope="module")
def monte_carlo():
    """{process_scale: (times, nees (runs, n), {sensor: (times, nis (runs, m), dim)})} for scales 1 and 0.01."""
    truth = helix()
    base = SensorSuite(imu=ImuSpec(rate=20.0), depth=DepthSpec(rate=2.0), compass=CompassSpec(rate=5.0),
                       usbl=UsblSpec())
    out: dict = {}
    for seed in range(RUNS):
        sensors, data, p0, start = _seeded(truth, base, seed, np.random.default_rng(1000 + seed), T_FINAL)
        for scale in (1.0, 0.01) if seed < OVERCONFIDENT_RUNS else (1.0,):
            run = replay(truth, sensors, T_FINAL, initial=start, covariance=p0, data=data, every=2,
                         process_scale=scale)
            times, values, per_sensor = out.setdefault(scale, (run.times, [], {}))
            values.append(run.nees)
            for name in sensors.aiding:
                t, v = run.nis(name)
                per_sensor.setdefault(name, (t, [], run.innovations[name][0].residual.size))[1].append(v)
    return out


def test_chi2_interval_and_fraction():
    low, high = chi2_interval(1, 1)
    assert low == pytest.approx(9.82e-4, rel=1e-3) and high == pytest.approx(5.0239, rel=1e-4)
    low, high = chi2_interval(15, 30)
    assert low == pytest.approx(13.104, abs=1e-3) and high == pytest.approx(17.022, abs=1e-3)
    assert fraction_inside([1.0, 2.0, 3.0, np.nan], 1.5, 3.0) == pytest.approx(2 / 3)


def test_nees_and_nis_are_normalised_squares():
    cov = np.diag([4.0, 9.0])
    assert nees([2.0, 3.0], cov) == pytest.approx(2.0)
    assert nis(np.array([[2.0, 0.0], [0.0, 3.0]]), np.stack([cov, cov])).tolist() == pytest.approx([1.0, 1.0])


def test_averaged_nees_inside_its_95_percent_interval(monte_carlo):
    times, values, _ = monte_carlo[1.0]
    check = check_runs(np.array(values)[:, times >= SKIP], 15)
    assert check.inside >= 0.90, (check.inside, check.low, check.high, check.mean.mean())


@pytest.mark.parametrize("sensor", ["dvl", "depth", "compass", "usbl"])
def test_averaged_nis_inside_its_95_percent_interval(monte_carlo, sensor):
    times, values, dim = monte_carlo[1.0][2][sensor]
    check = check_runs(np.array(values)[:, times >= SKIP], dim)
    assert check.inside >= 0.90, (sensor, check.inside, check.low, check.high, check.mean.mean())


def test_over_confident_filter_fails_the_nees_test(monte_carlo):
    times, values, _ = monte_carlo[0.01]
    check = check_runs(np.array(values)[:, times >= SKIP], 15)
    assert check.inside < 0.5 and check.above > 0.5, (check.inside, check.above)


DEPTH_RUNS, DEPTH_T_FINAL = 30, 10.0


@pytest.fixture(scope="module")
def depth_and_compass_only():
    """(times, nees (runs, n)) of the filter aided by depth (10 Hz) and compass (10 Hz) only, IMU at 20 Hz."""
    truth = helix()
    base = SensorSuite(imu=ImuSpec(rate=20.0), dvl=None, depth=DepthSpec(), compass=CompassSpec())
    values = []
    for seed in range(DEPTH_RUNS):
        sensors, data, p0, start = _seeded(truth, base, seed, np.random.default_rng(2000 + seed), DEPTH_T_FINAL)
        run = replay(truth, sensors, DEPTH_T_FINAL, initial=start, covariance=p0, data=data, every=10)
        values.append(run.nees)
    return run.times, np.array(values)


def test_depth_and_compass_only_nees_inside_its_95_percent_interval(depth_and_compass_only):
    times, values = depth_and_compass_only
    check = check_runs(values[:, times > 0.0], 15, confidence=0.95)
    assert check.low == pytest.approx(13.104, abs=1e-3) and check.high == pytest.approx(17.022, abs=1e-3)
    assert check.inside >= 0.90, (check.inside, check.above, np.round(check.mean, 1).tolist())
