"""The dynamic cascade end to end: closed-loop facts of the built-in dynamic scenarios."""

from __future__ import annotations

import re

import numpy as np
import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import from_document
from scenario_docs import document


def scenario(name: str, **changes):
    """A built-in scenario with some tables changed (as :func:`document`)."""
    return from_document(document(name, **changes), name)


def fitted_rate(t, z):
    """Decay rate of |z| by a straight-line fit of log|z| against t."""
    return -np.polyfit(t, np.log(np.abs(z)), 1)[0]


#: Initial velocities off V_adr(0) (in surge by 0.1 m/s, in the rotations by up to 0.05 rad/s).
PERTURBED = {"exercise3-dynamic": [0.2, 0.0, 0.0, 0.0, -0.02, -0.05],
             "exercise1-dynamic": [0.3, 0.0, 0.05, 0.05, 0.0, -0.05]}


@pytest.fixture(scope="module", params=sorted(PERTURBED))
def perturbed(request):
    """A dynamic scenario started with a velocity error, tight tolerances, 25 s."""
    s = scenario(request.param, initial={"velocity": PERTURBED[request.param]},
                 simulation={"t_final": 25.0, "rtol": 1e-10, "atol": 1e-11, "method": "DOP853"})
    return s, auvtrack.simulate(s)


def test_velocity_error_decays_at_the_velocity_gain(perturbed):
    """Model known, no saturation: V_adr - nu_r[ha] = z(0) exp(-K_v t), rate fitted within 1 %."""
    s, r = perturbed
    assert r.ok and not r["saturated"].any()
    kv = s.dynamics.velocity_gain[0]
    window = (r.t > 0.5) & (r.t < 6.0)
    fitted = 0
    for j in s.actuation.actuated:
        n = "uvwpqr"[j]
        z = r[f"{n}_cmd"] - r[n]
        if abs(z[0]) > 1e-2:
            assert fitted_rate(r.t[window], z[window]) == pytest.approx(kv, rel=0.01)
            fitted += 1
    assert fitted >= 3


def test_e_returns_to_integrator_tolerance(perturbed):
    s, r = perturbed
    err = np.linalg.norm(np.column_stack([r["err_x"], r["err_y"], r["err_z"]]), axis=1)
    assert err[r.t < 3].max() > 1e-3  # the velocity error did push E off the reference
    assert err[-1] < 1e-6


def test_unactuated_velocities_are_computed_and_roll_is_restored():
    """exercise3-dynamic: sway, heave and roll are states driven by the dynamics, and roll stays small."""
    r = auvtrack.simulate(auvtrack.load("exercise3-dynamic").with_simulation(t_final=40.0))
    assert np.abs(r["v"]).max() > 1e-4 and np.abs(r["p"]).max() > 1e-5
    assert np.isnan(r["v_cmd"]).all() and np.abs(r["phi"]).max() < 0.05


def test_twenty_percent_model_error_keeps_the_error_bounded():
    """Controller's mass, added mass and buoyancy +20 % (W = B kept), damping -20 %: a bounded error.

    (Over 200 s its maximum is 1.7 cm; with -20 %, +20 % it is 2.4 cm. Scaling the mass alone would
    also make the model 61 N heavy, a force the four thrusters cannot oppose.)
    """
    s = scenario("exercise3-dynamic",
                 controller={"model": {"mass": 1.2, "added_mass": 1.2, "damping": 0.8, "buoyancy": 1.2}},
                 simulation={"t_final": 60.0})
    r = auvtrack.simulate(s)
    assert r.ok
    err = np.linalg.norm(np.column_stack([r["err_x"], r["err_y"], r["err_z"]]), axis=1)
    assert 1e-3 < err.max() < 0.05


def test_dynamic_keys_are_refused_in_a_kinematic_scenario():
    with pytest.raises(ConfigError, match=r"controller.velocity_gain: only for a dynamic scenario"):
        scenario("exercise3", controller={"velocity_gain": 2.0})
    with pytest.raises(ConfigError, match=r"controller.model.mass: must be"):
        scenario("exercise3-dynamic", controller={"model": {"mass": -1.0}})


def test_sampled_controller_holds_its_output_and_errs_in_proportion_to_its_period():
    """controller.rate: thrust constant between samples (zero-order hold); E's error ~ the period (first order)."""
    peak = {}
    for rate in (10.0, 50.0):
        s = scenario("exercise3-dynamic", controller={"rate": rate}, simulation={"t_final": 20.0})
        r = auvtrack.simulate(s)
        assert r.ok
        held = r.at(np.linspace(1.001, 1.099, 7) if rate == 10.0 else np.linspace(1.001, 1.019, 7))
        assert np.ptp(held["thrust_1"]) == 0.0 and np.ptp(held["u_cmd"]) == 0.0
        assert np.ptp(held["u"]) > 0.0  # the plant moves on while the input is held
        peak[rate] = np.linalg.norm(np.column_stack([r["err_x"], r["err_y"], r["err_z"]]), axis=1).max()
    assert 1e-5 < peak[50.0] < peak[10.0] < 2e-3
    assert 3.0 < peak[10.0] / peak[50.0] < 7.0


def _weak_thrusters(limit: float) -> list[dict]:
    """The Figure 6 layout (docs/vehicles.md) with weaker thrusters."""
    where = [[-0.6, -0.15, 0.0], [-0.6, 0.15, 0.0], [-0.6, 0.0, -0.15], [-0.6, 0.0, 0.15]]
    return [{"position": p, "direction": [1.0, 0.0, 0.0], "max_thrust": limit} for p in where]


def test_check_predicts_the_thrust_the_run_needs_and_when_it_saturates(capsys):
    """check's peak thrust per thruster equals the run's (E starts on the reference); over a limit it saturates."""
    from auvtrack.checks.thrust import thrust_needed
    from auvtrack.cli.main import main

    s = scenario("exercise3-dynamic", simulation={"t_final": 40.0})
    r = auvtrack.simulate(s)
    for need in thrust_needed(s):
        assert abs(need.needed) == pytest.approx(np.abs(r[f"thrust_{need.index}"]).max(), rel=0.02)
        assert abs(need.fraction) < 1.0
    weak = scenario("exercise3-dynamic", vehicle={"thruster": _weak_thrusters(4.0)}, simulation={"t_final": 40.0})
    over = [n for n in thrust_needed(weak) if abs(n.fraction) > 1.0]
    assert over and all(n.limit in (4.0, -4.0) for n in over)
    run = auvtrack.simulate(weak)
    assert run["saturated"].any() and np.abs(run.columns([f"thrust_{i}" for i in range(1, 5)])).max() <= 4.0 + 1e-9
    assert run.summary()["thrust"]["time_saturated_s"] > 0
    assert main(["check", "exercise3-dynamic"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"thruster 1 needs 7\.\d+ N at t = 1\d(\.\d+)? s \(steepest point of the reference\), "
                     r"its limit is 25 N \(30 %\)", out), out


def test_a_sampled_controller_is_bounded_like_any_run():
    # Each controller sample restarts the integrator: t_final x rate samples count against max_steps.
    with pytest.raises(ConfigError, match=r"controller\.rate: t_final x rate = 2e\+09"):
        auvtrack.simulate(scenario("exercise3-dynamic", controller={"rate": 1e7}))
    # And the wall-time budget covers all the samples together, not each one.
    s = scenario("exercise3-dynamic", controller={"rate": 2000.0}, simulation={"max_wall_time": 0.5})
    r = auvtrack.simulate(s)
    assert r.status == "failed" and r.message.startswith("time budget reached: 0.5 s")
    assert 0 < r.t[-1] < s.simulation.t_final
