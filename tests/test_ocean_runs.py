"""The ocean at the vehicle in runs (issue 20): depth profiles and waves met at O, what the law knows.

Truth used: finite differences of the field along a straight motion (the convective rate), the
kinematic law's own convergence (E's error at the integrator's floor exactly when its feedforward is
the water the plant drifts in), and the runs' own columns against the fields evaluated by hand.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.ocean.at_vehicle import WaterAtVehicle, known_water
from auvtrack.ocean.field import Sum
from auvtrack.ocean.profile import DepthProfile
from auvtrack.ocean.spectra import Jonswap
from auvtrack.ocean.waves import SeaState
from auvtrack.scenario.reader import from_document
from auvtrack.scenario.toml_text import dumps
from clitools import cli
from scenario_docs import document

SHEAR = {"kind": "profile", "depths": [0.0, 2.5, 5.0, 7.5, 10.0],
         "velocities": [[0.30, 0.10, 0.0], [0.18, 0.06, 0.0], [0.11, 0.04, 0.0], [0.07, 0.02, 0.0], [0.05, 0.0, 0.0]]}
GUST = {"kind": "gauss-markov", "mean": [0.0, 0.0, 0.0], "sigma": 0.02, "time_constant": 10.0, "seed": 3}
WAVES = {"spectrum": "jonswap", "hs": 0.5, "tp": 6.0, "direction": 30.0, "components": 40, "seed": 2}


def _below(current: dict, water: str = "true", t_final: float = 80.0, waves: dict | None = None) -> dict:
    """Exercise 3 (kinematic law, u q r actuated, E's x y z controlled) moved 2 m below the surface."""
    doc = document("exercise3", simulation={"t_final": t_final, "rtol": 1e-10, "atol": 1e-10})
    doc["controller"].update(gain=1.0, water=water)
    doc["reference"]["center"] = [0.0, 0.0, 2.0]
    doc["initial"]["position"] = [-0.5, 0.0, 2.0]
    doc["current"] = copy.deepcopy(current)
    if waves is not None:
        doc["waves"] = dict(waves)
    return doc


def _error(result) -> np.ndarray:
    return np.linalg.norm(result.columns(["err_x", "err_y", "err_z"]), axis=1)


def test_the_rate_met_along_the_motion_is_the_finite_difference_along_it():
    """dv/dt + (dv/dp) p' of a profile plus waves equals (v(t+h, p+h p') - v(t-h, p-h p')) / 2h."""
    sea = SeaState(Jonswap(1.0, 7.0), components=30, direction=40.0, seed=5)
    water = WaterAtVehicle(Sum([DepthProfile(SHEAR["depths"], SHEAR["velocities"]), sea]))
    rng = np.random.default_rng(0)
    for _ in range(20):
        t, p, pd = rng.uniform(0, 100), rng.uniform([-50, -50, 0.5], [50, 50, 9.5]), rng.uniform(-1.5, 1.5, 3)
        v, rate = water.along(t, p, pd)
        h = 1e-5
        fd = (np.array(water.at(t + h, p + h * pd)) - np.array(water.at(t - h, p - h * pd))) / (2 * h)
        np.testing.assert_allclose(rate, fd, rtol=1e-6, atol=1e-9)
        g = pd - np.array(v)  # relative to the water: p' = g + v
        np.testing.assert_array_equal(water.along_relative(t, p, g)[1], water.along(t, p, g + np.array(v))[1])


@pytest.mark.parametrize("water", ["true", "none"])
def test_the_kinematic_law_reaches_the_floor_in_a_profile_only_when_it_knows_the_water(water):
    """With the water at O fed forward E's error falls as exp(-t) to the floor; without, a drift error stays."""
    result = auvtrack.simulate(from_document(_below(SHEAR, water), "x"))
    assert result.status == "ok"
    t, err = result.t, _error(result)
    z = result.columns(["z"])[:, 0]
    assert 1.5 < z.min() and z.max() < 4.5  # it flew through the shear
    vc = result.columns(["vc_n", "vc_e", "vc_d"])
    profile = DepthProfile(SHEAR["depths"], SHEAR["velocities"])
    np.testing.assert_allclose(vc, [profile.velocity(0.0, (0.0, 0.0, zk)) for zk in z], atol=1e-15)
    late = t >= 30.0
    if water == "true":
        assert err[late].max() < 1e-8  # measured: 4e-10 (rtol 1e-10), 5e-12 at the end
    else:  # the current's speed at O over the gain (1/s), roughly: 0.05 to 0.2 m
        assert 0.02 < err[late].max() < 0.5


def test_mean_knows_the_profile_not_the_gust():
    """controller.water = "mean": the profile is fed forward, the Gauss-Markov gust (sigma 0.02 m/s) is not."""
    gusty = {"kind": "sum", "parts": [SHEAR, GUST]}
    errors = {w: _error(auvtrack.simulate(from_document(_below(gusty, w), "x")))[400:].max()
              for w in ("true", "mean", "none")}
    assert errors["true"] < 1e-7 and 1e-3 < errors["mean"] < 0.1 < errors["none"]  # measured: 2e-8, 0.05, 0.16
    scenario = from_document(_below(gusty, "mean"), "x")
    mean = known_water(scenario.current, "mean")
    assert mean.at(5.0, (0, 0, 3.0)) == DepthProfile(SHEAR["depths"], SHEAR["velocities"]).velocity(0, (0, 0, 3.0))


def test_the_dynamic_cascade_reaches_the_floor_in_exercise3_dynamic_profile():
    """The built-in: the compiled law gets the water at O and its rate along O's motion (dv/dz z'); E starts
    on the reference and its error stays at the floor of rtol 1e-6; told nothing of the water, it does not."""
    doc = document("exercise3-dynamic-profile", simulation={"t_final": 30.0})
    result = auvtrack.simulate(from_document(doc, "x"))
    assert result.status == "ok"
    assert _error(result).max() < 1e-5
    doc["controller"]["water"] = "none"
    assert _error(auvtrack.simulate(from_document(doc, "x"))).max() > 1e-2


def test_waves_refuse_a_reference_or_start_above_the_surface(tmp_path):
    """The lecture's spiral at z = -3 m is above the sea once waves define one: refused with its key."""
    doc = document("exercise3", waves=WAVES)
    with pytest.raises(ConfigError) as info:
        from_document(doc, "x")
    assert info.value.key == "reference" and "above the sea surface" in info.value.message
    doc = document("remus100-waves", initial={"position": [0.0, 0.0, -0.5]})
    with pytest.raises(ConfigError) as info:
        from_document(doc, "x")
    assert info.value.key == "initial.position[2]"


def test_a_vehicle_that_leaves_the_water_stops_the_run_with_a_message():
    """The REMUS 100 at 0.3 m under 2-m waves broaches: the run stops, naming the time and height."""
    doc = document("remus100-waves", simulation={"t_final": 120.0})
    doc["guidance"]["waypoints"] = [[0.0, 0.0, 0.3], [400.0, 0.0, 0.3]]
    doc["initial"]["position"] = [0.0, 0.0, 0.3]
    result = auvtrack.simulate(from_document(doc, "x"))
    assert result.status == "failed" and "left the water" in result.message, result.message
    assert result.columns(["z"])[:, 0].min() > -0.5


def test_waves_at_the_vehicle_columns_and_seeds():
    """eta_w and vc_* are the sea state's at O; the same seed gives the same run bit for bit, another another."""
    doc = document("remus100-waves", simulation={"t_final": 20.0})
    scenario = from_document(doc, "x")
    result = auvtrack.simulate(scenario)
    d = result.data
    sea = scenario.current.sea
    k = len(d["t"]) // 2
    p = (d["x"][k], d["y"][k], d["z"][k])
    assert d["eta_w"][k] == pytest.approx(sea.elevation(d["t"][k], p[0], p[1]), abs=1e-12)
    np.testing.assert_allclose([d["vc_n"][k], d["vc_e"][k], d["vc_d"][k]],
                               np.array(sea.velocity(d["t"][k], p)) + (0.0, 0.2, 0.0), atol=1e-12)
    again = auvtrack.simulate(from_document(document("remus100-waves", simulation={"t_final": 20.0}), "x"))
    np.testing.assert_array_equal(again.data["z"], d["z"])
    other = document("remus100-waves", simulation={"t_final": 20.0}, waves={"seed": 2})
    assert not np.array_equal(auvtrack.simulate(from_document(other, "x")).data["z"], d["z"])


@pytest.mark.parametrize("change, key", [
    ({"current": {"kind": "profile", "depths": [0.0, 5.0, 2.0], "velocities": [[0, 0, 0]] * 3}}, "current.depths"),
    ({"current": {"kind": "profile", "depths": [0.0, 5.0], "velocities": [[0, 0, 0]] * 3}}, "current.velocities"),
    ({"current": {"kind": "profile", "file": "no-such-profile.csv"}}, "current.file"),
    ({"waves": {"hs": -1.0, "tp": 8.0}}, "waves.hs"),
    ({"waves": {"hs": 1.0}}, "waves.tp"),
    ({"waves": {"hs": 1.0, "tp": 8.0, "spectrum": "bretschneider"}}, "waves.spectrum"),
    ({"waves": {"hs": 1.0, "tp": 8.0, "seed": 1.5}}, "waves.seed"),
    ({"waves": {"hs": 1.0, "tp": 8.0, "height": 1.5}}, "waves.height"),
    ({"controller": {"water": "exact"}}, "controller.water"),
])
def test_bad_ocean_settings_are_one_line_naming_the_key(change, key, tmp_path):
    doc = document("exercise3-dynamic-profile")
    for table, values in change.items():
        doc[table] = {**doc.get(table, {}), **values} if table == "controller" else values
    path = tmp_path / "bad.toml"
    path.write_text(dumps(doc))
    done = cli("check", path)
    assert done.returncode == 2, done.stdout
    assert done.stderr.strip().startswith(f"error: {path}: {key}"), done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_saved_waves_run_reads_back_through_plot_and_report(tmp_path):
    """A run with waves writes vc_*, eta_w and ocean.png; plot and report read it back (the picture inlined)."""
    out = tmp_path / "run"
    done = cli("run", "remus100-waves", "--out", out, "--t-final", "6", "--no-video")
    assert done.returncode == 0, done.stderr
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert {"vc_n", "vc_e", "vc_d", "eta_w"} <= set(header)
    (out / "ocean.png").unlink()
    assert cli("plot", out).returncode == 0 and (out / "ocean.png").is_file()
    done = cli("report", out)
    assert done.returncode == 0, done.stderr
    assert "the ocean at the vehicle" in (out / "report.html").read_text()


@pytest.mark.parametrize("name", ["exercise3-dynamic-profile", "remus100-alos"])
def test_saved_runs_of_a_profile_and_of_mss_current_read_back(name, tmp_path):
    """The summary describes the water as a table of its kind; the run reads back with its vc_* columns."""
    from auvtrack.results.result import Result
    from auvtrack.results.saved import read_saved
    from auvtrack.results.tables import jsonable

    result = auvtrack.simulate(auvtrack.load(name).with_simulation(t_final=3.0))
    result.to_csv(tmp_path / "trajectory.csv")
    import json

    (tmp_path / "summary.json").write_text(json.dumps(jsonable(result.summary())))
    back = Result(**read_saved(tmp_path))
    assert back.settings["current_inertial"]["kind"] == ("profile" if "profile" in name else "changes")
    np.testing.assert_array_equal(back["vc_n"], result["vc_n"])
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0].split(",")
    keep = [i for i, c in enumerate(header) if c != "vc_e"]
    lines = (tmp_path / "trajectory.csv").read_text().splitlines()
    (tmp_path / "trajectory.csv").write_text("\n".join(",".join(r.split(",")[i] for i in keep) for r in lines) + "\n")
    with pytest.raises(ConfigError, match="column vc_e missing"):
        read_saved(tmp_path)


def test_a_sweep_over_wave_seeds_runs_through_simulate(tmp_path):
    """remus100-waves is path following (LOS and the autopilots), which no compiled kernel covers: the sweep runs
    through SciPy, each seed its own sea (a cascade in waves is compiled: tests/test_sweep_ocean_kernel.py)."""
    import csv

    doc = document("remus100-waves", simulation={"t_final": 8.0})
    doc["sweep"] = {"vary": {"waves.seed": [1, 2, 1]}}
    path = tmp_path / "waves-sweep.toml"
    path.write_text(dumps(doc))
    done = cli("sweep", path, "--out", tmp_path / "out")
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "out" / "runs.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["engine"] for r in rows] == ["scipy"] * 3 and [r["status"] for r in rows] == ["ok"] * 3
    assert rows[0]["ze_end"] == rows[2]["ze_end"] != rows[1]["ze_end"]  # same seed, same run; another, another
