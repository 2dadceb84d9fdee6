"""The compiled closed loop of a vehicle steered by fins (the REMUS 100's cascade) against Python's and simulate."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.sweeps import bulk, dynamic_kernel, fin_kernel
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep
from kernel_helpers import assert_compiled_run_is_simulates, unlimited

# One xdist worker compiles (or loads) the Numba kernels once for all of these.
pytestmark = pytest.mark.xdist_group("numba-kernel")

SURVEY = builtin_text("remus100-survey")
# the published current axes (the heading only), E off the axis, commanded through the lags: every branch counts
VARIANT = (SURVEY.replace('model = "remus100"', 'model = "remus100"\ncurrent_axes = "yaw"')
           .replace("velocity_gain = 1.0", "velocity_gain = [1.0, 1.5, 1.2]\nactuator_lead = [0.08, 0.05, 0.6]")
           .replace("control_point = [1.0, 0.0, 0.0]", "control_point = [1.0, 0.05, -0.03]"))


def scenario(text: str = SURVEY, **sim) -> auvtrack.Scenario:
    return from_document(tomllib.loads(text), "fins").with_simulation(**sim)


@pytest.mark.parametrize("text", [SURVEY, VARIANT], ids=["remus100-survey", "yaw-axes-lead"])
def test_compiled_fin_right_hand_side_is_the_python_one_on_random_states(text):
    sc = scenario(text)
    assert fin_kernel.supports(sc) is None and dynamic_kernel.supports(sc) is not None
    loop = sc.closed_loop()
    x0, ip, fp = fin_kernel.pack(sc)
    assert np.array_equal(x0, loop.initial_state(sc.initial_pose))
    rng = np.random.default_rng(7)
    spread = np.array([5, 5, 1, 0.05, 0.05, 0.5, 0.1, 0.05, 0.05, 0.02, 0.02, 0.05, 0.05, 0.05, 100])
    for _ in range(50):
        t = float(rng.uniform(0.0, 500.0))  # past the spline's end too
        x = x0 + rng.normal(0.0, spread)
        x[12:15] = np.clip(x[12:15], -loop.plant.model.limits, loop.plant.model.limits)
        got, ok = fin_kernel.rhs(t, x, ip, fp)
        np.testing.assert_array_equal(got, loop(t, x))  # the same statements, the same libm: bit for bit


def test_the_start_the_kernel_makes_from_varied_values_is_the_scenarios():
    """Bulk packing writes the varied current and pose, then makes the velocity over ground and the actuators
    from them as the scenario does (nu = nu_r + the current in body axes; the controller's first command)."""
    for text in (SURVEY, VARIANT):
        base = scenario(text)
        x0, ip, fp = fin_kernel.pack(base)
        other = text.replace("velocity = [0.0, 0.2, 0.0]", "velocity = [0.13, -0.07, 0.02]")
        other = other.replace("attitude = [0.0, 0.0, -0.13255153229667402]", "attitude = [0.01, -0.02, 0.3]")
        want, _, _ = fin_kernel.pack(scenario(other))
        x, f = x0.copy()[None], fp.copy()[None]
        f[0, 9:12] = (0.13, -0.07, 0.02)
        x[0, 3:6] = (0.01, -0.02, 0.3)
        fin_kernel.finish(x, ip[None], f)
        np.testing.assert_array_equal(x[0], want)


def test_a_whole_survey_run_takes_scipys_steps():
    out = assert_compiled_run_is_simulates(scenario(t_final=100.0), fin_kernel.pack, atol=1e-9)
    assert 0.5 < out["thrust_peak_fraction"] < 0.7  # the rudder's peak fraction of its limit, as Result's


def test_a_survey_sweep_is_compiled_in_bulk_with_simulates_rows_saturated_runs_too():
    """Runs whose allocation clips the fins (gain 3 asks for more than 15 deg) are compiled too: the clipped
    commands, the lags held at their stops (a step that ends past one projected, a fresh solver there), the
    time saturated summed over the samples as ``Result``'s: each row is simulate's, steps and evaluations too."""
    text = SURVEY.replace("t_final = 470.0", "t_final = 60.0") + """
[sweep]
runs = 4
seed = 2
[sweep.vary]
"current.velocity" = { uniform = [[-0.1, 0.1, 0.0], [0.1, 0.3, 0.0]] }
"controller.gain" = [0.2, 3.0]
"""
    spec = parse_sweep(tomllib.loads(text), "fins")
    assert bulk.plan(spec).kernel is fin_kernel
    fast = run_chunk(spec, range(spec.total), engine="auto")
    slow = run_chunk(spec, range(spec.total), engine="scipy")
    assert [r["engine"] for r in fast] == ["compiled"] * 8
    assert all(b["actuators.time_saturated_s"] == 0 for b in slow[:4])  # gain 0.2: within every limit
    assert any(b["actuators.time_saturated_s"] > 0 for b in slow[4:])  # gain 3: clipped at some samples
    for a, b in zip(fast, slow):
        assert a["status"] == b["status"] == "ok"
        assert (a["nfev"], a["steps"]) == (b["nfev"], b["steps"])
        for c in ("xe_end", "ye_end", "ze_end"):
            assert a[c] == pytest.approx(b[c], abs=1e-9), c
        for c in ("position_error_m.final", "position_error_m.max_last_90pct", "actuators.peak_fraction",
                  "actuators.time_saturated_s"):
            assert a[c] == pytest.approx(b[c], rel=1e-9, abs=1e-12), c


@pytest.mark.parametrize("rate, method, tol, gain", [(None, "RK45", 0.1, 1.0), (5.0, "DOP853", 1e-3, 3.0)],
                         ids=["continuous", "sampled"])
def test_actuators_past_their_stops_are_projected_and_restarted_as_integrate_does(monkeypatch, rate, method, tol,
                                                                                  gain):
    """Saturated for many seconds in a strong cross current, at tolerances loose enough that RK45 steps end past
    the fins' stops (55 times in 60 s) or DOP853 ones do (twice): each projected onto its stop and a fresh solver
    started there (two more evaluations), the samples within the stops. The kernel takes the same steps and
    evaluations as simulate, ends where it ends and sums the same time saturated."""
    from auvtrack.simulation import integrate

    text = SURVEY.replace("velocity = [0.0, 0.2, 0.0]", "velocity = [0.2, -0.2, 0.0]").replace("gain = 0.2",
                                                                                               f"gain = {gain}")
    if rate:
        text = text.replace("[controller]\n", f"[controller]\nrate = {rate}\n", 1)
    sc = scenario(text, t_final=60.0, rtol=tol, atol=tol, method=method)
    moved = []
    real = integrate.project
    monkeypatch.setattr(integrate, "project", lambda y, stops: moved.append(real(y, stops)) or moved[-1])
    out = assert_compiled_run_is_simulates(sc, fin_kernel.pack, atol=1e-12)
    assert sum(moved) >= 2  # steps did end past a stop
    use = auvtrack.simulate(sc).summary()["actuators"]
    assert out["time_saturated"] == pytest.approx(use["time_saturated_s"]["any"], rel=1e-12)
    assert out["time_saturated"] > 10
    assert out["thrust_peak_fraction"] == 1.0


def test_a_thruster_vehicle_on_waypoints_is_compiled_too():
    """The dynamic kernels read a waypoint spline (the statement Waypoints.jet calls): packed after the law's
    numbers, in runs of different lengths padded side by side."""
    text = builtin_text("exercise3-dynamic")
    start = text.index("[reference]")
    end = text.index("\n[", start + 1) + 1
    waypoints = """[reference]
path = "waypoints"
points = [[0.0, -2.0, -3.0], [4.0, -2.0, -3.0], [4.0, 2.0, -3.0]]
speed = 0.2
turn_radius = 2.0
attitude = "tangent"

"""
    sc = scenario(text[:start] + waypoints + text[end:], t_final=20.0)
    assert dynamic_kernel.supports(sc) is None
    assert_compiled_run_is_simulates(sc, dynamic_kernel.pack, atol=1e-9)


@pytest.mark.parametrize("name, rate, t_final", [("exercise3-dynamic", 20.0, 12.0), ("exercise3-dynamic", 7.0, 12.0),
                                                 ("remus100-survey", 20.0, 20.0)])
def test_a_sampled_controller_is_compiled_interval_by_interval_as_solve_sampled(name, rate, t_final):
    """controller.rate: the commands held from each sample, a fresh solver each interval (SciPy's initial step
    over it), the next interval from the dense output at the last one's end, the values at a sample instant
    those held from it: the kernel takes solve_sampled's steps and gives its rows."""
    text = builtin_text(name).replace("[controller]\n", f"[controller]\nrate = {rate}\n", 1)
    sc = scenario(text, t_final=t_final)
    module = fin_kernel if name.startswith("remus") else dynamic_kernel
    assert sc.closed_loop().driver == "sampled" and module.supports(sc) is None
    out = assert_compiled_run_is_simulates(sc, module.pack, atol=1e-12)
    alone = auvtrack.simulate(sc).summary()
    table = "actuators" if module is fin_kernel else "thrust"
    assert out["thrust_peak_fraction"] == pytest.approx(max(alone[table]["peak_fraction_of_limit"].values()),
                                                        rel=1e-12)


def test_a_law_that_does_not_know_the_current_is_compiled_with_its_own_water():
    """controller.water = "none": the law's feedforward ignores the current the plant is in; the kernels pack the
    law's water apart from the plant's (``ip[LAW_WATER]``), so the run is compiled, and its right-hand side is
    the Python loop's (the law's thrust or fins differ from those of the law that knows the current)."""
    from auvtrack.sweeps._water_numba import LAW_WATER, PLANT_WATER

    for name, module in (("exercise3-dynamic", dynamic_kernel), ("remus100-survey", fin_kernel)):
        text = builtin_text(name).replace("[controller]\n", '[controller]\nwater = "none"\n', 1)
        sc = scenario(text)
        assert module.supports(sc) is None
        loop, x0, ip, fp = unlimited(sc) if module is dynamic_kernel else (sc.closed_loop(), *module.pack(sc))
        assert ip[PLANT_WATER] == 0 and ip[LAW_WATER] > 0  # the plant's current in fp[9:12], the law's none
        knows = module.pack(scenario(builtin_text(name)))
        t, x = 3.0, x0 + 0.01
        got, _ = module.rhs(t, x, ip, fp)
        np.testing.assert_allclose(got, loop(t, x), rtol=1e-12, atol=1e-12)
        assert not np.allclose(got, module.rhs(t, x, knows[1], knows[2])[0], rtol=1e-6, atol=1e-9)
