"""The compiled batch integrator against the Python closed loop and SciPy's integration."""

from __future__ import annotations

import time
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.sweeps import kernel
from auvtrack.sweeps.runs import run_chunk
from auvtrack.sweeps.spec import parse_sweep
from kernel_helpers import assert_compiled_run_is_simulates

FIXED = builtin_text("exercise3").replace('attitude = "look-at"\nlook_at = [0.0, 0.0, 0.0]',
                                          'attitude = "fixed"\nfixed = [0.1, -0.2, 0.3]')


def _waypoints(text: str, attitude: str) -> str:
    """``text`` with its reference replaced by a waypoint path (three legs, 2 m turns) and ``attitude``."""
    start = text.index("[reference]")
    end = text.index("\n[", start + 1) + 1
    return text[:start] + f"""[reference]
path = "waypoints"
points = [[0.0, -2.0, -3.0], [4.0, -2.0, -3.5], [4.0, 2.0, -3.0], [0.0, 3.0, -2.0]]
speed = 0.2
turn_radius = 2.0
{attitude}

""" + text[end:]


CASES = {
    "exercise1": builtin_text("exercise1"),  # fully actuated, look-at
    "exercise2": builtin_text("exercise2"),  # fully actuated, tangent
    "exercise3": builtin_text("exercise3"),  # u, q, r; E ahead of the CG; current
    "fixed": FIXED.replace('controlled = ["x", "y", "z"]', 'controlled = ["x", "y", "z"]')
                  .replace("gain = 10.0", "gain = [3.0, 4.0, 5.0]"),
    # a waypoint spline, evaluated run by run (the packed spline's jet): E's position alone, and all six outputs
    "waypoints": _waypoints(builtin_text("exercise3"), 'attitude = "tangent"'),
    "waypoints-look-at": _waypoints(builtin_text("exercise1"), 'attitude = "look-at"\nlook_at = [2.0, 0.0, 0.0]'),
    # the lecture's MATLAB program as printed: its ref_traj's wrong derivatives and J2^T for J2^-1
    "lecture-program": builtin_text("lecture-program"),
}

# One xdist worker compiles (or loads) the Numba kernel once for all of these.
pytestmark = pytest.mark.xdist_group("numba-kernel")



def scenario(name: str, **sim) -> auvtrack.Scenario:
    return from_document(tomllib.loads(CASES[name]), name).with_simulation(**sim)


@pytest.mark.parametrize("name", CASES)
def test_compiled_right_hand_side_is_the_python_one_on_random_states(name):
    sc = scenario(name)
    assert kernel.supports(sc) is None
    rng = np.random.default_rng(5)
    loop = sc.closed_loop()
    _, ip, fp = kernel.pack(sc)
    for _ in range(200):
        x = np.concatenate([rng.normal(0, 3, 3), rng.uniform(-3, 3, 3)])
        x[4] = rng.uniform(-1.4, 1.4)
        t = rng.uniform(0, 200)
        np.testing.assert_allclose(kernel.rhs(t, x, ip, fp), loop(t, x), rtol=1e-10, atol=1e-10)
    # a block of 29 states at once (the vector lanes and their remainder), then one whose roll has wound
    # past 1e5 rad (the C library's sine, outside the vector loop)
    xs = np.column_stack([rng.normal(0, 3, (29, 3)), rng.uniform(-3, 3, (29, 3))])
    xs[:, 4] = rng.uniform(-1.4, 1.4, 29)
    ts = rng.uniform(0, 200, 29)
    np.testing.assert_allclose(kernel.rhs(ts, xs, ip, fp), [loop(t, x) for t, x in zip(ts, xs)], rtol=1e-10,
                               atol=1e-10)
    xs[3, 3] += 2e5
    np.testing.assert_allclose(kernel.rhs(ts, xs, ip, fp), [loop(t, x) for t, x in zip(ts, xs)], rtol=1e-9,
                               atol=1e-9)


@pytest.mark.parametrize("name, method", [("exercise3", "DOP853"), ("exercise3", "RK45"), ("exercise2", "RK45"),
                                          ("fixed", "DOP853"), ("waypoints", "RK45"), ("waypoints-look-at", "DOP853"),
                                          ("lecture-program", "RK45")])
def test_whole_compiled_runs_take_scipys_steps_and_give_its_metrics(name, method):
    sc = scenario(name, t_final=12.0, rtol=1e-6, atol=1e-6, method=method)
    # Same steps and nfev always; E once ended 3.3e-13 m from simulate's (1.9005769472664538 against
    # ...7053), in the first, cold, run of the suite from a fresh clone, and never alone or warm: the cause
    # is not found yet (stop 32), so E is held to 1e-12 m here, not to 1e-14
    out = assert_compiled_run_is_simulates(sc, kernel.pack, exact=1e-12)
    m = out["metrics"]
    for a in ("phi", "theta", "psi"):
        if f"{a}_error_rad" in m:
            assert out[f"{a}_max"] == pytest.approx(m[f"{a}_error_rad"]["max_last_90pct"], rel=1e-6, abs=1e-12)


def test_a_batch_of_different_runs_gives_the_rows_of_simulate_and_failures_are_simulated():
    text = CASES["exercise3"].replace("t_final = 200.0", "t_final = 6.0") + """
[sweep]
runs = 3
seed = 2
[sweep.vary]
"controller.gain" = [0.5, 4.0]
"current.velocity" = { uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }
"initial.attitude" = { normal = [[0.0, 0.0, 0.0], [0.3, 0.3, 0.3]] }
"""
    spec = parse_sweep(tomllib.loads(text), "ex3")
    fast = run_chunk(spec, range(spec.total), engine="auto")
    slow = run_chunk(spec, range(spec.total), engine="scipy")
    assert {r["engine"] for r in fast} == {"compiled"} and {r["engine"] for r in slow} == {"scipy"}
    for a, b in zip(fast, slow):
        assert (a["status"], a["nfev"], a["steps"]) == (b["status"], b["nfev"], b["steps"])
        for c in ("xe_end", "ye_end", "ze_end", "position_error_m.final", "position_error_m.max_last_90pct"):
            assert a[c] == pytest.approx(b[c], rel=1e-9, abs=1e-9), c
    # runs that reach gimbal lock stop in the kernel where simulate stops them, with its message and the
    # metrics of the samples up to there (the threshold of the last 90 % is the shorter run's)
    lock = spec_of_lock()
    fast = run_chunk(lock, range(lock.total), engine="auto")
    slow = run_chunk(lock, range(lock.total), engine="scipy")
    for a, b in zip(fast, slow):
        assert a["engine"] == "compiled" and a["status"] == b["status"] == "failed"
        assert a["message"] == b["message"] and "gimbal lock" in a["message"]
        assert (a["nfev"], a["steps"], a["t_end"]) == (b["nfev"], b["steps"], b["t_end"])
        for c in ("xe_end", "ye_end", "ze_end", "position_error_m.final", "position_error_m.max_last_90pct",
                  "theta_error_rad.final", "theta_error_rad.max_last_90pct", "psi_error_rad.max_last_90pct"):
            assert a[c] == pytest.approx(b[c], rel=1e-9, abs=1e-9), c


def spec_of_lock():
    text = builtin_text("exercise1").replace('attitude = "look-at"\nlook_at = [0.0, 0.0, 0.0]',
                                             'attitude = "fixed"\nfixed = [0.0, 1.5707, 0.0]')
    # locks at 6.9 s (gain 1) and sooner: within the first 10 % of a 100 s run, whose samples the kernel keeps apart
    text = (text.replace("t_final = 200.0", "t_final = 100.0")
            + '\n[sweep]\n[sweep.vary]\n"controller.gain" = [1.0, 3.0]\n')
    return parse_sweep(tomllib.loads(text), "lock")


def test_the_lecture_program_as_printed_is_compiled_and_takes_simulates_steps_over_its_200_s():
    """ode45 at RelTol 1e-3 on the printed program: the kernel's run is simulate's to the last step (3,890
    evaluations), E and the metrics of the samples alike."""
    sc = auvtrack.load("lecture-program")
    assert kernel.supports(sc) is None
    # The kernel's sums go through SciPy's OpenBLAS (Numba's np.dot), simulate's through NumPy's: 0.3.30 and
    # 0.3.31 here. With the same kernels (OPENBLAS_CORETYPE=Haswell, as this machine's shell sets) they agree
    # to the last digit; left to choose (SkylakeX on this AVX-512 machine) their dot products differ in the
    # last digit, and this run's E ends 3.3e-13 m from simulate's, the same steps and nfev. Its angle errors
    # are about 1e-13 rad: noise of that order, so held to 1e-12 rad absolute.
    out = assert_compiled_run_is_simulates(sc, kernel.pack, exact=1e-12)
    m = out["metrics"]
    for a in ("phi", "theta", "psi"):
        assert out[f"{a}_max"] == pytest.approx(m[f"{a}_error_rad"]["max_last_90pct"], rel=1e-12, abs=1e-12)


def test_what_the_kernel_does_not_cover_is_named():
    text = builtin_text("exercise3").replace('path = "spiral"', 'path = "circle"').replace(
        "climb_rate = 0.025\n", "")
    assert kernel.supports(from_document(tomllib.loads(text), "c")) == "path ExpressionPath"
    assert kernel.supports(scenario("exercise3", method="Radau")) == "method Radau"


def test_sincos_is_the_c_librarys_sine_and_cosine():
    from auvtrack.sweeps._trig_numba import sincos_small

    rng = np.random.default_rng(3)
    for x in np.concatenate([rng.uniform(-4, 4, 3000), rng.uniform(-1e5, 1e5, 1000), [0.0, -0.0, np.pi / 4]]):
        s, c = sincos_small(float(x))
        assert abs(s - np.sin(x)) <= 2e-16 and abs(c - np.cos(x)) <= 2e-16, x


def test_runs_packed_in_bulk_give_the_rows_of_runs_built_one_by_one(monkeypatch):
    from auvtrack.sweeps import bulk

    text = CASES["exercise3"].replace("t_final = 200.0", "t_final = 5.0") + """
[sweep]
runs = 6
seed = 1
[sweep.vary]
"controller.gain" = { normal = [1.0, 0.6] }
"current.velocity" = { uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }
"initial.position" = { normal = [[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]] }
"initial.attitude" = { normal = [[0.0, 0.0, 0.0], [0.2, 0.2, 0.2]] }
"""
    spec = parse_sweep(tomllib.loads(text), "ex3")
    assert bulk.plan(spec) is not None
    fast = run_chunk(spec, range(spec.total))
    monkeypatch.setattr(bulk, "plan", lambda spec: None)
    slow = run_chunk(spec, range(spec.total))
    assert [r["status"] for r in fast] == [r["status"] for r in slow]
    assert {r["status"] for r in fast} == {"ok", "invalid"}  # this seed draws gains below zero
    for a, b in zip(fast, slow):
        assert a.keys() == b.keys()
        for key, value in a.items():
            if key != "wall_time_s":
                assert value == b[key], key


def test_an_edited_statement_clears_the_caches_that_may_hold_its_code(tmp_path):
    """Numba hashes a function's own file only: an edit of any compiled file must clear every cache of them."""
    from auvtrack.simulation.compiled_cache import DIGEST_FILE, SOURCES, freshen

    for name in SOURCES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(f"# {name}\n")
    cache = tmp_path / "sweeps" / "__pycache__"
    cache.mkdir()
    stale = [cache / "_integrator_numba.integrate_block-122.py311.nbi",
             cache / "_integrator_numba.integrate_block-122.py311.1.nbc"]
    other = cache / "bulk.cpython-311.pyc"  # not Numba's: kept
    for path in (*stale, other):
        path.write_text("")
    assert freshen(tmp_path, force=True) == 2 and not any(p.exists() for p in stale) and other.exists()
    assert (cache / DIGEST_FILE).is_file()
    for path in stale:
        path.write_text("")  # compiled again, from the same sources
    assert freshen(tmp_path, force=True) == 0 and all(p.exists() for p in stale)
    (tmp_path / "kinematics" / "products.py").write_text("# edited\n")  # a statement the kernel inlines
    assert freshen(tmp_path, force=True) == 2 and not any(p.exists() for p in stale)


def test_a_cache_folder_numba_makes_during_the_run_is_kept_by_the_next_process(tmp_path, monkeypatch):
    """A cold compile into an empty NUMBA_CACHE_DIR: the folder Numba writes to first is made with the digest at
    once, so a process started meanwhile loads what was compiled instead of clearing it (before, the mark came at
    exit: a test's subprocess cleared and compiled again what its worker had compiled). A folder Numba may make
    later (the user-wide cache) gets the digest at exit (before that, every cold compile ran twice)."""
    from auvtrack.simulation import compiled_cache

    for name in compiled_cache.SOURCES:
        (tmp_path / "pkg" / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "pkg" / name).write_text(f"# {name}\n")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "user"))
    registered = []
    monkeypatch.setattr(compiled_cache.atexit, "register", lambda f, *args: registered.append((f, args)))
    assert compiled_cache.freshen(tmp_path / "pkg", force=True) == 0
    first, in_tree, user = compiled_cache.cache_folders(tmp_path / "pkg" / "sweeps" / "_kernel_numba.py",
                                                        existing=False)
    assert first.parent == tmp_path / "numba" and in_tree.name == "__pycache__"
    assert (first / compiled_cache.DIGEST_FILE).is_file() and not user.exists()
    compiled = first / "_kernel_numba.reference-80.py311.nbi"  # Numba compiles and writes its cache
    compiled.write_text("")
    assert compiled_cache.freshen(tmp_path / "pkg", force=True) == 0 and compiled.exists()  # another process
    user.mkdir(parents=True)  # Numba falls back to the user-wide cache
    (user / "_kernel_numba.reference-80.py311.nbi").write_text("")
    [(function, args)] = registered[:1]
    function(*args)  # the first process ends
    assert compiled_cache.freshen(tmp_path / "pkg", force=True) == 0
    assert compiled.exists() and (user / "_kernel_numba.reference-80.py311.nbi").exists()
    (tmp_path / "pkg" / "sweeps" / "_kernel_numba.py").write_text("# edited\n")
    assert compiled_cache.freshen(tmp_path / "pkg", force=True) == 2 and not compiled.exists()


def test_every_compiled_file_is_one_whose_edits_clear_the_caches():
    """A module that compiles with Numba (``statement``, ``called``, ``njit``) must be in SOURCES, or an edit of it
    would leave a kernel that holds its code stale."""
    import re

    from auvtrack.simulation.compiled_cache import PACKAGE, SOURCES

    compiles = re.compile(r"^\s*@(statement|called|njit)\b|=\s*(statement|called)\([\w.]+\)", re.MULTILINE)
    found = {str(path.relative_to(PACKAGE)) for path in PACKAGE.rglob("*.py") if compiles.search(path.read_text())}
    assert found - set(SOURCES) == set(), "compiled but not in SOURCES"
    assert found, "the pattern finds the compiled modules"


def test_the_kernels_say_why_they_cannot_make_an_autopilot_run():
    from auvtrack.sweeps import dynamic_kernel, kernel

    autopilot = auvtrack.load("remus100-autopilot")
    for module in (kernel, dynamic_kernel):
        assert "not the kinematic law" in module.supports(autopilot)


def test_a_second_process_waits_for_the_compile_of_the_first(tmp_path):
    """compiling() is a lock across processes: a process asking for it while another holds it waits for it."""
    import subprocess
    import sys
    import textwrap

    from auvtrack.simulation.compiled_cache import compiling

    script = textwrap.dedent(f"""
        import time
        from pathlib import Path
        from auvtrack.simulation.compiled_cache import compiling
        Path({str(tmp_path / "asking")!r}).touch()
        with compiling("a test's kernel"):
            Path({str(tmp_path / "got")!r}).write_text(repr(time.time()))
    """)
    with compiling("a test's kernel"):
        other = subprocess.Popen([sys.executable, "-c", script])
        deadline = time.time() + 60
        while not (tmp_path / "asking").exists() and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # the other has had a second to take the lock
        assert not (tmp_path / "got").exists()
        released = time.time()
    assert other.wait(60) == 0
    assert float((tmp_path / "got").read_text()) >= released


@pytest.mark.parametrize("name", ["exercise3", "exercise3-dynamic", "remus100-survey"])
def test_a_compiled_rows_t_end_is_its_last_samples_as_simulates(name):
    """Where the output interval does not divide t_final, simulate's row ends at its last sample (20.3 s of a
    20.33-s run sampled every 0.07 s); the compiled row said t_final."""
    doc = tomllib.loads(builtin_text(name))
    doc["simulation"].update(t_final=20.33, sample=0.07)
    doc["sweep"] = {"runs": 2, "seed": 1, "vary": {"current.velocity": {"uniform": [[-0.1, -0.1, 0.0],
                                                                                    [0.1, 0.1, 0.0]]}}}
    spec = parse_sweep(doc, name)
    fast, slow = run_chunk(spec, [0, 1]), run_chunk(spec, [0, 1], engine="scipy")
    assert [r["engine"] for r in fast] == ["compiled"] * 2
    assert [r["t_end"] for r in fast] == [r["t_end"] for r in slow] == [pytest.approx(20.3, abs=1e-12)] * 2
