"""Sweeps: the [sweep] table, run K's values, chunk files and resume, Dask, the command."""

from __future__ import annotations

import copy
import itertools
import json
import subprocess
import sys
import tomllib

import numpy as np
import pandas as pd
import pytest

import auvtrack
from auvtrack.cli.main import main
from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.sweeps import parse_sweep
from auvtrack.sweeps.engine import run_sweep
from auvtrack.sweeps.runs import run_chunk

BASE = (builtin_text("exercise3").replace("t_final = 200.0", "t_final = 4.0")
        .replace("rtol = 1e-10", "rtol = 1e-6").replace("atol = 1e-10", "atol = 1e-6"))

SWEEP = """
[sweep]
runs = 3
seed = 7
[sweep.vary]
"controller.gain" = [2.0, 5.0]
"current.velocity" = { uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }
"initial.position" = { normal = [[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]] }
"""

# One xdist worker compiles (or loads) the Numba kernel once for all of these.
pytestmark = [pytest.mark.xdist_group("numba-kernel"), pytest.mark.quick_pictures]  # their looks: test_pictures



def spec_of(sweep: str = SWEEP, base: str = BASE, check: bool = True):
    return parse_sweep(tomllib.loads(base + sweep), "ex3", check=check)


def sweep_text(vary: str, head: str = "") -> str:
    return f"\n[sweep]\n{head}\n[sweep.vary]\n{vary}\n"


@pytest.mark.parametrize("vary, head, key, text", [
    ('"controller.gian" = [1.0]', "", 'sweep.vary."controller.gian"', "did you mean 'controller.gain'"),
    ('"contoller.gain" = [1.0]', "", 'sweep.vary."contoller.gain"', "did you mean 'controller'"),
    ('"controller.gain" = {uniform = [5.0, 1.0]}', "runs = 2", 'sweep.vary."controller.gain".uniform',
     "impossible range: lo = 5 > hi = 1"),
    ('"controller.gain" = {uniform = [-1.0, 1.0]}', "runs = 2", 'sweep.vary."controller.gain"', "> 0, got -1.0"),
    ('"controller.gain" = {normal = [1.0, -0.5]}', "runs = 2", 'sweep.vary."controller.gain".normal', "sd = -0.5 < 0"),
    ('"controller.gain" = {unifrom = [1.0, 2.0]}', "runs = 2", 'sweep.vary."controller.gain".unifrom',
     "did you mean 'uniform'"),
    ('"current.velocity" = {uniform = [0.0, 0.1]}', "runs = 2", 'sweep.vary."current.velocity"', "wrong shape"),
    ('"current.velocity" = {uniform = [[0.0, 0.0], [0.1, 0.1, 0.0]]}', "runs = 2",
     'sweep.vary."current.velocity".uniform', "wrong shape"),
    ('"initial.position" = [[0.0, 0.0], [1.0, 0.0]]', "", 'sweep.vary."initial.position"', "wrong shape"),
    ('"reference.radius" = [1.0, -2.0]', "", 'sweep.vary."reference.radius"', "grid value -2.0"),
    ('"controller.gain" = {normal = [5.0, 1.0]}', "", "sweep.runs", "missing"),
    ('"controller.gain" = [1.0, 2.0]', "runs = 5", "sweep.runs", "no key in [sweep.vary] has a distribution"),
    ('"controller.gain" = [1.0]', "runs_ = 5", "sweep.runs_", "unknown key"),
    # A misspelt runs beside a distribution: named as such, not as the "runs: missing" it leaves behind.
    ('"controller.gain" = {normal = [5.0, 1.0]}', "rnus = 5", "sweep.rnus", "did you mean 'runs'"),
    ('"controller.gain" = []', "", 'sweep.vary."controller.gain"', "empty grid"),
    ('"current.velocity[7]" = {uniform = [0.0, 1.0]}', "runs = 2", 'sweep.vary."current.velocity[7]"',
     "current.velocity[7]: no entry [7] in the scenario"),
])
def test_bad_sweep_tables_are_one_line_errors_naming_the_key(vary, head, key, text):
    with pytest.raises(ConfigError) as info:
        parse_sweep(tomllib.loads(BASE + sweep_text(vary, head)), "ex3")
    assert info.value.key == key and text in info.value.message, str(info.value)
    assert key not in info.value.message, str(info.value)  # the key once (it was repeated in the message)


def test_run_values_follow_the_grid_product_and_one_seed_sequence_child_per_sample():
    spec = spec_of("""
[sweep]
runs = 4
seed = 11
[sweep.vary]
"controller.gain" = [2.0, 5.0, 10.0]
"current.velocity" = { uniform = [[-0.2, -0.1, 0.0], [0.2, 0.1, 0.0]] }
"reference.radius" = [1.5, 2.5]
"initial.position" = { normal = [[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]] }
""", check=False)
    assert spec.total == 3 * 2 * 4
    before = copy.deepcopy(spec.base)
    children = np.random.SeedSequence(11).spawn(4)
    for k, ((gain, radius), s) in enumerate(itertools.product(itertools.product([2.0, 5.0, 10.0], [1.5, 2.5]),
                                                               range(4))):
        rng = np.random.default_rng(children[s])
        current = rng.uniform([-0.2, -0.1, 0.0], [0.2, 0.1, 0.0])
        start = rng.normal([-0.5, 0.0, 0.0], [0.2, 0.2, 0.1])
        values = spec.values(k)
        assert values["controller.gain"] == gain and values["reference.radius"] == radius
        np.testing.assert_array_equal(values["current.velocity"], current)
        np.testing.assert_array_equal(values["initial.position"], start)
        doc = spec.document(k)
        assert doc["controller"]["gain"] == gain and doc["initial"]["position"] == list(start)
    assert spec.base == before  # each run's document is a copy: the base is never changed
    draws = np.array([spec.values(k)["initial.position"] for k in range(0, spec.total, 4)])
    assert np.ptp(draws, axis=0).max() == 0  # the same sample s at every grid point (common random numbers)
    with pytest.raises(ConfigError, match=r"0 \.\. 23"):
        spec.values(24)


def test_a_sweep_run_agrees_with_the_same_run_written_as_a_file():
    spec = spec_of()
    for row in run_chunk(spec, [1, 4]):
        values = spec.values(row["run"])
        text = BASE.replace("gain = 10.0", f"gain = {values['controller.gain']!r}")
        text = text.replace("velocity = [0.1, 0.05, 0.0]", f"velocity = {list(values['current.velocity'])!r}")
        text = text.replace("position = [-0.5, 0.0, 0.0]", f"position = {list(values['initial.position'])!r}")
        alone = auvtrack.simulate(from_document(tomllib.loads(text), "alone"))
        assert row["status"] == "ok"
        end = np.array([row["xe_end"], row["ye_end"], row["ze_end"]])
        np.testing.assert_allclose(end, [alone["xe"][-1], alone["ye"][-1], alone["ze"][-1]], rtol=0, atol=1e-6)
        assert row["position_error_m.final"] == pytest.approx(alone.metrics()["position_error_m"]["final"], abs=1e-9)


def test_a_run_the_loader_refuses_is_an_invalid_row_not_a_crash():
    spec = spec_of('\n[sweep]\nruns = 6\nseed = 3\n[sweep.vary]\n"controller.gain" = {normal = [0.5, 1.0]}\n')
    rows = run_chunk(spec, range(6))
    gains = [spec.values(k)["controller.gain"] for k in range(6)]
    assert any(g <= 0 for g in gains) and any(g > 0 for g in gains)  # this seed draws both
    for row, g in zip(rows, gains):
        assert row["status"] == ("invalid" if g <= 0 else "ok")
        if g <= 0:
            assert "controller.gain" in row["message"] and "nfev" not in row


def test_chunks_are_written_as_they_finish_and_a_rerun_makes_only_the_missing_runs(tmp_path):
    spec = spec_of()
    first = run_sweep(spec, out=tmp_path, chunk_size=2)
    files = sorted((tmp_path / "chunks").glob("part-*.parquet"))
    assert first.made == 6 and len(files) == 3
    files[1].unlink()
    made = []
    again = run_sweep(spec, out=tmp_path, chunk_size=2,
                      chunk_fn=lambda s, idx: made.extend(idx) or run_chunk(s, idx))
    assert made == [2, 3] and again.skipped == 4 and again.made == 2
    cols = [c for c in first.frame.columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(again.frame[cols], first.frame[cols])


def test_ctrl_c_keeps_the_finished_chunks(tmp_path):
    spec = spec_of()

    def stop_at_third(s, idx):
        if idx[0] == 4:
            raise KeyboardInterrupt
        return run_chunk(s, idx)

    outcome = run_sweep(spec, out=tmp_path, chunk_size=2, chunk_fn=stop_at_third)
    assert outcome.interrupted and outcome.frame["run"].tolist() == [0, 1, 2, 3]
    resumed = run_sweep(spec, out=tmp_path, chunk_size=2)
    assert not resumed.interrupted and resumed.made == 2 and resumed.frame["run"].tolist() == list(range(6))


def test_a_folder_of_another_sweep_or_other_files_is_refused(tmp_path):
    run_sweep(spec_of(), out=tmp_path / "a", chunk_size=3)
    other = spec_of(SWEEP.replace("seed = 7", "seed = 8"))
    with pytest.raises(ConfigError, match="different sweep"):
        run_sweep(other, out=tmp_path / "a")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="not a sweep folder"):
        run_sweep(other, out=tmp_path / "b")
    assert (tmp_path / "b" / "notes.txt").read_text() == "mine"


def test_python_api_returns_one_row_per_run():
    frame = auvtrack.sweep(from_document(tomllib.loads(BASE), "ex3"),
                           {"controller.gain": [2.0, 5.0], "current.velocity": {"uniform": [[0, 0, 0], [0.1, 0.1, 0]]}},
                           runs=2, seed=1)
    assert frame["run"].tolist() == [0, 1, 2, 3] and (frame["status"] == "ok").all()
    assert frame["controller.gain"].tolist() == [2.0, 2.0, 5.0, 5.0]
    assert frame["current.velocity[2]"].tolist() == [0.0] * 4
    # a larger gain tracks better after the same 4 s
    assert frame["position_error_m.final"][2:].max() < frame["position_error_m.final"][:2].min()


def test_dask_local_cluster_with_two_processes_gives_the_in_process_rows():
    from auvtrack.sweeps.executors import DaskExecutor

    spec = spec_of()
    here = run_sweep(spec, chunk_size=2, engine="scipy").frame
    with DaskExecutor.local(2) as executor:
        assert executor.workers == 2
        there = run_sweep(spec, executor=executor, chunk_size=2, engine="scipy")
    assert there.workers == 2
    cols = [c for c in here.columns if c != "wall_time_s"]
    pd.testing.assert_frame_equal(there.frame[cols], here[cols])


def test_sweep_command_writes_its_files_and_run_k_is_remade_in_full(tmp_path, capsys):
    path = tmp_path / "ex3.toml"
    path.write_text(BASE + SWEEP.replace("runs = 3", "runs = 2"))
    assert main(["sweep", str(path), "--out", str(tmp_path / "s")]) == 0
    for name in ("runs.parquet", "runs.csv", "sweep.png", "summary.json", "report.html"):
        assert (tmp_path / "s" / name).stat().st_size > 0
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summary["counts"] == {"ok": 4} and summary["runs_done"] == 4 and summary["complete"]
    assert summary["kernel_ready_s"] > 0 and summary["start_up_s"] >= summary["kernel_ready_s"]
    q = summary["quantiles_of_ok_runs"]["position_error_m.final"]
    frame = pd.read_parquet(tmp_path / "s" / "runs.parquet")
    assert q["q00"] == frame["position_error_m.final"].min() and q["q100"] == frame["position_error_m.final"].max()
    csv = pd.read_csv(tmp_path / "s" / "runs.csv")
    pd.testing.assert_frame_equal(csv, frame, check_dtype=False)
    assert main(["run", str(path), "--sweep-run", "3", "--out", str(tmp_path / "r3"), "--no-video"]) == 0
    final = json.loads((tmp_path / "r3" / "summary.json").read_text())["metrics"]["position_error_m"]["final"]
    assert final == pytest.approx(frame["position_error_m.final"][3], abs=1e-9)
    capsys.readouterr()
    assert main(["run", str(path), "--sweep-run", "4", "--no-video"]) == 2
    assert "0 .. 3" in capsys.readouterr().err
    path.write_text(BASE + SWEEP.replace('"controller.gain"', '"controller.gian"'))
    bad = subprocess.run([sys.executable, "-m", "auvtrack", "sweep", str(path)], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path)
    assert bad.returncode == 2 and bad.stderr.strip().count("\n") == 0 and "Traceback" not in bad.stderr
    assert "controller.gian" in bad.stderr and "did you mean 'controller.gain'" in bad.stderr
    assert not (tmp_path / "out").exists()  # nothing ran, nothing written


def test_the_example_sweep_file_is_valid():
    from pathlib import Path

    from auvtrack.sweeps import load_sweep

    spec = load_sweep(str(Path(__file__).resolve().parent.parent / "examples" / "sweeps" / "exercise3-currents.toml"))
    assert (spec.n_grid, spec.runs, spec.total) == (3, 1000, 3000)
    assert [v.kind for v in spec.vary] == ["grid", "uniform", "normal"]


def test_check_validates_and_describes_the_sweep(tmp_path, capsys):
    path = tmp_path / "ex3.toml"
    path.write_text(BASE + SWEEP)
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert ("sweep: 2 grid point(s) x 3 sample(s) = 6 runs, seed 7; varied: controller.gain (grid of 2), "
            "current.velocity (uniform, 3 components), initial.position (normal, 3 components)") in out
    path.write_text(BASE + SWEEP.replace("[[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]]", "[[0.2, -0.2, 0.0], [0.1, 0.2, 0.0]]"))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "impossible range (component 0): lo = 0.2 > hi = 0.1" in err


def test_the_sweep_folder_is_protected_like_a_run_folder(tmp_path, capsys):
    import fcntl
    import os

    path = tmp_path / "ex3.toml"
    path.write_text(BASE.replace("t_final = 4.0", "t_final = 1.0") + SWEEP.replace("runs = 3", "runs = 1"))
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert main(["sweep", str(path), "--out", str(foreign)]) == 2
    assert "not made by auvtrack sweep" in capsys.readouterr().err
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    assert main(["sweep", str(path), "--out", str(foreign), "--force"]) == 0  # only its own files written there
    assert (foreign / "notes.txt").read_text() == "mine" and (foreign / "runs.parquet").is_file()
    marker = json.loads((foreign / ".auvtrack-run.json").read_text())
    assert marker["kind"] == "sweep" and "runs.parquet" in marker["files"]
    # a folder it made is used again (resumed) without --force; a run's folder is not a sweep's
    assert main(["sweep", str(path), "--out", str(foreign)]) == 0
    run_folder = tmp_path / "run"
    assert main(["run", str(path), "--out", str(run_folder), "--no-video", "--t-final", "1"]) == 0
    capsys.readouterr()
    assert main(["sweep", str(path), "--out", str(run_folder)]) == 2
    assert "a sweep never writes into a run's folder" in capsys.readouterr().err
    # one process at a time: a folder locked by another command is refused
    fd = os.open(foreign, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        assert main(["sweep", str(path), "--out", str(foreign)]) == 2
        assert "another auvtrack command is writing into this folder" in capsys.readouterr().err
    finally:
        os.close(fd)


def test_a_signal_during_a_chunk_stops_the_sweep_within_it_with_the_finished_chunks_kept(tmp_path):
    # Under the command, SIGINT/SIGTERM are deferred to safe points: between two runs, two kernel slices, two chunks.
    import os
    import signal

    from auvtrack.simulation import interrupts

    spec = spec_of()

    def signal_in_second(s, idx):
        if idx[0] == 2:
            os.kill(os.getpid(), signal.SIGINT)  # recorded, not raised: acted on at the chunk's first safe point
        return run_chunk(s, idx)

    with interrupts.deferred_signals():
        outcome = run_sweep(spec, out=tmp_path, chunk_size=2, chunk_fn=signal_in_second)
        interrupts.consume()  # leave no signal pending for the tests after this one
    assert outcome.interrupted and outcome.frame["run"].tolist() == [0, 1]
    assert run_sweep(spec, out=tmp_path, chunk_size=2).made == 4


def test_python_api_with_out_writes_what_the_command_writes(tmp_path):
    import pandas as pd

    out = tmp_path / "api"
    frame = auvtrack.sweep(from_document(tomllib.loads(BASE), "ex3"), {"controller.gain": [2.0, 5.0]}, out=out)
    for name in ("runs.parquet", "runs.csv", "summary.json", "sweep.png", "report.html"):
        assert (out / name).stat().st_size > 0, name
    pd.testing.assert_frame_equal(pd.read_parquet(out / "runs.parquet"), frame)


def test_rows_of_dynamic_runs_carry_their_use_of_the_limits():
    # The R 20 m helix is too tight for the REMUS fins at 1.5 m/s: its rudder sits at the limit.
    frame = auvtrack.sweep("remus100-helix", {"reference.radius": [20.0, 30.0], "simulation.t_final": [30.0]})
    alone = auvtrack.simulate(auvtrack.load("remus100-helix").with_simulation(t_final=30.0)).summary()["actuators"]
    tight, nominal = frame.iloc[0], frame.iloc[1]
    assert tight["actuators.peak_fraction"] == pytest.approx(1.0) and tight["actuators.time_saturated_s"] > 10.0
    assert nominal["actuators.peak_fraction"] == pytest.approx(max(alone["peak_fraction_of_limit"].values()))
    assert nominal["actuators.time_saturated_s"] == alone["time_saturated_s"]["any"] == 0.0
