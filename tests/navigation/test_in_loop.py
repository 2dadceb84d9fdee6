"""Navigation in the closed loop (issue 22): the lecture's AUV with dynamics, its controller on the ESKF's estimate.

Against independent truth: the plant's own states (the sensors never change them), the truth
estimator against a run without any navigation table, noise-free sensors against the plant, the
true biases the sensors were given, chi-square intervals of scipy.stats.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from scipy.stats import chi2

from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import from_document, read_document
from auvtrack.simulation.simulate import simulate

#: The run's true pose and the estimate the controller read (columns).
POSE = ("x", "y", "z", "phi", "theta", "psi")


def document(t_final: float, sensors: dict | None = None, navigation: dict | None = None,
             base: str = "exercise3-dynamic") -> dict:
    """A built-in scenario's document, shortened to t_final s, with [sensors] and [navigation] tables."""
    doc = copy.deepcopy(read_document(base)[0])
    doc["simulation"]["t_final"] = t_final
    doc["simulation"]["max_wall_time"] = 300.0
    if sensors is not None:
        doc["sensors"] = copy.deepcopy(sensors)
    if navigation is not None:
        doc["navigation"] = dict(navigation)
    return doc


def run(doc: dict):
    return simulate(from_document(doc, "nav-test"))


SUITE = {"seed": 3, "imu": {"rate": 50.0}, "dvl": {"seabed_depth": 20.0}, "depth": {}, "compass": {},
         "usbl": {"sigma_0": 0.5, "k_r": 0.01, "delay": 0.5}}


def test_truth_estimator_is_the_run_without_navigation():
    """estimator = "truth" with a full [sensors] table gives the same columns and the same numbers, bit for bit,
    as the scenario without either table; and no navigation column."""
    plain = run(document(4.0))
    truth = run(document(4.0, SUITE, {"estimator": "truth"}))
    assert plain.names == truth.names
    for name in plain.names:
        assert np.array_equal(plain[name], truth[name], equal_nan=True), name
    assert "x_hat" not in truth.data and "navigation" not in truth.summary()


def quiet(rate: float) -> dict:
    """Every noise and bias walk zero, the IMU at ``rate`` Hz."""
    return {"seed": 0, "imu": {"rate": rate, "accel_noise": 0.0, "gyro_noise": 0.0, "accel_bias_walk": 0.0,
                               "gyro_bias_walk": 0.0},
            "dvl": {"noise": 0.0, "seabed_depth": 20.0}, "depth": {"noise": 0.0}, "compass": {"noise": 0.0}}


def largest_error(result, names) -> float:
    """The largest |truth - estimate| of the columns ``names`` the controller read."""
    return float(max(np.abs(result[n] - result[f"{n}_hat"]).max() for n in names))


def test_noise_free_sensors_and_exact_start_keep_the_estimate_on_the_truth():
    """Noise-free sensors, the filter started on the true state (biases included): over 3 s of the closed loop
    the estimate the controller read stays on the plant's state, the pose and u, v, w within 1e-5 (m, rad,
    m/s) at 100 Hz, and the pose error falls about 4 times when the IMU's step halves (the strapdown
    mechanisation is second order in it; the truth's RK4 is fourth order). The body rates are the last gyro
    sample, the mean over the last interval: half a step (5 ms) behind, within 1e-3 rad/s. The vehicle follows
    its reference as with the truth (E within 1e-3 m of the truth run's, its command held 10 ms)."""
    coarse, fine = (run(document(3.0, quiet(rate), {"estimator": "eskf", "initial": "exact"})) for rate in (50, 100))
    assert coarse.status == fine.status == "ok"
    pose_50, pose_100 = largest_error(coarse, POSE), largest_error(fine, POSE)
    assert pose_100 < 1e-5 and largest_error(fine, ("u", "v", "w")) < 1e-5
    assert largest_error(fine, ("p", "q", "r")) < 1e-3
    assert 3.0 < pose_50 / pose_100 < 5.5, (pose_50, pose_100)
    reference = run(document(3.0))
    for n in ("x", "y", "z"):
        assert np.abs(fine[f"err_{n}"] - reference[f"err_{n}"]).max() < 1e-3


def test_large_accelerometer_biases_converge_within_three_sigma():
    """MSS's example biases (0.1, 0.3, -0.1) m/s^2, the filter told 0.5 m/s^2 of prior sd and started at zero
    biases: after 40 s of the spiral (4 rad of heading change) each estimate is within 3 sigma of the true bias
    and its sigma has fallen below a tenth of the prior."""
    sensors = {"seed": 5, "imu": {"rate": 50.0, "accel_bias": [0.1, 0.3, -0.1], "accel_bias_sd": 0.5},
               "dvl": {"seabed_depth": 20.0}, "depth": {}, "compass": {}}
    result = run(document(40.0, sensors, {"estimator": "eskf", "initial": "truth"}))
    assert result.status == "ok"
    biases = result.summary()["navigation"]["biases"]
    for axis, true in zip("xyz", (0.1, 0.3, -0.1)):
        b = biases[f"ba_{axis}"]
        assert b["true"] == pytest.approx(true, abs=1e-3)  # the walk moves it little
        assert abs(b["estimated"] - b["true"]) < 3 * b["sd"], (axis, b)
        assert b["sd"] < 0.05, (axis, b)


@pytest.fixture(scope="module")
def seeds():
    """4 seeded 8-s runs with every underwater aid (the USBL's fixes 0.5 s late), the initial estimates drawn
    from P0 (``navigation.initial = "drawn"``, the default)."""
    return [run(document(8.0, dict(SUITE, seed=seed), {"estimator": "eskf"})) for seed in range(4)]


def test_nees_over_seeds_lies_in_its_chi_square_interval(seeds):
    """The NEES (15 dof) averaged over the 4 runs lies in its two-sided 95 % interval
    [chi2.ppf(0.025, 60) / 4, chi2.ppf(0.975, 60) / 4] = [10.1, 20.8] for at least 80 % of the samples after
    2 s (a consistent filter: about 95 %; 4 runs of correlated samples leave room), and its mean over the run
    is within 20 % of 15: a filter too confident or too cautious fails."""
    low, high = chi2.ppf(0.025, 60) / 4, chi2.ppf(0.975, 60) / 4
    late = seeds[0].t >= 2.0
    mean = np.mean([r["nees"] for r in seeds], axis=0)[late]
    assert np.mean((mean >= low) & (mean <= high)) >= 0.8, (mean.min(), mean.mean(), mean.max())
    assert 12.0 < mean.mean() < 18.0


def test_nis_columns_hold_values_only_where_updates_came(seeds):
    """nis_dvl every other 0.1-s row (5 Hz), nis_usbl every tenth (1 Hz, applied at its measurement time), NaN
    between; NaN nowhere else; the averaged DVL NIS (3 dof) near 3."""
    r = seeds[0]
    assert r.status == "ok"
    dvl, usbl = np.isfinite(r["nis_dvl"]), np.isfinite(r["nis_usbl"])
    rows = np.round(r.t / 0.1).astype(int)
    assert np.array_equal(dvl[1:], rows[1:] % 2 == 0)
    early = r.t < 7.5  # the fix measured at 8 s arrives after the run
    assert np.array_equal(usbl[1:][early[1:]], rows[1:][early[1:]] % 10 == 0)
    for name in r.names:
        if not name.startswith("nis_") and not name.endswith("_cmd"):
            assert np.all(np.isfinite(r[name])), name
    nis = np.concatenate([x["nis_dvl"][np.isfinite(x["nis_dvl"])] for x in seeds])
    assert 2.0 < nis.mean() < 4.0


def test_navigation_picture_and_summary(seeds):
    from auvtrack.views.plotting import figures_for, has_data

    r = seeds[1]
    figures = figures_for(r)
    assert "navigation.png" in figures and has_data(figures["navigation.png"](r))
    nav = r.summary()["navigation"]
    assert 0.0 <= nav["nees"]["fraction_inside"] <= 1.0 and nav["position_rms_m"] > 0.0


@pytest.mark.parametrize("sensors, navigation, key", [
    ({"imu": {"rate": 10.0}, "dvl": {"rate": 20.0}}, {"estimator": "eskf"}, "sensors.dvl.rate"),
    ({"imu": {"accel_noise": -1.0}}, {}, "sensors.imu.accel_noise"),
    ({"imu": {"gyro_noise": [0.1, -0.1, 0.1]}}, {}, "sensors.imu.gyro_noise[1]"),
    ({"dvl": {"noise": -0.01}}, {}, "sensors.dvl.noise"),
    ({"depth": {"noise": -0.01}}, {}, "sensors.depth.noise"),
    ({"imu": {"rate": 0.0}}, {}, "sensors.imu.rate"),
    ({"usbl": {"delay": -1.0}}, {}, "sensors.usbl.delay"),
    ({"seed": -1}, {}, "sensors.seed"),
    ({"dvl": {"max_altitud": 3.0}}, {}, "sensors.dvl.max_altitud"),
    ({"sonar": {}}, {}, "sensors.sonar"),
    (None, {"estimator": "kalman"}, "navigation.estimator"),
    (None, {"estimatr": "eskf"}, "navigation.estimatr"),
    (None, {"initial": "guess"}, "navigation.initial"),
    (None, {"position_sd": -1.0}, "navigation.position_sd"),
    (None, {"attitude_sd": [0.1, 0.0, 0.1]}, "navigation.attitude_sd[1]"),
    (None, {"process_scale": 0.0}, "navigation.process_scale"),
])
def test_bad_keys_are_refused_naming_the_dotted_key(sensors, navigation, key):
    with pytest.raises(ConfigError) as info:
        from_document(document(4.0, sensors, navigation), "bad")
    assert info.value.key == key
    assert "\n" not in str(info.value)


def test_remus_on_the_estimate_usbl_bounds_what_dead_reckoning_lets_grow():
    """The REMUS 100 survey (fins; its state holds the velocity over ground) for 40 s (60 m) on the estimate:
    with USBL fixes every second the position sd ends below its start (the fixes bound it) and the error within
    3 sigma; without them (DVL, depth, compass) the horizontal sd grows over the run."""
    aids = {"seed": 4, "imu": {"rate": 50.0}, "dvl": {"seabed_depth": 50.0}, "depth": {}, "compass": {}}
    fixed = dict(aids, usbl={"transceiver": [100.0, 80.0, 0.0]})
    nav = {"estimator": "eskf", "position_sd": 1.0}
    with_usbl = run(document(40.0, fixed, nav, base="remus100-survey"))
    dead = run(document(40.0, aids, nav, base="remus100-survey"))
    assert with_usbl.status == dead.status == "ok"
    for axis in ("x", "y"):
        sd = with_usbl[f"sd_{axis}"]
        assert sd[-1] < 0.5 * sd[0]
        assert abs(with_usbl[f"nav_err_{axis}"][-1]) < 3 * sd[-1]
        grown = dead[f"sd_{axis}"]
        assert grown[-1] > grown[0] and np.all(np.diff(grown) >= -1e-12)
    assert np.array_equal(with_usbl["x"][:1], dead["x"][:1])  # the same start; sensors never change the truth


def test_los_guidance_and_autopilots_take_their_samples_on_the_estimate():
    """The REMUS 100's LOS survey (guidance and Fossen's autopilots sampled at 20 Hz) for 10 s on the estimate
    with every aid: the heading the guidance held is the estimated one (psi_hat within 3 sigma of psi), the run
    differs from the same run on the truth (the sensors' noise reaches the rudder) but not by more than the
    navigation error; the truth estimator gives the plain run bit for bit."""
    sensors = dict(SUITE, imu={"rate": 100.0}, dvl={"seabed_depth": 60.0})
    est = run(document(10.0, sensors, {"estimator": "eskf"}, base="remus100-los-survey"))
    plain = run(document(10.0, base="remus100-los-survey"))
    truth = run(document(10.0, sensors, {"estimator": "truth"}, base="remus100-los-survey"))
    assert est.status == "ok"
    assert all(np.array_equal(plain[n], truth[n]) for n in plain.names)
    assert np.all(np.abs(est["nav_err_rz"]) < 3 * est["sd_rz"] + 1e-9)
    assert not np.array_equal(est["delta_r"], plain["delta_r"])
    gap = np.hypot(est["x"] - plain["x"], est["y"] - plain["y"])
    assert gap.max() < 3.0 * np.hypot(est["nav_err_x"], est["nav_err_y"]).max() + 0.05


@pytest.mark.parametrize("base, extra, key", [
    ("exercise3", {}, "navigation.estimator"),  # kinematic: no acceleration to measure
    ("remus100-autopilot", {}, "navigation.estimator"),  # the continuous autopilot: its own states not estimated
    ("remus100-autopilot", {"rate": 30.0}, "controller.rate"),  # sampled, but 30 Hz does not divide 100 Hz
    ("exercise3-dynamic", {"rate": 30.0}, "controller.rate"),  # 30 Hz does not divide the IMU's 100 Hz
])
def test_eskf_refused_where_its_loop_is_not_wired(base, extra, key):
    doc = document(4.0, None, {"estimator": "eskf"}, base=base)
    doc["controller"].update(extra)
    with pytest.raises(ConfigError) as info:
        from_document(doc, "bad")
    assert info.value.key == key


def test_a_run_of_more_imu_samples_than_max_steps_is_refused_before_it_starts():
    """t_final x sensors.imu.rate counts against simulation.max_steps (the IMU's noise is drawn up front)."""
    doc = document(3600.0, {"imu": {"rate": 1000.0}}, {"estimator": "eskf"})
    doc["simulation"]["sample"] = 1.0
    with pytest.raises(ConfigError) as info:
        simulate(from_document(doc, "long"))
    assert info.value.key == "sensors.imu.rate"


@pytest.mark.e2e  # the whole command: pictures, report, then every picture again (about 10 s)
def test_the_command_runs_checks_and_redraws_a_navigated_run(tmp_path):
    """``auvtrack check``, ``run`` and ``plot`` on a 3-s exercise3-dynamic-ins: navigation.png written, the
    saved run (NaN in its nis_ columns only) read back and redrawn; check names the estimator and the rates."""
    from auvtrack.scenario.bundled import builtin_text
    from clitools import cli

    text = builtin_text("exercise3-dynamic-ins").replace("t_final = 200.0", "t_final = 3.0")
    path = tmp_path / "ins.toml"
    path.write_text(text)
    checked = cli("check", path)
    assert checked.returncode == 0 and "navigation: the controllers read the ESKF's estimate" in checked.stdout
    out = tmp_path / "out"
    ran = cli("run", path, "--out", out, "--no-video")
    assert ran.returncode == 0, ran.stderr
    assert (out / "navigation.png").stat().st_size > 10_000
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert {"x_hat", "nav_err_x", "sd_ba_x", "nees", "nis_dvl", "nis_compass"} <= set(header)
    (out / "navigation.png").unlink()
    redrawn = cli("plot", out)
    assert redrawn.returncode == 0, redrawn.stderr
    assert (out / "navigation.png").exists()


def test_the_estimate_with_a_quaternion_plant_is_refused_not_dropped():
    """Before, navigation.estimator = "eskf" with simulation.attitude = "quaternion" ran on the truth, silently."""
    import tomllib

    from auvtrack.errors import ConfigError
    from auvtrack.scenario.bundled import builtin_text
    from auvtrack.scenario.reader import from_document

    text = builtin_text("exercise3-dynamic-ins").replace("[simulation]", '[simulation]\nattitude = "quaternion"', 1)
    with pytest.raises(ConfigError, match=r"navigation\.estimator: .*quaternion"):
        from_document(tomllib.loads(text), "ins-quaternion")


def test_a_gnss_that_is_worse_than_the_usbl_does_not_widen_the_start():
    """The initial position uncertainty is the most accurate position aid's: before, any GNSS set it (its
    default 2 m where the USBL's 0.1 m applied), so adding a GNSS that never fixes on a 10 m deep survey
    changed the run."""
    import math

    from auvtrack.navigation.eskf import initial_covariance
    from auvtrack.navigation.sensors import GnssSpec, SensorSuite, UsblSpec

    usbl, gnss = UsblSpec(), GnssSpec()
    suites = {"usbl": SensorSuite(usbl=usbl), "gnss": SensorSuite(gnss=gnss), "both": SensorSuite(usbl=usbl, gnss=gnss)}
    sd = {name: math.sqrt(initial_covariance(suite)[0, 0]) for name, suite in suites.items()}
    assert sd["usbl"] == usbl.sigma_0 and sd["gnss"] == max(gnss.noise)
    assert sd["both"] == min(usbl.sigma_0, max(gnss.noise))


def test_with_lever_arms_noise_free_sensors_give_the_truth_to_second_order():
    """An IMU and a DVL off the body origin, noise-free sensors, an exact start: the estimate's error falls as
    dt^2 (4 times per halving of the IMU step). Before, omega' was the two-point difference (half a step late)
    and the DVL's omega x r took the last sample's rate: first order, 8e-5 m/s and 2e-4 m at 100 Hz."""
    import tomllib

    import auvtrack
    from auvtrack.scenario.bundled import builtin_text
    from auvtrack.scenario.reader import from_document

    def worst(rate: float) -> tuple[float, float]:
        d = tomllib.loads(builtin_text("exercise3-dynamic-ins"))
        d["sensors"]["imu"].update(rate=rate, accel_noise=0.0, gyro_noise=0.0, accel_bias=0.0, gyro_bias=0.0,
                                   accel_bias_walk=0.0, gyro_bias_walk=0.0, lever_arm=[0.3, 0.1, 0.05])
        d["sensors"]["dvl"].update(noise=0.0, lever_arm=[-0.2, 0.0, 0.1])
        d["sensors"]["depth"]["noise"] = d["sensors"]["compass"]["noise"] = 0.0
        d["navigation"]["initial"] = "exact"
        d["simulation"]["t_final"] = 3.0
        r = auvtrack.simulate(from_document(d, "lever"))
        assert r.status == "ok"
        return (max(np.abs(r.data[f"nav_err_{a}"]).max() for a in "xyz"),
                max(np.abs(r.data[f"nav_err_v{a}"]).max() for a in "xyz"))

    coarse, fine = worst(100.0), worst(200.0)
    assert coarse[0] < 5e-6 and coarse[1] < 2e-5
    for c, f in zip(coarse, fine):
        assert 3.0 < c / f < 5.0  # second order
