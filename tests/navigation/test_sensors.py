"""The sensor specifications (every key refused by its dotted key) and the measurements against the truth."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.stats import chi2

from auvtrack.attitude.quaternion import rotation_matrix
from auvtrack.errors import ConfigError
from auvtrack.navigation.measure import aiding_measurements, imu_record, measure
from auvtrack.navigation.sensors import (
    CompassSpec,
    DepthSpec,
    DvlSpec,
    GnssSpec,
    ImuSpec,
    SensorSuite,
    UsblSpec,
)
from auvtrack.navigation.truth import Trajectory
from navigation.helpers import helix, still

BAD = [
    (ImuSpec, {"rate": 0}, "sensors.imu.rate"),
    (ImuSpec, {"rate": "fast"}, "sensors.imu.rate"),
    (ImuSpec, {"accel_noise": -1e-3}, "sensors.imu.accel_noise"),
    (ImuSpec, {"accel_noise": (1e-3, -1e-3, 1e-3)}, "sensors.imu.accel_noise[1]"),
    (ImuSpec, {"gyro_noise": -1.0}, "sensors.imu.gyro_noise"),
    (ImuSpec, {"accel_bias": (0.1, 0.2)}, "sensors.imu.accel_bias"),
    (ImuSpec, {"gyro_bias": math.nan}, "sensors.imu.gyro_bias"),
    (ImuSpec, {"accel_bias_walk": -1.0}, "sensors.imu.accel_bias_walk"),
    (ImuSpec, {"gyro_bias_walk": -1.0}, "sensors.imu.gyro_bias_walk"),
    (ImuSpec, {"accel_bias_sd": 0.0}, "sensors.imu.accel_bias_sd"),
    (ImuSpec, {"gyro_bias_sd": -1.0}, "sensors.imu.gyro_bias_sd"),
    (ImuSpec, {"lever_arm": "front"}, "sensors.imu.lever_arm"),
    (DvlSpec, {"rate": -5.0}, "sensors.dvl.rate"),
    (DvlSpec, {"noise": -0.01}, "sensors.dvl.noise"),
    (DvlSpec, {"max_altitude": 0.0}, "sensors.dvl.max_altitude"),
    (DvlSpec, {"seabed_depth": math.inf}, "sensors.dvl.seabed_depth"),
    (DvlSpec, {"seabed_depth": -5.0}, "sensors.dvl.seabed_depth"),  # a seabed above the surface
    (GnssSpec, {"max_depth": -1.0}, "sensors.gnss.max_depth"),
    (ImuSpec, {"lever_arm": [1e6, 0.0, 0.0]}, "sensors.imu.lever_arm"),  # a point of the vehicle: within 1 km
    (DvlSpec, {"lever_arm": [0.0, 800.0, 800.0]}, "sensors.dvl.lever_arm"),
    (DvlSpec, {"lever_arm": (1.0, 2.0)}, "sensors.dvl.lever_arm"),
    (DepthSpec, {"rate": 0.0}, "sensors.depth.rate"),
    (DepthSpec, {"noise": -0.1}, "sensors.depth.noise"),
    (CompassSpec, {"noise": -0.1}, "sensors.compass.noise"),
    (CompassSpec, {"rate": True}, "sensors.compass.rate"),
    (UsblSpec, {"sigma_0": -0.1}, "sensors.usbl.sigma_0"),
    (UsblSpec, {"k_r": -0.1}, "sensors.usbl.k_r"),
    (UsblSpec, {"delay": -0.5}, "sensors.usbl.delay"),
    (UsblSpec, {"transceiver": (0.0, 0.0)}, "sensors.usbl.transceiver"),
    (UsblSpec, {"rate": 0.0}, "sensors.usbl.rate"),
    (GnssSpec, {"noise": -2.0}, "sensors.gnss.noise"),
    (GnssSpec, {"max_depth": "shallow"}, "sensors.gnss.max_depth"),
    (GnssSpec, {"rate": 1e6}, "sensors.gnss.rate"),
]


@pytest.mark.parametrize(("spec", "kwargs", "key"), BAD)
def test_every_key_refused_with_its_dotted_key(spec, kwargs, key):
    with pytest.raises(ConfigError) as info:
        spec(**kwargs)
    assert info.value.key == key and str(info.value).startswith(key + ": ") and "\n" not in str(info.value)


@pytest.mark.parametrize("name", ["dvl", "depth", "compass", "usbl", "gnss"])
def test_a_sensor_faster_than_the_imu_is_refused(name):
    spec = {"dvl": DvlSpec, "depth": DepthSpec, "compass": CompassSpec, "usbl": UsblSpec, "gnss": GnssSpec}[name]
    with pytest.raises(ConfigError, match=rf"^sensors\.{name}\.rate: must be <= sensors\.imu\.rate \(50 Hz\)"):
        SensorSuite(imu=ImuSpec(rate=50.0), **{name: spec(rate=60.0)})


def test_suite_keys_and_tables():
    with pytest.raises(ConfigError, match=r"^sensors\.seed: "):
        SensorSuite(seed=-1)
    with pytest.raises(ConfigError, match=r"^sensors\.dvl\.max_altitud: unknown key"):
        SensorSuite.from_mapping({"dvl": {"max_altitud": 30.0}})
    with pytest.raises(ConfigError, match=r"^sensors\.sonar: unknown key"):
        SensorSuite.from_mapping({"sonar": {}})
    with pytest.raises(ConfigError, match=r"^sensors\.imu\.gyro_noise: "):
        SensorSuite.from_mapping({"imu": {"gyro_noise": -1.0}})
    suite = SensorSuite.from_mapping({"seed": 7, "imu": {"rate": 200, "accel_noise": 1e-3}, "usbl": {"delay": 1.0}})
    assert suite.seed == 7 and suite.imu.rate == 200.0 and suite.imu.accel_noise == (1e-3,) * 3
    assert list(suite.aiding) == ["usbl"]


def test_imu_specific_force_at_a_lever_arm_against_finite_differences():
    """f = R^T (a_imu - g) with a_imu the second derivative of p + R r, by central differences (h = 1e-3 s)."""
    truth, r = helix(), np.array([0.8, -0.3, 0.4])
    spec = ImuSpec(rate=10.0, accel_noise=0.0, gyro_noise=0.0, accel_bias=0.0, gyro_bias=0.0, accel_bias_walk=0.0,
                   gyro_bias_walk=0.0, lever_arm=tuple(r))
    rec = imu_record(spec, truth, 0.0, 20.0, seed=0)
    mid = rec.times + 0.5 * rec.dt

    def point(t):
        return truth.position(t) + np.einsum("kij,j->ki", rotation_matrix(truth.attitude(t)), r)

    h = 1e-3
    a_imu = (point(mid + h) - 2.0 * point(mid) + point(mid - h)) / h**2
    expected = np.einsum("kji,kj->ki", rotation_matrix(truth.attitude(mid)), a_imu - [0.0, 0.0, 9.81])
    assert np.abs(rec.samples[:, :3] - expected).max() < 1e-5
    assert np.abs(rec.samples[:, 3:] - truth.angular_rate(mid)).max() == 0.0
    centred = imu_record(dataclasses.replace(spec, lever_arm=(0, 0, 0)), truth, 0.0, 20.0, 0)
    lever = rec.samples[:, :3] - centred.samples[:, :3]
    assert np.abs(lever).max() > 1e-3  # the lever arm terms matter at these rates


def test_imu_noise_and_bias_walk_statistics():
    """Sample sd = density sqrt(rate); the walk's increments sd = walk sqrt(dt) (chi-square bounds, 99.9 %)."""
    spec = ImuSpec(rate=100.0, accel_noise=1e-3, gyro_noise=2e-4, accel_bias=0.0, gyro_bias=0.0,
                   accel_bias_walk=3e-4, gyro_bias_walk=1e-5)
    rec = imu_record(spec, still(), 0.0, 50.0, seed=3)
    n = rec.times.size
    lo, hi = chi2.ppf(0.0005, 3 * n) / (3 * n), chi2.ppf(0.9995, 3 * n) / (3 * n)
    bias = np.hstack([rec.accel_bias[:-1], rec.gyro_bias[:-1]])
    noise = rec.samples - np.array([0, 0, -9.81, 0, 0, 0]) - bias
    for part, density in ((slice(0, 3), 1e-3), (slice(3, 6), 2e-4)):
        assert lo < np.mean(noise[:, part] ** 2) / (density**2 * 100.0) < hi
    for b, walk in ((rec.accel_bias, 3e-4), (rec.gyro_bias, 1e-5)):
        assert lo < np.mean(np.diff(b, axis=0) ** 2) / (walk**2 * 0.01) < hi


def test_same_seed_same_noise_and_sensors_do_not_share_streams():
    truth = helix()
    a = measure(SensorSuite(seed=5, dvl=None), truth, 0.0, 5.0)
    b = measure(SensorSuite(seed=5), truth, 0.0, 5.0)
    c = measure(SensorSuite(seed=6), truth, 0.0, 5.0)
    assert np.array_equal(a.imu.samples, b.imu.samples) and not np.array_equal(b.imu.samples, c.imu.samples)
    depth_a = [m.value for m in a.aiding if m.sensor == "depth"]
    depth_b = [m.value for m in b.aiding if m.sensor == "depth"]
    assert len(depth_a) == 50 and np.array_equal(depth_a, depth_b)  # adding the DVL changed nothing else


def test_dvl_valid_only_within_max_altitude():
    """Diving from 10 m to 70 m over a seabed at 100 m, max altitude 60 m: fixes exactly while z >= 40 m."""
    truth = helix(z0=10.0, climb=-1.0)  # z = 10 + t
    suite = SensorSuite(dvl=DvlSpec(rate=5.0, max_altitude=60.0, seabed_depth=100.0), depth=None, compass=None)
    times = np.array([m.time for m in aiding_measurements(suite, truth, 0.0, 60.0)])
    expected = np.arange(1, 301) / 5.0
    assert np.allclose(times, expected[100.0 - (10.0 + expected) <= 60.0])
    assert times.min() == pytest.approx(30.0)


def test_no_dvl_fix_below_the_seabed():
    """Diving from 90 m to 110 m over a seabed at 100 m: fixes while the altitude is above zero only (before, every
    sample below the seabed gave one: only the altitude's upper bound was checked)."""
    truth = helix(z0=90.0, climb=-1.0)  # z = 90 + t
    suite = SensorSuite(dvl=DvlSpec(rate=5.0, max_altitude=60.0, seabed_depth=100.0), depth=None, compass=None)
    times = np.array([m.time for m in aiding_measurements(suite, truth, 0.0, 20.0)])
    expected = np.arange(1, 101) / 5.0
    assert np.allclose(times, expected[100.0 - (90.0 + expected) > 0.0])
    assert times.max() == pytest.approx(9.8)


def test_usbl_noise_grows_with_range():
    """Per-axis sample variance of 900 fixes against (sigma_0 + k_r range)^2, 99.9 % chi-square bounds, at 50 m
    and 1000 m; the far variance is larger with the same confidence (F-test)."""
    spec = UsblSpec(rate=10.0, sigma_0=0.1, k_r=0.005, delay=0.0)
    variances = []
    for distance in (50.0, 1000.0):
        truth = still(p=(distance * 0.6, distance * 0.8, 0.0))
        fixes = np.array([m.value for m in aiding_measurements(SensorSuite(usbl=spec, dvl=None, depth=None,
                                                                           compass=None), truth, 0.0, 30.0)])
        dof = fixes.size
        sd = 0.1 + 0.005 * distance
        ratio = np.sum((fixes - truth.position(np.zeros(1))[0]) ** 2) / dof / sd**2
        assert chi2.ppf(0.0005, dof) / dof < ratio < chi2.ppf(0.9995, dof) / dof
        variances.append(ratio * sd**2)
    assert variances[1] / variances[0] > 100.0  # expected (5.1 / 0.35)^2 = 212


def test_gnss_only_at_the_surface():
    truth = helix(z0=2.0, climb=0.1)  # z = 2 - 0.1 t: above 0.5 m from t = 15 s
    suite = SensorSuite(dvl=None, depth=None, compass=None, gnss=GnssSpec(rate=1.0))
    times = [m.time for m in aiding_measurements(suite, truth, 0.0, 30.0)]
    assert times == [float(t) for t in range(16, 31)]


def test_trajectory_from_samples_interpolates_the_attitude_on_the_rotation():
    truth = helix()
    t = np.linspace(0.0, 10.0, 201)
    sampled = Trajectory.from_samples(t, truth.position(t), truth.velocity(t), truth.attitude(t), truth.angular_rate(t),
                                      truth.acceleration(t))
    tt = np.linspace(0.0, 10.0, 37)
    assert np.abs(sampled.position(tt) - truth.position(tt)).max() < 1e-3
    angle = np.abs(np.einsum("ki,ki->k", sampled.attitude(tt), truth.attitude(tt)))
    assert np.all(angle > math.cos(1e-4 / 2))
