"""The compiled closed loop of the REMUS 100 under the depth and heading autopilots against Python's and simulate."""

from __future__ import annotations

import dataclasses
import math
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.sweeps import autopilot_kernel, bulk
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep

# One xdist worker compiles (or loads) the Numba kernels once for all of these.
pytestmark = pytest.mark.xdist_group("numba-kernel")

AUTOPILOT = builtin_text("remus100-autopilot")
#: Sent down to 60 m and round to -120 deg through a strong cross current: the stern planes and the rudder
#: sit at their stops for seconds, the reference yaw rate at its limit.
HARD = (AUTOPILOT.replace("depth = 30.0", "depth = 60.0").replace("heading = 50.0", "heading = -120.0")
        .replace("velocity = [-0.492403876506104, 0.0868240888334652, 0.0]", "velocity = [0.3, -0.9, 0.0]"))


def scenario(text: str = AUTOPILOT, **sim):
    return from_document(tomllib.loads(text), "autopilot").with_simulation(**sim)


@pytest.mark.parametrize("text", [AUTOPILOT, HARD], ids=["published", "hard"])
def test_compiled_autopilot_right_hand_side_is_the_python_one_on_random_states(text):
    sc = scenario(text)
    assert autopilot_kernel.supports(sc) is None
    loop = sc.closed_loop()
    x0, ip, fp = autopilot_kernel.pack(sc)
    assert x0.shape == (22,) and np.array_equal(x0, loop.initial_state(sc.initial_pose))
    rng = np.random.default_rng(11)
    limits = loop.plant.model.limits
    # pose, velocity over ground, actuators, then the seven states: r_d beyond r_max half the time (its rate
    # stops there), sigma beyond the boundary layer (the switch saturates)
    spread = np.array([5, 5, 3, 0.1, 0.2, 3.0, 0.5, 0.2, 0.2, 0.05, 0.1, 0.2, 0.2, 0.2, 500,
                       5.0, 20.0, 2.0, 5.0, 2.0, 0.15, 0.05])
    for _ in range(60):
        t = float(rng.uniform(0.0, 300.0))
        x = x0 + rng.normal(0.0, spread)
        x[12:15] = np.clip(x[12:15], -limits, limits)
        got, ok = autopilot_kernel.rhs(t, x, ip, fp)
        assert ok
        np.testing.assert_array_equal(got, loop(t, x))  # the same statements, the same libm: bit for bit


@pytest.mark.parametrize("text, method", [(AUTOPILOT, "RK45"), (HARD, "DOP853")], ids=["published-RK45",
                                                                                         "hard-DOP853"])
def test_a_whole_autopilot_run_takes_scipys_steps_and_gives_simulates_row(text, method):
    """The kernel takes SciPy's steps (nfev and steps equal), O ends where simulate's ends (to 1e-12 m: the
    same arithmetic, the two OpenBLAS builds aside) and the row's step responses and fin use are the
    summary's, made by the same functions from the same samples."""
    sc = scenario(text, method=method)
    alone = auvtrack.simulate(sc)
    x0, ip, fp = autopilot_kernel.pack(sc)
    v = dict(zip(autopilot_kernel.OUTPUTS, autopilot_kernel.integrate_batch(x0[None], ip[None], fp[None])[0]))
    assert v["status"] == 0 and v["t_end"] == sc.simulation.t_final
    assert (v["nfev"], v["steps"]) == (alone.nfev, alone.steps)
    np.testing.assert_allclose([v["xe_end"], v["ye_end"], v["ze_end"]],
                               [alone["xe"][-1], alone["ye"][-1], alone["ze"][-1]], rtol=0, atol=1e-12)
    row = autopilot_kernel.row_metrics(v)
    summary = alone.summary()
    want = {**{f"{k}.{e}": x for k, t in summary["manoeuvre"].items() if isinstance(t, dict) and k != "fins"
               for e, x in t.items() if x is not None},
            "band_pct": summary["manoeuvre"]["band_pct"],
            "actuators.peak_fraction": max(summary["actuators"]["peak_fraction_of_limit"].values()),
            "actuators.time_saturated_s": summary["actuators"]["time_saturated_s"]["any"]}
    assert set(want) <= set(row)
    for key, value in want.items():
        assert row[key] == pytest.approx(value, rel=1e-12, abs=1e-12), key


def test_an_autopilot_sweep_is_compiled_with_simulates_rows():
    """Each run packed from its own scenario (no bulk keys), made by the kernel; rows equal to simulate's, key for
    key: runs too short to settle their depth have no settling time for it in either (the heading's they
    have), some in a strong current saturate."""
    text = AUTOPILOT.replace("t_final = 200.0", "t_final = 120.0") + """
[sweep]
runs = 3
seed = 4
[sweep.vary]
"current.velocity" = { uniform = [[-0.9, -0.9, 0.0], [0.9, 0.9, 0.0]] }
"controller.depth" = [10.0, 40.0]
"""
    spec = parse_sweep(tomllib.loads(text), "autopilot")
    assert bulk.plan(spec) is None  # controller.depth is no bulk key
    fast = run_chunk(spec, range(spec.total), engine="auto")
    slow = run_chunk(spec, range(spec.total), engine="scipy")
    assert [r["engine"] for r in fast] == ["compiled"] * 6
    assert all("depth_m.settling_time_s" not in r for r in slow)  # 120 s: the depth filter is still on its way
    assert all(0 < r["heading_deg.settling_time_s"] < 120 for r in slow)
    assert any(r["actuators.time_saturated_s"] > 0 for r in slow)
    skip = {"engine", "wall_time_s"}
    for a, b in zip(fast, slow):
        assert set(a) - skip == set(b) - skip
        assert (a["status"], a["nfev"], a["steps"]) == (b["status"], b["nfev"], b["steps"])
        for key in set(b) - skip:
            if isinstance(b[key], float):
                assert a[key] == pytest.approx(b[key], rel=1e-12, abs=1e-12), key
            else:
                assert a[key] == b[key], key


def test_what_the_autopilot_kernel_leaves_to_simulate_says_why():
    base = scenario()
    assert autopilot_kernel.supports(base.with_simulation(method="LSODA")) == "method LSODA"
    assert bulk.kernel_for(base) is autopilot_kernel  # the built-in scenario as shipped
    usbl, doc = tomllib.loads(builtin_text("remus100-survey-usbl")), tomllib.loads(AUTOPILOT)
    doc["controller"]["rate"] = 50.0  # the filter's estimate in the loop needs a sampled autopilot
    doc["sensors"], doc["navigation"] = usbl["sensors"], usbl["navigation"]
    navigated = from_document(doc, "navigated")
    assert autopilot_kernel.supports(navigated) == "navigation in the loop"
    assert bulk.kernel_for(navigated) is None
    assert "not the depth and heading autopilots" in autopilot_kernel.supports(auvtrack.load("remus100-survey"))
    for name in ("remus100-los-survey", "remus100-zigzag", "remus100-helix"):  # guided, manoeuvre, LSODA
        assert bulk.kernel_for(auvtrack.load(name)) is None, name


def test_the_statement_of_the_law_is_the_published_controller():
    """The law's statement against Fossen's depthHeadingAutopilot written out here (PythonVehicleSimulator):
    the PI-PID depth loop and the integral sliding-mode heading law at a few states, to rounding."""
    from auvtrack.autopilots.depth_heading import DepthHeadingAutopilot, law

    ap = DepthHeadingAutopilot(30.0, math.radians(50.0), 1525.0)
    g = ap.gains
    rng = np.random.default_rng(3)
    for _ in range(20):
        z, theta, psi, w, q, r = rng.normal(0, [10, 0.2, 2, 0.3, 0.1, 0.1])
        s = rng.normal(0, [10, 30, 3, 5, 2, 0.05, 0.02])
        theta_d = g.kp_z * ((z - s[0]) + s[1] / g.t_z)
        e_theta = math.remainder(theta - theta_d, 2 * math.pi)
        delta_s = -(-g.kp_theta * e_theta - g.kd_theta * q - g.ki_theta * s[2] - g.k_w * w)
        e_psi = math.remainder(psi - s[4], 2 * math.pi)
        sigma = (r - s[5]) + 2 * g.lam * e_psi + g.lam ** 2 * s[3]
        r_r = s[5] - 2 * g.lam * e_psi - g.lam ** 2 * s[3]
        r_r_dot = s[6] - 2 * g.lam * (r - s[5]) - g.lam ** 2 * e_psi
        sat = max(-1.0, min(1.0, sigma / g.phi_b))
        delta_r = (g.t_nomoto * r_r_dot + r_r - g.k_d * sigma - g.k_sigma * sat) / g.k_nomoto
        got = law(ap.packed, 0, z, theta, psi, w, q, r, *s, False, 0.0, 0.0)
        np.testing.assert_allclose(got, (delta_r, delta_s, z - s[0], e_theta, e_psi), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("rate, t_final, sample", [(50.0, 200.0, 0.1), (9.0, 60.0, 0.1), (20.0, 37.33, 0.07)],
                         ids=["published-50Hz", "9Hz-two-RK4-steps", "interval-not-dividing"])
def test_a_sampled_autopilot_is_compiled_as_solve_held_makes_it(rate, t_final, sample):
    """The published controller sampled at ``rate``, its output held while RK4 steps advance the plant (two a
    sample at 9 Hz, where one step would be unstable on the 0.1-s fin lag), the outputs interpolated between the
    sample instants: the kernel's row is simulate's, key for key, its nfev and steps too, O to the last digit;
    where the output interval does not divide t_final, t_end is the last output sample's time, as simulate's."""
    base = scenario(t_final=t_final, sample=sample)
    sc = dataclasses.replace(base, controller=dataclasses.replace(base.controller, rate=rate))
    assert bulk.kernel_for(sc) is autopilot_kernel
    x0, ip, fp = autopilot_kernel.pack(sc)
    assert fp[autopilot_kernel.layout.SUBSTEPS] == (2 if rate == 9.0 else 1)  # solve_held's choice
    v = dict(zip(autopilot_kernel.OUTPUTS, autopilot_kernel.integrate_batch(x0[None], ip[None], fp[None])[0]))
    alone = auvtrack.simulate(sc)
    assert v["status"] == 0
    row = autopilot_kernel.row_metrics(v)
    assert (row["nfev"], row["steps"], row["t_end"]) == (alone.nfev, alone.steps, alone.t[-1])
    for c in ("xe", "ye", "ze"):
        assert row[f"{c}_end"] == pytest.approx(alone[c][-1], abs=1e-12)
    summary = alone.summary()
    assert row["actuators.peak_fraction"] == max(summary["actuators"]["peak_fraction_of_limit"].values())
    assert row["heading_deg.final"] == pytest.approx(summary["manoeuvre"]["heading_deg"]["final"], rel=1e-12)


def test_a_run_stopped_at_gimbal_lock_has_simulates_row_and_the_pieces_change_nothing(monkeypatch):
    """Started 34 m deep the vehicle pitches through 89.9 deg at 8.59 s: the kernel stops there as integrate does,
    and the row's step responses and fin use are made from the samples up to there, as simulate's. Integrated in
    pieces of two runs (the recorded samples' memory bound), the outputs are the same to the last digit."""
    doc = tomllib.loads(AUTOPILOT.replace("t_final = 200.0", "t_final = 20.0"))
    doc["sweep"] = {"vary": {"initial.position": [[0.0, 0.0, 34.0], [0.0, 0.0, 0.05]],
                             "simulation.method": ["RK45", "DOP853"]}}
    spec = parse_sweep(doc, "lock")
    fast, slow = run_chunk(spec, range(spec.total)), run_chunk(spec, range(spec.total), engine="scipy")
    assert [r["status"] for r in slow] == ["failed", "failed", "ok", "ok"]
    assert "gimbal lock" in slow[0]["message"]
    skip = {"engine", "wall_time_s"}
    for a, b in zip(fast, slow):
        assert a["engine"] == "compiled" and set(a) - skip == set(b) - skip
        for key in set(b) - skip:
            assert a[key] == (pytest.approx(b[key], rel=1e-12, abs=1e-12) if isinstance(b[key], float) else b[key]), key
    packed = [autopilot_kernel.pack(spec.scenario(k)) for k in range(spec.total)]
    x0, ip, fp = (np.array([p[i] for p in packed]) for i in range(3))
    whole = autopilot_kernel.integrate_batch(x0, ip, fp, threads=2)
    monkeypatch.setattr(autopilot_kernel, "RECORD_BYTES", 1)  # pieces of one run a thread
    np.testing.assert_array_equal(autopilot_kernel.integrate_batch(x0, ip, fp, threads=2), whole)
