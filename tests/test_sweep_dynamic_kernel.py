"""The compiled dynamic closed loop against the Python closed loop and simulate."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.sweeps import dynamic_kernel, kernel
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep
from kernel_helpers import assert_compiled_run_is_simulates, unlimited

# One xdist worker compiles (or loads) the Numba kernels once for all of these.
pytestmark = pytest.mark.xdist_group("numba-kernel")

TEXT = builtin_text("exercise3-dynamic")
# the controller's model differs from the plant's, and E is off-centre: every term of the law counts
SCALED = TEXT.replace("velocity_gain = 2.0", "velocity_gain = [2.0, 3.0, 2.5]\n"
                      "model = { mass = 1.1, added_mass = 0.9, damping = 1.2, buoyancy = 1.01 }") \
    .replace("control_point = [0.5, 0.0, 0.0]", "control_point = [0.5, 0.1, -0.05]")


def scenario(text: str = TEXT, **sim) -> auvtrack.Scenario:
    return from_document(tomllib.loads(text), "dyn").with_simulation(**sim)


@pytest.mark.parametrize("text", [TEXT, SCALED], ids=["exercise3-dynamic", "scaled-model"])
def test_compiled_dynamic_right_hand_side_is_the_python_one_on_random_states(text):
    sc = scenario(text)
    assert dynamic_kernel.supports(sc) is None and kernel.supports(sc) == "dynamics"
    loop, _, ip, fp = unlimited(sc)
    rng = np.random.default_rng(2)
    for _ in range(200):
        x = np.concatenate([rng.normal(0, 3, 3), rng.uniform(-1, 1, 2), rng.uniform(-4, 4, 1),
                            rng.normal(0, 0.5, 6)])
        t = rng.uniform(0, 200)
        got, within = dynamic_kernel.rhs(t, x, ip, fp)
        assert within
        np.testing.assert_array_equal(got, loop(t, x))  # the same statements, the same libm: bit for bit


def test_a_thrust_beyond_its_limit_is_flagged_where_the_allocator_would_leave_the_pseudo_inverse():
    sc = scenario()
    loop = sc.closed_loop()
    x0, ip, fp = dynamic_kernel.pack(sc)
    rng = np.random.default_rng(8)
    seen = set()
    for _ in range(100):
        x = x0 + np.concatenate([rng.normal(0, 0.3, 6), rng.normal(0, 0.2, 6)])
        inside = not loop.stages[1](0.0, x, loop.stages[0](0.0, x)).saturated and all(
            lo <= f <= hi for f, (lo, hi) in zip(
                np.asarray(loop.stages[1].allocator.pseudo_inverse) @ loop.stages[0](0.0, x).tau,
                loop.stages[1]._bounds))
        got, within = dynamic_kernel.rhs(0.0, x, ip, fp)
        assert within == inside
        seen.add(within)
        if within:
            np.testing.assert_array_equal(got, loop(0.0, x))  # the same statements, the same libm: bit for bit
    assert seen == {True, False}


@pytest.mark.parametrize("method", ["RK45", "DOP853"])
def test_whole_compiled_dynamic_runs_take_scipys_steps(method):
    assert_compiled_run_is_simulates(scenario(SCALED, t_final=30.0, method=method), dynamic_kernel.pack, atol=1e-9)


def test_a_dynamic_sweep_gives_the_rows_of_simulate_and_saturating_runs_are_simulated():
    text = TEXT.replace("t_final = 200.0", "t_final = 20.0") + """
[sweep]
runs = 5
seed = 3
[sweep.vary]
"controller.gain" = [1.0, 1.5]
"current.velocity" = { uniform = [[-0.1, -0.1, 0.0], [0.15, 0.1, 0.0]] }
"initial.position" = { normal = [[-0.5, -2.0, -3.0], [0.1, 0.1, 0.1]] }
"""
    spec = parse_sweep(tomllib.loads(text), "dyn")
    fast = run_chunk(spec, range(spec.total), engine="auto")
    slow = run_chunk(spec, range(spec.total), engine="scipy")
    engines = [r["engine"] for r in fast]
    assert set(engines) == {"compiled", "scipy"}  # off the reference, some runs saturate a thruster at first
    for a, b in zip(fast, slow):
        assert a["status"] == b["status"] == "ok"
        assert (a["nfev"], a["steps"]) == (b["nfev"], b["steps"])
        for c in ("xe_end", "ye_end", "ze_end"):
            assert a[c] == pytest.approx(b[c], abs=1e-6), c
        for c in ("position_error_m.final", "position_error_m.max_last_90pct", "thrust.peak_fraction",
                  "thrust.time_saturated_s"):
            assert a[c] == pytest.approx(b[c], rel=1e-6, abs=1e-9), c


def _lagged_text() -> str:
    """exercise3-dynamic with its four thrusters as tables, three of them lagged (0.05, 0.1, 0.2 s), one not."""
    from auvtrack.kinematics.thrusters import PRESETS

    tables = []
    for thruster, lag in zip(PRESETS["four-thruster"], (0.05, 0.0, 0.1, 0.2)):
        tables.append(f"[[vehicle.thruster]]\nposition = {list(thruster.position)}\ndirection = "
                      f"{list(thruster.direction)}\nmax_thrust = {thruster.max_thrust}\nmin_thrust = "
                      f"{thruster.min_thrust}\ntime_constant = {lag}\n")
    return TEXT.replace("[vehicle.dynamics]", "\n".join(tables) + "\n[vehicle.dynamics]")


def test_thruster_lags_are_states_of_the_compiled_loop_as_of_the_python_one():
    sc = scenario(_lagged_text())
    loop = sc.closed_loop()
    assert len(loop.initial_state(list(sc.initial_pose))) == 15  # 12 + the three lagged thrusters
    assert dynamic_kernel.supports(sc) is None
    loop, _, ip, fp = unlimited(sc)
    rng = np.random.default_rng(5)
    for _ in range(100):
        x = np.concatenate([rng.normal(0, 3, 3), rng.uniform(-1, 1, 2), rng.uniform(-4, 4, 1),
                            rng.normal(0, 0.5, 6), rng.uniform(-20, 25, 3)])
        t = rng.uniform(0, 200)
        got, within = dynamic_kernel.rhs(t, x, ip, fp)
        assert within
        np.testing.assert_array_equal(got, loop(t, x))  # the same statements, the same libm: bit for bit


def test_a_whole_run_with_lagged_thrusters_takes_scipys_steps():
    assert_compiled_run_is_simulates(scenario(_lagged_text(), t_final=30.0), dynamic_kernel.pack, atol=1e-9)
