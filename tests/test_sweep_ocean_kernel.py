"""The compiled dynamic kernels in the water of issue 20: MSS's change, Gauss-Markov gusts, depth profiles, waves.

Independent truth: the Python closed loop (``ClosedLoop.__call__``, whose plants and laws evaluate the ocean's
classes) at random states, and whole runs of ``simulate``: the same SciPy steps, E's final position to 1e-9 m.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.bundled import builtin_text
from auvtrack.scenario.reader import from_document
from auvtrack.sweeps import dynamic_kernel, fin_kernel, kernel
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep
from kernel_helpers import assert_compiled_run_is_simulates, unlimited

pytestmark = pytest.mark.xdist_group("numba-kernel")

PROFILE = builtin_text("exercise3-dynamic-profile")
WAVES = """
[waves]
spectrum = "jonswap"
hs = 0.2
tp = 8.0
direction = 40.0
components = 40
seed = 3
"""
GUST = """[current]
kind = "sum"
[[current.parts]]
kind = "constant"
velocity = [0.125, 0.063, 0.0]
[[current.parts]]
kind = "gauss-markov"
mean = [0.0, 0.0, 0.0]
sigma = [0.03, 0.02, 0.005]
time_constant = [8.0, 5.0, 3.0]
seed = 4
"""
CHANGES = """[current]
kind = "changes"
speed = 0.14
direction = 26.6
direction_target = 40.0
direction_rate = 0.2
direction_time = 5.0
speed_target = 0.18
speed_rate = 0.1
speed_time = 8.0
"""
FIN_CHANGES = CHANGES.replace("speed = 0.14", "speed = 0.2").replace("direction = 26.6", "direction = 90.0").replace(
    "direction_target = 40.0", "direction_target = 100.0").replace("speed_target = 0.18", "speed_target = 0.24")
FIN_GUST = GUST.replace("velocity = [0.125, 0.063, 0.0]", "velocity = [0.0, 0.2, 0.0]")
SURVEY = builtin_text("remus100-survey")
EXERCISE3 = builtin_text("exercise3")
KINEMATIC_PROFILE = """[current]
kind = "profile"
depths = [-4.0, -3.0, 0.0, 5.0]
velocities = [[0.1, 0.2, 0.0], [0.05, 0.22, 0.01], [0.0, 0.1, 0.0], [-0.02, 0.05, 0.0]]
"""
SURVEY_CURRENT = "[current]\nvelocity = [0.0, 0.2, 0.0]                # across the lines\n"


def _water(text: str, water: str) -> str:
    if 'water = "true"' in text:
        return text.replace('water = "true"', f'water = "{water}"', 1)
    return text.replace("[controller]\n", f'[controller]\nwater = "{water}"\n', 1)


def _current(text: str, current: str) -> str:
    start = text.index("[current]")
    end = text.index("\n[", start + 1) + 1
    return text[:start] + current + text[end:]


CASES = {
    "thrusters-profile": (PROFILE, dynamic_kernel),
    "thrusters-profile-waves-mean": (_water(PROFILE + WAVES, "mean"), dynamic_kernel),
    "thrusters-gust-none": (_water(_current(PROFILE, GUST), "none"), dynamic_kernel),
    "thrusters-changes": (_current(PROFILE, CHANGES), dynamic_kernel),
    "fins-changes": (_current(SURVEY, FIN_CHANGES), fin_kernel),
    "fins-gust-waves": (_current(SURVEY, FIN_GUST) + WAVES, fin_kernel),
    "fins-constant-none": (_water(SURVEY, "none"), fin_kernel),
    "kinematic-profile": (_current(EXERCISE3, KINEMATIC_PROFILE), kernel),
    "kinematic-changes": (_current(EXERCISE3, CHANGES), kernel),
}


def scenario(text: str, **sim) -> auvtrack.Scenario:
    return from_document(tomllib.loads(text), "ocean").with_simulation(**sim)


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_compiled_right_hand_side_in_moving_water_is_the_python_one(case):
    text, module = CASES[case]
    sc = scenario(text)
    assert module.supports(sc) is None, module.supports(sc)
    loop, x0, ip, fp = unlimited(sc) if module is dynamic_kernel else (sc.closed_loop(), *module.pack(sc))
    assert np.array_equal(x0, loop.initial_state(sc.initial_pose))
    rng = np.random.default_rng(11)
    if module is kernel:  # the kinematic loop: the pose alone, the block's vectorised and exact paths alike
        for _ in range(40):
            t = float(rng.uniform(0.0, 60.0))
            x = x0 + rng.normal(0.0, [2, 2, 2, 0.3, 0.3, 1.0])
            np.testing.assert_allclose(kernel.rhs(t, x, ip, fp), loop(t, x), rtol=1e-12, atol=1e-12)
        return
    n = len(x0)
    spread = np.array([3, 3, 0.5, 0.05, 0.05, 0.5, 0.1, 0.05, 0.05, 0.02, 0.02, 0.05] + [0.05, 0.05, 100][:n - 12])
    for _ in range(40):
        t = float(rng.uniform(0.0, 60.0))
        x = x0 + rng.normal(0.0, spread)
        x[2] = abs(x[2]) + 0.5  # below the surface
        if module is fin_kernel:
            x[12:15] = np.clip(x[12:15], -loop.plant.model.limits, loop.plant.model.limits)
        got, ok = module.rhs(t, x, ip, fp)
        np.testing.assert_array_equal(got, loop(t, x))  # the same statements, the same libm: bit for bit


@pytest.mark.parametrize("case", ["thrusters-profile", "thrusters-profile-waves-mean", "thrusters-changes",
                                  "fins-changes", "fins-gust-waves", "thrusters-gust-none", "kinematic-profile",
                                  "kinematic-changes"])
def test_a_whole_run_in_moving_water_takes_scipys_steps(case):
    """At rtol 1e-9 the kernel takes SciPy's steps and ends where simulate does, to 1e-12 m in E.

    A Gauss-Markov gust is splined on a grid of T/20: its third derivative jumps at every node, so many
    steps end near the error test's threshold, where a last-digit difference in a stage sum flips an accept
    or a reject (E then differs by about the tolerance: 2.4e-8 m on 20 s, when the vehicles' kernels summed
    the stages in their own order); with SciPy's own BLAS sums (:mod:`auvtrack.sweeps._exact_numba`) they
    take the same steps.
    """
    text, module = CASES[case]
    sc = scenario(text, t_final=40.0 if module is fin_kernel else 20.0, rtol=1e-9, atol=1e-9)
    if module is kernel:
        assert module.supports(sc) is None
    assert_compiled_run_is_simulates(sc, module.pack, atol=1e-12)


def test_the_kinematic_kernel_leaves_a_law_that_knows_less_to_simulate():
    """Its block law takes one current for the plant's drift and the law's feedforward."""
    assert "controller.water" in kernel.supports(scenario(_water(_current(EXERCISE3, KINEMATIC_PROFILE), "none")))


def test_above_the_surface_with_waves_the_run_leaves_the_kernel():
    """O above the mean surface in a run with waves: the kernel flags the state (simulate then stops the run
    with its message), as it does a thrust beyond its limits."""
    text, module = CASES["thrusters-profile-waves-mean"]
    sc = scenario(text)
    x0, ip, fp = module.pack(sc)
    x = x0.copy()
    assert module.rhs(1.0, x, ip, fp)[1]
    x[2] = -0.2
    assert not module.rhs(1.0, x, ip, fp)[1]


def test_a_sweep_over_gust_seeds_is_compiled_and_gives_simulates_rows():
    """Each seed its own gust, packed per run: the rows of the compiled path are simulate's."""
    gust = "[current]\nkind = \"gauss-markov\"\nmean = [0.1, 0.0, 0.0]\nsigma = 0.03\ntime_constant = 6.0\nseed = 1\n"
    text = _current(PROFILE, gust) + '\n[sweep]\n[sweep.vary]\n"current.seed" = [1, 2, 1]\n'
    doc = tomllib.loads(text)
    doc["simulation"]["t_final"] = 15.0
    spec = parse_sweep(doc, "gusts")
    fast = run_chunk(spec, range(spec.total), engine="auto")
    slow = run_chunk(spec, range(spec.total), engine="scipy")
    assert [r["engine"] for r in fast] == ["compiled"] * 3 and [r["engine"] for r in slow] == ["scipy"] * 3
    for a, b in zip(fast, slow):
        assert a["status"] == b["status"] == "ok"
        assert (a["nfev"], a["steps"]) == (b["nfev"], b["steps"])
        for c in ("xe_end", "ye_end", "ze_end"):
            assert a[c] == pytest.approx(b[c], abs=1e-9), c
    assert fast[0]["xe_end"] == fast[2]["xe_end"] != fast[1]["xe_end"]  # same seed, same run; another, another
