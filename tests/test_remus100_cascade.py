"""The cascade on the REMUS 100: computed torque through the fins, allocation, scenarios, check and outputs."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.references import cross_track as path_cross_track
from auvtrack.scenario.reader import from_document
from auvtrack.scenario.toml_text import dumps
from auvtrack.vehicles.remus.cascade import fin_force_basis
from auvtrack.vehicles.remus.model import Remus100
from clitools import cli
from test_dynamic_scenarios import document, scenario

LIMITS = {"delta_r": math.radians(15), "delta_s": math.radians(15), "n_rpm": 1525.0}


def cross_track(scenario, result) -> np.ndarray:
    """|error of E across the reference's tangent|, m, at each sample."""
    error = np.stack([result["err_x"], result["err_y"], result["err_z"]], axis=1)
    return path_cross_track(scenario.reference.path, result.t, error)


def test_the_force_basis_is_what_the_fins_make():
    """A unit pitch moment of the stern planes comes with Z = -1/x_s, a unit yaw moment of the rudder with Y = 1/x_r."""
    model = Remus100()
    g = fin_force_basis(model)
    nu = [1.5, 0.1, -0.05, 0.0, 0.0, 0.0]
    for column, controls in ((1, [0.0, 0.07, 0.0]), (2, [0.05, 0.0, 0.0])):
        tau = model.actuator_forces(nu, nu, controls)
        moment = tau[4] if column == 1 else tau[5]
        np.testing.assert_allclose(tau[1:3], moment * g[1:3, column], rtol=1e-12)


def test_the_allocated_actuators_make_the_force_the_law_asked_for():
    """Within the limits, the fins and propeller make tau of the velocity stage in X, Y, Z, M and N exactly."""
    s = scenario("remus100-helix")
    loop = s.closed_loop()
    rng = np.random.default_rng(4)
    x0 = np.array(loop.initial_state(s.initial_pose))
    for _ in range(20):
        x = x0 + np.concatenate([rng.uniform(-1, 1, 6) * [0.05, 0.05, 0.05, 0.005, 0.005, 0.005],
                                 rng.uniform(-1, 1, 6) * [0.02, 0.005, 0.005, 0.002, 0.002, 0.002], np.zeros(3)])
        t = 0.0  # the reference where the initial state has E
        command = loop.stages[0](t, x.tolist())
        controls = loop.stages[1](t, x.tolist(), command)
        assert not controls.saturated
        _, nu_r = loop.plant.measure_at(t, x.tolist())
        made = s.dynamics.model.actuator_forces(x[6:12], nu_r, controls)
        np.testing.assert_allclose(made[[0, 1, 2, 4, 5]], np.asarray(command.tau)[[0, 1, 2, 4, 5]], rtol=1e-9,
                                   atol=1e-9)


def test_velocity_errors_decay_at_k_v_with_fast_actuators():
    """No saturation, fin and propeller lags of 2 ms: V_adr - nu_r on u, q, r decays as exp(-K_v t) (D1-D3)."""
    base = scenario("remus100-helix", controller={"velocity_gain": [0.8, 1.5, 1.2]})
    fast = Remus100(current_axes="full", fin_time_constant=0.002, rpm_time_constant=0.002)
    start = list(base.dynamics.initial_velocity)
    start[0] += 0.1
    start[4] += 0.01
    start[5] -= 0.015
    s = replace(base, dynamics=replace(base.dynamics, model=fast, initial_velocity=tuple(start),
                                       initial_actuators=None)).with_simulation(t_final=6.0, sample=0.05,
                                                                                rtol=1e-9, atol=1e-9)
    r = auvtrack.simulate(s)
    assert r.status == "ok" and not r["saturated"].any()
    for name, kv in zip(("u", "q", "r"), (0.8, 1.5, 1.2)):
        z = r[f"{name}_cmd"] - r[name]
        expected = z[0] * np.exp(-kv * r.t)
        assert abs(z[0]) > 5e-3
        assert np.abs(z - expected).max() <= 0.01 * abs(z[0]), name


@pytest.fixture(scope="module")
def helix():
    s = scenario("remus100-helix").with_simulation(t_final=140.0)
    return s, auvtrack.simulate(s)


@pytest.fixture(scope="module")
def survey():
    s = scenario("remus100-survey").with_simulation(t_final=240.0)
    return s, auvtrack.simulate(s)


@pytest.mark.parametrize("case, first_turn", [("helix", 2 * math.pi / 0.05), ("survey", (160 + 40 * math.pi) / 1.5)])
def test_scenarios_track_within_centimetres_after_the_first_turn_without_saturating(case, first_turn, request):
    s, r = request.getfixturevalue(case)
    assert r.status == "ok" and r.t[-1] > first_turn
    after = r.t >= first_turn
    error = np.linalg.norm(np.stack([r["err_x"], r["err_y"], r["err_z"]], axis=1), axis=1)
    assert error[after].max() < 0.03 and cross_track(s, r)[after].max() < 0.01  # against a 1.6 m vehicle
    assert r.actuators()["time_saturated_s"]["any"] <= 1.0
    for name, limit in LIMITS.items():  # the columns never leave the limits
        assert np.abs(r[name]).max() <= limit * (1 + 1e-12) and np.abs(r[f"{name}_cmd"]).max() <= limit * (1 + 1e-12)


def test_started_without_the_sideslip_the_helix_saturates_only_at_first():
    """From E on the reference with nu_r = V_adr(0), the rudder saturates for seconds while the sideslip builds up."""
    doc = document("remus100-helix", simulation={"t_final": 140.0})
    doc["initial"] = {"position": [-0.9918108857661403, -29.92915636530242, 4.893734547953628],
                      "attitude": [0.0, -0.1064664729440701, -0.07130746478529033],
                      "velocity": [1.411559421, 0.0, 0.0, 0.0, 0.0, 0.0]}
    s = from_document(doc, "cold")
    r = auvtrack.simulate(s)
    seconds = r.actuators()["time_saturated_s"]
    assert 0.5 <= seconds["delta_r"] <= 8.0 and r.t[r["saturated"] > 0].max() < 10.0
    assert cross_track(s, r)[r.t >= 2 * math.pi / 0.05].max() < 0.01


def test_check_warns_for_a_reference_too_slow_for_the_fins_and_not_for_the_helix(tmp_path):
    quiet = cli("check", "remus100-helix")
    assert quiet.returncode == 0 and "warning" not in quiet.stdout and "rudder: yaw moment" in quiet.stdout
    slow = document("remus100-helix", reference={"omega": 0.2 / 30.0, "climb_rate": 0.02},
                    simulation={"t_final": 100.0})
    slow["initial"] = {"position": [-1.0, -30.0, 5.0], "velocity": [0.2, 0.0, 0.0, 0.0, 0.0, 0.0]}
    path = tmp_path / "slow.toml"
    path.write_text(dumps(slow))
    done = cli("check", path)
    assert done.returncode == 0, done.stderr
    warnings = [line for line in done.stdout.splitlines() if line.startswith("warning: fins:")]
    assert warnings and all("m/s through the water" in w and "N m" in w for w in warnings)


@pytest.mark.parametrize("changes, key", [
    ({"vehicle": {"actuated": ["u", "v", "r"]}}, "vehicle.actuated"),
    ({"vehicle": {"thrusters": "four-thruster"}}, "vehicle.thrusters"),
    ({"vehicle.dynamics": {"current_axes": "diagonal"}}, "vehicle.dynamics.current_axes"),
    ({"initial": {"actuators": [0.3, 0.0, 900.0]}}, "initial.actuators[0]"),
    ({"controller": {"model": {"mass": 1.1}}}, "controller.model"),
    ({"controller": {"actuator_lead": [0.1, 0.0, 0.3]}}, "controller.actuator_lead"),
])
def test_bad_remus_settings_are_one_line_errors_naming_the_key(changes, key):
    with pytest.raises(ConfigError) as info:
        scenario("remus100-helix", **changes)
    assert info.value.key == key and "\n" not in str(info.value)


def test_remus_keys_are_refused_on_other_vehicles():
    for changes, key in (({"vehicle.dynamics": {"current_axes": "yaw"}}, "vehicle.dynamics.current_axes"),
                         ({"initial": {"actuators": [0.0, 0.0, 0.0]}}, "initial.actuators")):
        with pytest.raises(ConfigError) as info:
            from_document(document("exercise3-dynamic", **changes), "x")
        assert info.value.key == key


def test_the_same_actuation_may_be_repeated_and_yaw_axes_chosen():
    axes = {"vehicle.dynamics": {"current_axes": "yaw"}}
    s = scenario("remus100-helix", vehicle={"actuated": ["u", "q", "r"]}, **axes)
    assert s.dynamics.model.current_axes == "yaw" and s.actuation.actuated == (0, 4, 5)


def test_a_run_writes_actuators_png_and_plot_redraws_it(tmp_path):
    out = tmp_path / "run"
    done = cli("run", "remus100-helix", "--t-final", "5", "--no-video", "--out", out)
    assert done.returncode == 0, done.stderr
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert {"delta_r", "delta_s", "n_rpm", "delta_r_cmd", "delta_s_cmd", "n_rpm_cmd", "u_g", "saturated"} <= set(header)
    assert not any(c.startswith("thrust_") for c in header) and not (out / "thrusters.png").exists()
    summary = json.loads((out / "summary.json").read_text())
    fractions = summary["actuators"]["peak_fraction_of_limit"]
    data = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    assert fractions["delta_r"] == pytest.approx(np.abs(data["delta_r"]).max() / LIMITS["delta_r"])
    assert summary["settings"]["dynamics"]["current_axes"] == "full"
    before = {n: (out / n).read_bytes() for n in ("actuators.png", "velocity_tracking.png")}
    for name in before:
        (out / name).write_bytes(b"")
    again = cli("plot", out)
    assert again.returncode == 0, again.stderr
    assert {n: (out / n).read_bytes() for n in before} == before


def test_check_s_nominal_motion_is_bounded_and_says_when_it_stopped_early(tmp_path, monkeypatch):
    # A reference far too slow for the fins makes the nominal motion (fins unlimited) stiff: it took
    # 287 s of `check`. It now has a wall-time budget, and check says how far it got.
    import auvtrack.vehicles.remus.fin_check as fin_check

    monkeypatch.setattr(fin_check, "NOMINAL_WALL_TIME", 0.3)
    monkeypatch.setattr("auvtrack.checks.thrust.NOMINAL_WALL_TIME", 0.3)
    slow = document("remus100-helix", reference={"omega": 0.2 / 30.0})
    path = tmp_path / "slow.toml"
    path.write_text(dumps(slow))
    done = cli("check", path)
    assert done.returncode == 0, done.stderr
    note = [line for line in done.stdout.splitlines() if line.startswith("(the nominal motion was computed to t =")]
    assert len(note) == 1 and "within check's 0.3 s budget" in note[0], done.stdout
    assert any(line.startswith("warning: fins:") for line in done.stdout.splitlines())


def test_time_at_the_limits_is_said_beside_the_status():
    from auvtrack.autopilots.manoeuvre import limit_lines

    summary = {"t_end": 300.0,
               "actuators": {"peak_fraction_of_limit": {"delta_r": 1.0, "delta_s": 0.4, "n_rpm": 0.6},
                             "time_saturated_s": {"delta_r": 300.0, "delta_s": 0.0, "n_rpm": 0.0, "any": 300.0}},
               "thrust": {"peak_fraction_of_limit": {"thrust_1": 0.3, "thrust_2": 1.0}, "time_saturated_s": 2.5}}
    lines = dict(limit_lines(summary))
    assert lines["actuators"] == ("peaks rudder 100 %, stern planes 40 %, propeller 60 % of their limits; at a limit: "
                                  "rudder 300 s (any one 300 s of 300 s)")
    assert lines["thrusters"] == "peak 100 % of a limit (thrust_2); saturated 2.5 s of 300 s"
    assert limit_lines({"t_end": 10.0}) == []
