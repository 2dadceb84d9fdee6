"""Path following and the manoeuvres of the REMUS 100, against closed forms and the run's own steady state.

- plain LOS on a straight leg in a steady cross current settles at y_e = Delta tan(beta_c) (to 5 %);
- ILOS and ALOS remove the offset (|y_e| < 0.05 m), ALOS's estimate converges to beta_c (within 0.5 deg);
- the turning circle's steady diameter (fitted circle) equals 2 U / r of its own steady state;
- the zigzag reverses the rudder where the heading crosses +-b;
- every new key is refused naming its dotted key, hostile inputs end in one line and exit 2.
"""

from __future__ import annotations

import copy
import json
import math
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.bundled import builtin_text
from auvtrack.scenario.reader import from_document
from auvtrack.scenario.toml_text import dumps
from clitools import cli

#: One worker: the module's fixtures (long runs) are made once.
pytestmark = pytest.mark.xdist_group("path-following")

LEG = {
    "description": "one straight leg in a cross current",
    "vehicle": {"dynamics": {"model": "remus100"}},
    "controller": {"type": "path-following", "rpm": 1000.0, "rate": 20.0},
    "guidance": {"law": "los", "look_ahead": 20.0, "switch_radius": 5.0,
                 "waypoints": [[0.0, 0.0, 10.0], [2000.0, 0.0, 10.0]]},
    "current": {"velocity": [0.0, 0.3, 0.0]},
    "initial": {"position": [0.0, 0.0, 10.0], "velocity": [1.5, 0, 0, 0, 0, 0], "actuators": [0.0, 0.0, 1000.0]},
    "simulation": {"t_final": 400.0, "sample": 0.5},
}


def _leg_run(law: str, **guidance):
    doc = copy.deepcopy(LEG)
    doc["guidance"].update(law=law, **guidance)
    return auvtrack.simulate(from_document(doc, f"leg-{law}"))


@pytest.fixture(scope="module")
def los_run():
    return _leg_run("los")


def test_los_settles_at_look_ahead_times_tan_crab_angle(los_run):
    d = los_run.data
    tail = d["t"] > 300.0
    y_e, beta_c = d["y_e"][tail], d["beta_c"][tail]
    theory = 20.0 * np.tan(beta_c)
    assert np.ptp(y_e) < 0.01 * abs(y_e.mean())  # settled
    assert abs(y_e.mean()) > 1.0  # a real offset: 0.3 m/s across at about 1.6 m/s
    assert y_e.mean() == pytest.approx(theory.mean(), rel=0.05)
    assert (d["leg"] == 0).all()


@pytest.mark.parametrize("law", ["ilos", "alos"])
def test_ilos_and_alos_remove_the_offset(law):
    # ILOS's integral mode is the slow one: with its default kappa 0.25 m/s 1.1 m at 100 s, 0.07 m at 300 s,
    # 0.02 m at 400 s; kappa 1 m/s settles within 300 s
    d = (_leg_run(law, kappa=1.0) if law == "ilos" else _leg_run(law)).data
    tail = d["t"] > 300.0
    assert np.abs(d["y_e"][tail]).max() < 0.05
    if law == "alos":
        assert np.degrees(np.abs(d["beta_hat"][tail] - d["beta_c"][tail])).max() < 0.5


def test_turning_circle_steady_diameter_is_2u_over_r():
    r = auvtrack.simulate(auvtrack.load("remus100-turning-circle"))
    m = r.summary()["manoeuvre"]
    for key in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m", "steady_speed_m_s",
                "steady_yaw_rate_deg_s", "drift_angle_deg"):
        assert m[key] is not None and math.isfinite(m[key]), key
    assert m["steady_turning_diameter_m"] == pytest.approx(2 * m["steady_speed_m_s"] / math.radians(
        abs(m["steady_yaw_rate_deg_s"])), rel=0.01)
    assert abs(r["z"][r.t > 100.0] - 10.0).max() < 0.5  # the stern planes hold the depth during the turn
    assert r["delta_r_cmd"][r.t >= 100.0] == pytest.approx(math.radians(15.0))
    # the full rudder is asked for exactly: at its limit 200 s, never saturated (nothing clipped)
    use = r.summary()["actuators"]
    assert use["time_at_limit_s"]["delta_r"] == pytest.approx(200.0, abs=1.0)
    assert use["time_saturated_s"]["delta_r"] == 0.0


def test_zigzag_reverses_at_plus_minus_b():
    r = auvtrack.simulate(auvtrack.load("remus100-zigzag").with_simulation(t_final=140.0))
    m = r.summary()["manoeuvre"]
    for key in ("initial_turning_time_s", "first_overshoot_deg", "second_overshoot_deg", "time_to_check_yaw_s",
                "period_s"):
        assert m[key] is not None and m[key] > 0, key
    psi = np.degrees(np.unwrap(r["psi"]))
    change = psi - psi[np.searchsorted(r.t, 100.0)]
    rudder = np.degrees(r["delta_r_cmd"])
    flips = np.nonzero(np.diff(np.sign(rudder[r.t >= 100.0])))[0]
    assert len(flips) >= 3
    at = change[r.t >= 100.0][flips + 1]
    assert np.abs(np.abs(at) - 10.0).max() < 1.0  # within an output sample (0.1 s at up to 7 deg/s) of +-b


def test_a_path_following_run_has_its_columns_legs_and_picture(tmp_path):
    doc = copy.deepcopy(LEG)
    doc["guidance"]["waypoints"] = [[0.0, 0.0, 10.0], [150.0, 0.0, 10.0], [150.0, 150.0, 20.0]]
    doc["simulation"]["t_final"] = 200.0
    out = tmp_path / "run"
    path = tmp_path / "pf.toml"
    path.write_text(dumps(doc))
    done = cli("run", path, "--out", out, "--no-video")
    assert done.returncode == 0, done.stderr
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    for name in ("y_e", "z_e", "leg", "psi_d", "theta_d", "beta_hat", "alpha_hat", "beta_c", "alpha_c"):
        assert name in header
    assert (out / "path_following.png").exists() and (out / "report.html").exists()
    summary = json.loads((out / "summary.json").read_text())
    legs = summary["path_following"]["legs"]
    assert [leg["leg"] for leg in legs] == [0, 1, 2]
    assert "leg 1" in done.stdout
    # a saved path-following run reads back: its pictures and report are made again from the folder
    (out / "path_following.png").unlink()
    again = cli("plot", out)
    assert again.returncode == 0, again.stderr
    assert (out / "path_following.png").exists()
    assert cli("report", out).returncode == 0
    # and a damaged one is refused with one line: a guidance column missing
    lines = (out / "trajectory.csv").read_text().splitlines()
    at = lines[0].split(",").index("beta_hat")
    (out / "trajectory.csv").write_text("\n".join(",".join(c for i, c in enumerate(line.split(",")) if i != at)
                                                  for line in lines) + "\n")
    broken = cli("plot", out)
    assert broken.returncode != 0 and "beta_hat" in broken.stderr and "Traceback" not in broken.stderr


BAD = [
    (("guidance", "law"), "pid", "guidance.law"),
    (("guidance", "look_ahead"), -5.0, "guidance.look_ahead"),
    (("guidance", "look_ahead_h"), 0.0, "guidance.look_ahead_h"),
    (("guidance", "switch_radius"), 5000.0, "guidance.switch_radius"),
    (("guidance", "waypoints"), [[0.0, 0.0, 10.0]], "guidance.waypoints"),
    (("guidance", "waypoints"), [[0.0, 0.0, 10.0], [float("nan"), 0.0, 10.0]], "guidance.waypoints"),
    (("guidance", "waypoints"), "here", "guidance.waypoints"),
    (("guidance", "kappa"), -1.0, "guidance.kappa"),
    (("guidance", "gamma_h"), "fast", "guidance.gamma_h"),
    (("guidance", "observer_gain"), 0.0, "guidance.observer_gain"),
    (("guidance", "lookahead"), 20.0, "guidance.lookahead"),
    (("controller", "rate"), 0.0, "controller.rate"),
    (("controller", "heading"), 10.0, "controller.heading"),
    (("controller", "gains"), {"lamb": 1.0}, "controller.gains.lamb"),
]


@pytest.mark.parametrize("where, value, key", BAD, ids=[b[2] + "=" + str(b[1])[:12] for b in BAD])
def test_every_new_key_is_refused_with_its_dotted_key(where, value, key, tmp_path):
    doc = copy.deepcopy(LEG)
    if where[1].startswith("look_ahead_"):
        del doc["guidance"]["look_ahead"]
    doc[where[0]][where[1]] = value
    path = tmp_path / "bad.toml"
    path.write_text(dumps(doc))
    done = cli("check", path)
    assert done.returncode == 2, (done.stdout, done.stderr)
    line = done.stderr.strip()
    assert line.startswith(f"error: {path}: {key}") and "\n" not in line and "Traceback" not in line, line


MANOEUVRE_BAD = [
    ("kind", "spiral", "controller.kind"),
    ("rudder_deg", 40.0, "controller.rudder_deg"),
    ("rudder_deg", -5.0, "controller.rudder_deg"),
    ("execute_s", 1e6, "controller.execute_s"),
    ("depth", 300.0, "controller.depth"),
    ("heading_deg", 10.0, "controller.heading_deg"),  # a zigzag's key in a turning circle
    ("gain", 1.0, "controller.gain"),
]


@pytest.mark.parametrize("key, value, dotted", MANOEUVRE_BAD, ids=[m[2] + "=" + str(m[1]) for m in MANOEUVRE_BAD])
def test_manoeuvre_keys_are_refused_with_their_dotted_key(key, value, dotted, tmp_path):
    doc = tomllib.loads(builtin_text("remus100-turning-circle"))
    doc["controller"][key] = value
    path = tmp_path / "bad.toml"
    path.write_text(dumps(doc))
    done = cli("check", path)
    assert done.returncode == 2
    assert done.stderr.strip().startswith(f"error: {path}: {dotted}"), done.stderr


@pytest.mark.e2e
def test_remus100_alos_converges_on_every_leg():
    """MSS's 3-D case in MSS's changing current: |y_e|, |z_e| < 0.5 m before each switch after the first 100 s
    of the leg (about 5 s), except leg 4, across which the current rises from 800 s: ALOS's estimate lags
    the growing crab angle and the leg ends about 1 m off (the scenario's description says 0.96 m)."""
    r = auvtrack.simulate(auvtrack.load("remus100-alos"))
    d = r.data
    legs = np.unique(d["leg"]).astype(int)
    assert legs.tolist() == list(range(7))
    for k in legs[1:]:
        m = d["leg"] == k
        late = m & (d["t"] >= d["t"][m][0] + 100.0)
        if k == 4:
            assert 0.5 < abs(d["y_e"][m][-1]) < 1.2 and np.abs(d["z_e"][late]).max() < 0.5
            continue
        assert np.abs(d["y_e"][late]).max() < 0.5 and np.abs(d["z_e"][late]).max() < 0.5, k
        assert np.degrees(abs(d["beta_hat"][late][-1] - d["beta_c"][late][-1])) < 0.5
    at_limit = np.abs(d["delta_r_cmd"]) >= np.radians(15.0) - 1e-9
    assert at_limit.mean() * r.t[-1] < 30.0  # rudder at its stop only briefly after the switches


@pytest.mark.parametrize(("name", "budget"), [("remus100-los-survey", "1e-6"), ("remus100-turning-circle", "1e-6"),
                                              ("remus100-zigzag", "0.05")])
def test_a_guided_run_stopped_early_writes_what_it_has_and_plot_redraws_it(tmp_path, name, budget):
    """A path-following run stopped at its first sample, a manoeuvre stopped before its measures: before, their own
    picture raised (an empty reduction, a missing execute time) and the run ended in an internal error."""
    out = tmp_path / "o"
    done = cli("run", name, "--max-wall-time", budget, "--no-video", "--out", out)
    assert done.returncode == 3 and "internal error" not in done.stderr, done.stderr
    assert json.loads((out / "summary.json").read_text())["status"] == "failed"
    assert {"trajectory.csv", "trajectory.png", "report.html"} <= {p.name for p in out.iterdir()}
    again = cli("plot", out)
    assert again.returncode == 0 and "internal error" not in again.stderr, again.stderr
