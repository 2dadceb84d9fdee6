"""Issue 18, the sweep surface: what a sweep adopts, refuses, stops on, and shows."""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
import tomllib

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import auvtrack
from auvtrack.cli.main import main
from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.simulation import interrupts
from auvtrack.sweeps import parse_sweep
from auvtrack.sweeps.engine import run_sweep
from auvtrack.sweeps.store import FINGERPRINT_KEY

pytestmark = [pytest.mark.xdist_group("numba-kernel"), pytest.mark.quick_pictures]  # their looks: test_pictures

BASE = (builtin_text("exercise3").replace("t_final = 200.0", "t_final = 2.0")
        .replace("rtol = 1e-10", "rtol = 1e-6").replace("atol = 1e-10", "atol = 1e-6"))
SWEEP = """
[sweep]
runs = 4
seed = 3
[sweep.vary]
"controller.gain" = [2.0, 5.0]
"current.velocity" = { uniform = [[-0.2, -0.2, 0.0], [0.2, 0.2, 0.0]] }
"""
# exercise1 with the attitude held at 89.99 deg: gains 1 and 3 reach gimbal lock, gain 0.05 does not in 20 s.
LOCK = (builtin_text("exercise1").replace('attitude = "look-at"\nlook_at = [0.0, 0.0, 0.0]',
                                          'attitude = "fixed"\nfixed = [0.0, 1.5707, 0.0]')
        .replace("t_final = 200.0", "t_final = 20.0")
        + '\n[sweep]\nruns = 2\nseed = 1\n[sweep.vary]\n"controller.gain" = [0.05, 1.0, 3.0]\n'
          '"initial.position" = { normal = [[0.0, 0.0, 0.0], [0.3, 0.3, 0.3]] }\n')


def write(tmp_path, text=BASE + SWEEP, name="ex3.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def made(tmp_path):
    """A sweep folder of BASE + SWEEP in two chunks (made in this process: no tables, no figure); its file."""
    run_sweep(parse_sweep(tomllib.loads(BASE + SWEEP), "ex3"), out=tmp_path / "s", chunk_size=4)
    return write(tmp_path)


def sweep_cli(capsys, *args):
    code = main(["sweep", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(err: str, *words: str) -> None:
    assert err.count("\n") == 1 and err.startswith("error: ") and "Traceback" not in err, err
    for w in words:
        assert w in err, err


# ------------------------------------------------------------------------------------------------ 1. adoption
def test_resuming_refuses_a_chunk_with_run_ids_outside_the_sweep(tmp_path, capsys):
    path = write(tmp_path)
    assert sweep_cli(capsys, path, "--out", tmp_path / "s", "--chunk-size", "4")[0] == 0
    chunk = sorted((tmp_path / "s" / "chunks").glob("part-*.parquet"))[1]
    table = pq.read_table(chunk)
    runs = pa.array([r + 6 for r in table.column("run").to_pylist()], type=pa.int64())  # 10 .. 13 of 8 runs
    pq.write_table(table.set_column(0, "run", runs), chunk)
    code, _, err = sweep_cli(capsys, path, "--out", tmp_path / "s")
    assert code == 2
    one_error_line(err, chunk.name, "outside 0 .. 7")
    assert json.loads((tmp_path / "s" / "summary.json").read_text())["runs_done"] == 8  # nothing rewritten


def test_without_sweep_json_another_sweep_does_not_adopt_the_chunks(tmp_path, capsys):
    assert sweep_cli(capsys, write(tmp_path), "--out", tmp_path / "s")[0] == 0
    (tmp_path / "s" / "sweep.json").unlink()
    other = write(tmp_path, BASE + SWEEP.replace("seed = 3", "seed = 4"), "other.toml")
    code, _, err = sweep_cli(capsys, other, "--out", tmp_path / "s")
    assert code == 2
    one_error_line(err, "part-", "different sweep")
    # the sweep that made them still resumes them (and puts its sweep.json back)
    code, out, _ = sweep_cli(capsys, write(tmp_path), "--out", tmp_path / "s")
    assert code == 0 and "0 made" in out and "8 already done" in out and (tmp_path / "s" / "sweep.json").is_file()


def test_chunks_carry_the_sweeps_fingerprint(tmp_path):
    spec = parse_sweep(tomllib.loads(BASE + SWEEP), "ex3")
    run_sweep(spec, out=tmp_path, chunk_size=8)
    (chunk,) = (tmp_path / "chunks").glob("part-*.parquet")
    held = json.loads((tmp_path / "sweep.json").read_text())["fingerprint"]
    assert pq.read_schema(chunk).metadata[FINGERPRINT_KEY].decode() == held


def test_a_sweep_never_writes_into_a_runs_folder_even_with_force(tmp_path, capsys):
    path = write(tmp_path)
    run = tmp_path / "run"
    assert main(["run", str(path), "--out", str(run), "--no-video"]) == 0
    before = {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()}
    capsys.readouterr()
    for force in ([], ["--force"]):
        code, _, err = sweep_cli(capsys, path, "--out", run, *force)
        assert code == 2
        one_error_line(err, str(run), "a sweep never writes into a run's folder")
    assert {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()} == before


# ------------------------------------------------------------------------------------------ 2. internal errors
def test_a_sweep_of_autopilot_runs_gives_their_own_numbers(tmp_path, capsys):
    """Autopilot scenarios sweep through the general path: a zigzag's ITTC measures are columns of its rows,
    and a larger rudder turns faster (a shorter initial turning time, a larger overshoot)."""
    import pandas as pd

    path = write(tmp_path, builtin_text("remus100-zigzag") + '\n[sweep]\n[sweep.vary]\n"controller.rudder_deg" = '
                 "[10.0, 15.0]\n", "zz.toml")
    code, out, err = sweep_cli(capsys, path, "--out", tmp_path / "s")
    assert code == 0, err
    rows = pd.read_parquet(tmp_path / "s" / "runs.parquet").sort_values("controller.rudder_deg")
    assert list(rows["status"]) == ["ok", "ok"] and set(rows["engine"]) == {"scipy"}
    turn, over = rows["initial_turning_time_s"].to_numpy(), rows["first_overshoot_deg"].to_numpy()
    assert turn[1] < turn[0] and over[1] > over[0]
    assert (tmp_path / "s" / "sweep.png").exists()


def _truncate(chunk):
    chunk.write_bytes(chunk.read_bytes()[:100])


def _folder(chunk):
    chunk.unlink()
    chunk.mkdir()


def _other_schema(chunk):
    pq.write_table(pa.table({"run": [0, 1], "x": [1.0, 2.0]}, metadata=pq.read_schema(chunk).metadata), chunk)


def _text_run(chunk):
    table = pq.read_table(chunk)
    pq.write_table(table.set_column(0, "run", pa.array([str(r) for r in table.column("run").to_pylist()])), chunk)


def _dev_zero(chunk):
    chunk.unlink()
    chunk.symlink_to("/dev/zero")


@pytest.mark.parametrize("damage, what", [(_truncate, "not a readable Parquet file"), (_folder, "is a folder"),
                                          (_other_schema, "lacks the column(s)"), (_text_run, "not whole numbers"),
                                          (_dev_zero, "symbolic link")])
def test_resuming_over_a_damaged_chunk_is_a_one_line_error_naming_it(tmp_path, capsys, damage, what):
    path = made(tmp_path)
    chunk = sorted((tmp_path / "s" / "chunks").glob("part-*.parquet"))[0]
    damage(chunk)
    code, _, err = sweep_cli(capsys, path, "--out", tmp_path / "s")
    assert code == 2
    one_error_line(err, str(chunk), what)


# ------------------------------------------------------------------------------------- 3. bounded, signals heard
def _big_grid(tmp_path, n: int):
    gains = ", ".join(f"{1.0 + i * 1e-3:.4f}" for i in range(n))
    return write(tmp_path, BASE + f'\n[sweep]\n[sweep.vary]\n"controller.gain" = [{gains}]\n', "big.toml")


@pytest.mark.e2e
@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_long_check_says_so_and_a_signal_stops_it(tmp_path, signum, status):
    path = _big_grid(tmp_path, 1500)  # about 20 s of checking: each value loads a scenario
    proc = subprocess.Popen([sys.executable, "-m", "auvtrack", "sweep", str(path), "--out", str(tmp_path / "s")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    note = proc.stderr.readline()
    assert "checking the sweep: 1,500 values" in note
    time.sleep(0.5)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=60)  # a bound against a hang, not a timing assertion
    assert proc.returncode == status and "Traceback" not in err and "interrupted" in err
    assert not (tmp_path / "s").exists()


def test_checking_acts_on_a_signal_between_two_values(tmp_path):
    spec = parse_sweep(tomllib.loads(_big_grid(tmp_path, 30).read_text()), "big", check=False)
    seen = []

    def progress(done, total):
        seen.append(done)
        if done == 3:
            os.kill(os.getpid(), signal.SIGINT)

    with interrupts.deferred_signals(), pytest.raises(KeyboardInterrupt):
        spec.check(progress)
    assert seen == [1, 2, 3]


def test_a_huge_grid_is_checked_at_a_bounded_spread_subset(tmp_path):
    from auvtrack.sweeps.spec import MAX_TRIALS

    spec = parse_sweep(tomllib.loads(_big_grid(tmp_path, 5000).read_text()), "big", check=False)
    trials = spec.trials()
    values = [value for _, _, value in trials]
    assert len(trials) <= MAX_TRIALS + 2 and values[0] == 1.0 and values[-1] == pytest.approx(5.999)


def test_writing_the_tables_acts_on_a_signal_between_files_and_leaves_each_whole(tmp_path):
    from auvtrack.sweeps.outputs import sweep_summary, write_outputs

    spec = parse_sweep(tomllib.loads(BASE + SWEEP), "ex3")
    frame = run_sweep(spec).frame
    summary = sweep_summary(frame, spec, wall_time=1.0, made=8, skipped=0, workers=1, interrupted=False)
    written = []
    with interrupts.deferred_signals(), pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGTERM)  # recorded; acted on at the first safe point
        write_outputs(tmp_path, frame, spec, summary, record=written.append)
    assert written == [] and sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_sweep_that_could_take_hours_is_warned_of_up_front():
    from auvtrack.sweeps.command import budget_warning

    stiff = parse_sweep(tomllib.loads(BASE + '\n[sweep]\nruns = 1000\n[sweep.vary]\n"controller.gain" = '
                                             "{uniform = [1.0, 2.0]}\n"), "stiff", check=False)
    warning = budget_warning(stiff)
    assert warning is not None and "1,000 runs" in warning and "8.33 h" in warning
    assert "simulation.max_wall_time" in warning
    assert budget_warning(parse_sweep(tomllib.loads(BASE + SWEEP), "ex3", check=False)) is None


# ------------------------------------------------------------------------------------------------- 4. messages
@pytest.mark.parametrize("sweep", ['runs = 5\n[sweep.vary]\n"controller.gian" = [1.0, 2.0]',
                                   '[sweep.vary]\n"controller.gian" = {normal = [1.0, 0.1]}'])
def test_a_misspelt_vary_key_is_named_before_sweep_runs(sweep):
    with pytest.raises(ConfigError) as info:
        parse_sweep(tomllib.loads(BASE + "\n[sweep]\n" + sweep + "\n"), "ex3")
    assert info.value.key == 'sweep.vary."controller.gian"' and "did you mean 'controller.gain'" in info.value.message


def test_a_grid_value_the_run_budget_refuses_names_its_sweep_key_and_value():
    text = builtin_text("exercise3-dynamic") + '\n[sweep]\n[sweep.vary]\n"controller.rate" = [10.0, 1e9]\n'
    with pytest.raises(ConfigError) as info:
        parse_sweep(tomllib.loads(text), "dyn")
    assert info.value.key == 'sweep.vary."controller.rate"'
    assert "grid value 1000000000.0" in info.value.message and "max_steps" in info.value.message


# ----------------------------------------------------------------------------- 5. the library refuses alike
@pytest.mark.parametrize("options, key", [({"chunk_size": -5}, "chunk_size"), ({"chunk_size": 0}, "chunk_size"),
                                          ({"chunk_size": 2.5}, "chunk_size"), ({"engine": "cuda"}, "engine"),
                                          ({"workers": 1.5}, "workers"), ({"workers": 0}, "workers"),
                                          ({"runs": 0}, "sweep.runs"), ({"seed": -1, "runs": 2}, "sweep.seed")])
def test_the_python_api_refuses_what_the_command_line_refuses(options, key):
    vary = {"controller.gain": {"uniform": [2.0, 5.0]}} if "runs" in options or "seed" in options \
        else {"controller.gain": [2.0, 5.0]}
    with pytest.raises(ConfigError) as info:
        auvtrack.sweep(from_document(tomllib.loads(BASE), "ex3"), vary, **options)
    assert info.value.key == key, str(info.value)


@pytest.mark.parametrize("change, key, text", [
    (lambda s: dataclasses.replace(s, runs=0), "sweep.runs", ">= 1"),
    (lambda s: dataclasses.replace(s, runs=2.5), "sweep.runs", ">= 1"),
    (lambda s: dataclasses.replace(s, seed=-3), "sweep.seed", ">= 0"),
    (lambda s: dataclasses.replace(s, vary=()), "sweep.vary", "empty"),
    (lambda s: dataclasses.replace(s, vary=s.vary + s.vary[:1]), 'sweep.vary."controller.gain"', "twice"),
    (lambda s: dataclasses.replace(s, vary=s.vary[:1], runs=4), "sweep.runs", "no key in [sweep.vary]"),
    (lambda s: dataclasses.replace(s.vary[0], params=()), 'sweep.vary."controller.gain"', "empty grid"),
    (lambda s: dataclasses.replace(s.vary[0], params=(1.0, float("nan"))), 'sweep.vary."controller.gain"', "finite"),
    (lambda s: dataclasses.replace(s.vary[0], kind="lognormal"), 'sweep.vary."controller.gain"', "kind"),
    (lambda s: dataclasses.replace(s.vary[1], params=((0.2, 0.0, 0.0), (0.1, 0.0, 0.0))),
     'sweep.vary."current.velocity".uniform', "lo = 0.2 > hi = 0.1"),
    (lambda s: dataclasses.replace(s.vary[1], size=2), 'sweep.vary."current.velocity".uniform', "wrong shape"),
    (lambda s: dataclasses.replace(s.vary[1], kind="normal", params=((0.0,) * 3, (-1.0, 0.0, 0.0))),
     'sweep.vary."current.velocity".normal', "sd = -1 < 0"),
])
def test_the_spec_dataclasses_validate_themselves(change, key, text):
    spec = parse_sweep(tomllib.loads(BASE + SWEEP), "ex3", check=False)
    with pytest.raises(ConfigError) as info:
        change(spec)
    assert info.value.key == key and text in info.value.message, str(info.value)


# ------------------------------------------------------------------------------------ 6. what a user sees
def test_the_command_says_why_runs_failed_and_how_the_kernel_was_made_ready(tmp_path, capsys):
    code, out, _ = sweep_cli(capsys, write(tmp_path, LOCK, "lock.toml"), "--out", tmp_path / "s")
    frame = pd.read_parquet(tmp_path / "s" / "runs.parquet")
    failed = int((frame["status"] == "failed").sum())
    assert code == 0 and 0 < failed < len(frame)
    assert f"failed: {failed} at gimbal lock" in out
    assert "compiled kernel: loaded from the disk cache in" in out or "compiled kernel: compiled in" in out
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summary["counts"] == {"failed": failed, "ok": len(frame) - failed}
    assert summary["reasons_not_ok"] == {"failed": {"at gimbal lock": failed}}
    ok = frame[frame["status"] == "ok"]
    q = summary["quantiles_of_ok_runs"]["position_error_m.max_last_90pct"]
    assert q["mean"] == pytest.approx(ok["position_error_m.max_last_90pct"].mean(), rel=1e-12)
    assert q["q100"] == ok["position_error_m.max_last_90pct"].max()
    report = (tmp_path / "s" / "report.html").read_text()
    assert f"{failed} at gimbal lock" in report


def test_the_frame_keeps_no_metrics_of_runs_not_ok_so_means_are_of_ok_runs():
    spec = parse_sweep(tomllib.loads(LOCK), "lock")
    frame = run_sweep(spec).frame
    bad = frame["status"] != "ok"
    assert bad.any() and (~bad).any()
    assert frame.loc[bad, "position_error_m.final"].isna().all()
    assert frame.loc[bad, "t_end"].notna().all() and frame.loc[bad, "message"].str.contains("gimbal lock").all()
    assert frame["position_error_m.final"].mean() == pytest.approx(frame.loc[~bad, "position_error_m.final"].mean())


def test_sweep_png_draws_few_titled_panels_and_explains_the_crosses():
    from auvtrack.sweeps.figure import MAX_METRIC_ROWS, MAX_PARAMETER_COLUMNS, metric_title, sweep_figure
    from auvtrack.sweeps.outputs import metric_columns, parameter_columns

    spec = parse_sweep(tomllib.loads(LOCK), "lock")
    frame = run_sweep(spec).frame
    metrics = metric_columns(frame, spec)
    assert len(metrics) > MAX_METRIC_ROWS  # six angle metrics, two position ones and nfev
    fig = sweep_figure(frame, spec, metrics, parameter_columns(frame, spec))
    axes = fig.get_axes()
    assert len(axes) <= MAX_METRIC_ROWS * (1 + MAX_PARAMETER_COLUMNS)
    titles = " ".join(ax.get_title() for ax in axes)
    assert "position error, at the end" in titles and "_" not in titles.replace("controller.gain", "")
    assert {ax.get_xlabel() for ax in axes} >= {"m", "controller.gain (1/s)"}
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    failed = int((frame["status"] == "failed").sum())
    assert any(label.startswith(f"failed ({failed}") for label in labels) and labels[0].startswith("ok (")
    assert metric_title("theta_error_rad.final") == ("pitch error, at the end (deg)", pytest.approx(np.degrees(1)))
    # an entry's own unit wins over its output's: a depth's settling time is in s, its overshoot in %
    assert metric_title("depth_m.settling_time_s") == ("depth, settling time (s)", 1.0)
    assert metric_title("depth_m.overshoot_pct") == ("depth, overshoot (%)", 1.0)
    assert metric_title("heading_deg.final") == ("heading, at the end (deg)", 1.0)
    assert metric_title("navigation.position_rms_m") == ("navigation, position rms (m)", 1.0)


@pytest.mark.e2e
def test_ctrl_c_while_the_runs_are_made_stops_within_the_chunk_and_keeps_the_finished_ones(tmp_path):
    text = builtin_text("exercise3") + ('\n[sweep]\nruns = 3000\n[sweep.vary]\n"initial.position" = '
                                        "{ normal = [[-0.5, 0.0, 0.0], [0.2, 0.2, 0.1]] }\n")
    path = write(tmp_path, text, "long.toml")  # 3,000 runs of 200 s at rtol 1e-10: about a minute of work
    proc = subprocess.Popen([sys.executable, "-m", "auvtrack", "sweep", str(path), "--out", str(tmp_path / "s"),
                             "--chunk-size", "3000"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=tmp_path)
    while "compiled kernel:" not in (line := proc.stdout.readline()):
        assert line, proc.stderr.read()
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)  # a bound against a hang, not a timing assertion
    assert proc.returncode == 130 and "Traceback" not in err, err
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    # one chunk of all 3,000 runs: before, the signal was acted on only after it (all runs made)
    assert summary["interrupted"] and summary["runs_done"] == 0 and "0 of 3000 runs" in out


def test_a_sweep_folders_picture_and_page_are_made_again_from_its_own_files(tmp_path, capsys):
    from auvtrack.sweeps.remake import is_sweep_folder, remake

    path = write(tmp_path, LOCK, "lock.toml")
    assert sweep_cli(capsys, path, "--out", tmp_path / "s")[0] == 0
    folder = tmp_path / "s"
    tables = (folder / "runs.parquet").read_bytes()
    (folder / "sweep.png").unlink()
    (folder / "report.html").unlink()
    assert is_sweep_folder(folder) and not is_sweep_folder(tmp_path)
    assert remake(folder, "plot") == ["sweep.png"] and not (folder / "report.html").exists()
    assert remake(folder, "report") == ["sweep.png", "report.html"] and "at gimbal lock" in \
        (folder / "report.html").read_text()
    assert (folder / "runs.parquet").read_bytes() == tables
    marker = json.loads((folder / ".auvtrack-run.json").read_text())
    assert marker["kind"] == "sweep" and {"runs.parquet", "summary.json", "sweep.json"} <= set(marker["files"])
    held = json.loads((folder / "sweep.json").read_text())
    held["sweep"]["seed"] = 99  # no longer the sweep of its fingerprint
    (folder / "sweep.json").write_text(json.dumps(held))
    with pytest.raises(ConfigError, match="does not match its fingerprint"):
        remake(folder)


def test_making_the_kernel_ready_acts_on_a_signal_without_waiting_for_the_compiler(monkeypatch):
    import threading

    from auvtrack.sweeps import bulk, runs

    release = threading.Event()

    class Slow:  # stands for a kernel that Numba takes a minute to compile
        @staticmethod
        def warm():
            os.kill(os.getpid(), signal.SIGTERM)
            release.wait(60)

    monkeypatch.setattr(bulk, "kernel_for", lambda scenario: Slow)
    spec = parse_sweep(tomllib.loads(BASE + SWEEP), "ex3", check=False)
    try:
        with interrupts.deferred_signals(), pytest.raises(KeyboardInterrupt):
            runs.warm_up(spec)
        assert not release.is_set()  # stopped while the "compiler" still ran
    finally:
        release.set()


def _sweep_json_folder(folder):
    (folder / "sweep.json").unlink()
    (folder / "sweep.json").mkdir()


def _sweep_json_dev_zero(folder):
    (folder / "sweep.json").unlink()
    (folder / "sweep.json").symlink_to("/dev/zero")


def _chunk_copied(folder):
    chunk = sorted((folder / "chunks").glob("part-*.parquet"))[0]
    (folder / "chunks" / "part-999999999-4.parquet").write_bytes(chunk.read_bytes())


@pytest.mark.parametrize("damage, name, what", [(_sweep_json_folder, "sweep.json", "is a folder"),
                                                (_sweep_json_dev_zero, "sweep.json", "symbolic link"),
                                                (_chunk_copied, "part-999999999-4.parquet", "holds run 0, which")])
def test_resuming_over_a_damaged_sweep_folder_is_a_one_line_error_naming_the_file(tmp_path, capsys, damage, name,
                                                                                  what):
    path = made(tmp_path)
    damage(tmp_path / "s")
    code, _, err = sweep_cli(capsys, path, "--out", tmp_path / "s")
    assert code == 2
    one_error_line(err, name, what)


def test_invalid_runs_are_counted_by_the_key_their_values_broke():
    from auvtrack.sweeps.outputs import failure_reasons

    spec = parse_sweep(tomllib.loads(BASE + '\n[sweep]\nruns = 8\nseed = 3\n[sweep.vary]\n"controller.gain" = '
                                            "{normal = [0.5, 1.0]}\n"), "ex3")
    frame = run_sweep(spec).frame
    invalid = int((frame["status"] == "invalid").sum())
    assert 0 < invalid < 8 and failure_reasons(frame) == [f"invalid: {invalid} controller.gain refused"]


def test_a_sweeps_folder_holds_one_kind_of_thing_for_run_plot_report_and_animate(tmp_path, capsys):
    """run never writes into a sweep's folder, even with --force; plot and report re-make its own pictures."""
    from auvtrack.cli.main import main

    path = write(tmp_path, LOCK, "lock.toml")
    assert sweep_cli(capsys, path, "--out", tmp_path / "s")[0] == 0
    folder = tmp_path / "s"
    before = {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}
    capsys.readouterr()
    for force in ([], ["--force"]):
        code = main(["run", "exercise3", "--t-final", "1", "--no-video", "--out", str(folder), *force])
        err = capsys.readouterr().err
        assert code == 2
        one_error_line(err, "holds a sweep of auvtrack", "never writes into a sweep's folder")
    assert {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()} == before
    (folder / "sweep.png").unlink()
    assert main(["plot", str(folder)]) == 0 and (folder / "sweep.png").is_file()
    assert "wrote" in capsys.readouterr().out
    assert main(["animate", str(folder)]) == 2
    one_error_line(capsys.readouterr().err, "a sweep's folder has no trajectory", "--sweep-run")


def test_a_sweep_over_a_text_key_writes_its_tables_and_figure(tmp_path, capsys):
    """controller.water = ["true", "none"]: its column is text, which no metric or axis may take (np.issubdtype
    of pandas' string dtype raised while drawing sweep.png); the runs differ as they should."""
    text = builtin_text("exercise3-dynamic").replace("t_final = 200.0", "t_final = 5.0")
    text += '\n[sweep]\n[sweep.vary]\n"controller.water" = ["true", "none"]\n'
    path = tmp_path / "water.toml"
    path.write_text(text)
    code, out, err = sweep_cli(capsys, path, "--out", tmp_path / "w")
    assert code == 0, err
    frame = pd.read_parquet(tmp_path / "w" / "runs.parquet")
    assert (tmp_path / "w" / "sweep.png").is_file()
    errors = frame.set_index("controller.water")["position_error_m.final"]
    assert errors["true"] < 1e-6 < 1e-2 < errors["none"]
    # sweep.png: every ok run in each histogram (its log bins span the extremes exactly), the words named
    from auvtrack.sweeps.figure import sweep_figure
    from auvtrack.sweeps.outputs import metric_columns, parameter_columns

    spec = parse_sweep(tomllib.loads(text), "water")
    fig = sweep_figure(frame, spec, metric_columns(frame, spec), parameter_columns(frame, spec))
    histograms = [ax for ax in fig.get_axes() if ax.patches]
    assert histograms and all(sum(p.get_height() for p in ax.patches) == 2 for ax in histograms)
    assert any([t.get_text() for t in ax.get_xticklabels()] == ["true", "none"] for ax in fig.get_axes())


def test_a_compiled_batch_is_sliced_by_what_a_run_costs(monkeypatch):
    """Signals are acted on between slices: a process's first slice of a kernel is one run a thread (what a run
    costs), the next ones, in this chunk and the next, last about SLICE_SECONDS: a whole number of each thread's
    parts for short runs, fewer runs where runs are long (0.01 s each against 0.12 s: 12 runs on two threads, not
    the 128 of two parts a thread)."""
    import types

    from auvtrack.sweeps import runs

    sizes: list[int] = []

    def integrate_batch(x0, ip, fp, threads=None):
        sizes.append(len(x0))
        time.sleep(0.01 * len(x0))  # one thread: each run 0.01 s
        return np.zeros((len(x0), 1))

    module = types.SimpleNamespace(OUTPUTS=("status",), integrate_batch=integrate_batch, row_metrics=lambda v, he: {},
                                   __name__="a long kernel")
    monkeypatch.setattr(runs, "SLICE_SECONDS", 0.12)
    monkeypatch.setattr(runs, "_RUN_COST", {})
    rows = [{"run": k} for k in range(40)]
    n = len(rows)
    runs._kernel_rows(module, None, rows, [None] * n, np.zeros((n, 1)), np.zeros((n, 2), np.int64), np.ones((n, 64)),
                      threads=2)
    assert sizes[0] == 2 and all(10 <= s <= 12 and s % 2 == 0 for s in sizes[1:-1]) and sum(sizes) == n
    assert all(r["status"] == "ok" for r in rows)
    sizes.clear()  # the next chunk of the same kernel in this process: at the cost its last slice measured
    runs._kernel_rows(module, None, rows, [None] * n, np.zeros((n, 1)), np.zeros((n, 2), np.int64), np.ones((n, 64)),
                      threads=2)
    assert all(10 <= s <= 12 and s % 2 == 0 for s in sizes[:-1])
