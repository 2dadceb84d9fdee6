"""The auvtrack command: files it writes, exit statuses, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import auvtrack
from auvtrack.results.result import COLUMNS, read_csv
from clitools import cli, cli_process

pytestmark = pytest.mark.quick_pictures  # their looks: test_pictures

REQUIRED = ("t x y z phi theta psi xe ye ze xe_ref ye_ref ze_ref phi_ref theta_ref psi_ref "
            "u v w p q r u_c v_c w_c").split()


def test_list_names_every_builtin_with_a_description():
    out = cli("list")
    assert out.returncode == 0
    lines = out.stdout.strip().splitlines()
    assert [ln.split()[0] for ln in lines] == auvtrack.builtin_names()
    for name, line in zip(auvtrack.builtin_names(), lines):
        assert line.split(None, 1)[1] == auvtrack.load(name).description


@pytest.mark.e2e
def test_run_default_writes_results_in_out_scenario(saved_run):
    """The real command, as a user types it: ``auvtrack run --t-final 30`` in an empty folder (shared run)."""
    out, folder = saved_run
    assert out.returncode == 0, out.stderr
    assert folder.parts[-2:] == ("out", "exercise3")
    for name in ("trajectory.png", "errors.png", "velocities.png"):
        with Image.open(folder / name) as img:
            assert img.format == "PNG" and np.asarray(img.convert("L")).std() > 10, name
    assert (folder / "report.html").read_text().startswith("<!DOCTYPE html>")
    assert (folder / "animation.mp4").read_bytes()[4:8] == b"ftyp"  # an MP4 container
    s = json.loads((folder / "summary.json").read_text())
    assert s["t_end"] == 30.0 and len(read_csv(folder / "trajectory.csv")["t"]) == 301
    assert "exercise3: ok" in out.stdout and "position error of E" in out.stdout


def test_csv_columns_rows_and_exact_round_trip(tmp_path):
    out = cli("run", "exercise1", "--out", str(tmp_path / "r"), "--t-final", "3", "--sample", "0.25", "--no-video")
    assert out.returncode == 0, out.stderr
    header = (tmp_path / "r" / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header[: len(REQUIRED)] == REQUIRED and tuple(header) == COLUMNS
    data = read_csv(tmp_path / "r" / "trajectory.csv")
    np.testing.assert_allclose(data["t"], np.arange(13) * 0.25, rtol=0, atol=1e-15)
    # The same run in-process gives bit-identical numbers: the CSV reads back exactly.
    res = auvtrack.simulate(auvtrack.load("exercise1").with_simulation(t_final=3.0, sample=0.25))
    for c in COLUMNS:
        np.testing.assert_array_equal(data[c], res[c], err_msg=c)


def test_summary_json_contents(tmp_path):
    cli("run", "exercise3", "--out", str(tmp_path), "--t-final", "20", "--rtol", "1e-9", "--atol", "1e-9", "--no-video")
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["scenario"] == "exercise3" and s["status"] == "ok"
    assert s["settings"]["simulation"]["t_final"] == 20.0 and s["settings"]["simulation"]["rtol"] == 1e-9
    assert s["integration"]["nfev"] > 0 and s["integration"]["wall_time_s"] > 0
    m = s["metrics"]["position_error_m"]
    assert m["final"] < 1e-7 and m["max_last_90pct"] >= m["final"]


def test_lecture_program_run(tmp_path):
    out = cli("run", "lecture-program", "--out", str(tmp_path), "--no-video")
    assert out.returncode == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["metrics"]["position_error_m"]["final"] == pytest.approx(0.18, rel=0.02)
    assert s["metrics"]["phi_error_rad"]["final"] == pytest.approx(0.062, abs=0.002)


@pytest.mark.parametrize("args, text", [
    (["run", "exercise9"], "unknown scenario 'exercise9'"),
    (["run", "--rtol", "-1"], "argument --rtol: must be a finite number > 0, got '-1'"),
    # argparse took -1e-6 for an option ("expected one argument"); the value's own check names what is wrong
    (["run", "--rtol", "-1e-6"], "argument --rtol: must be a finite number > 0, got '-1e-6'"),
    (["run", "--atol", "-2.5E+3"], "argument --atol: must be a finite number > 0, got '-2.5E+3'"),
    (["run", "--t-final", "abc"], "argument --t-final: must be a number, got 'abc'"),
    (["run", "--t-final", "nan"], "argument --t-final: must be a finite number > 0, got 'nan'"),
    (["run", "--sample", "500"], "simulation.sample: must not exceed t_final"),
    (["run", "--method", "Euler"], "simulation.method: unknown method 'Euler'"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_is_one_line_exit_2_no_traceback(tmp_path, args, text):
    out = cli(*args, cwd=tmp_path)
    _one_line(out, text)
    assert not (tmp_path / "out").exists()


@pytest.mark.e2e
def test_bad_input_from_a_real_process(tmp_path):
    """The same through the interpreter's exit: status 2 and one line, no traceback."""
    _one_line(cli_process("run", "exercise9", cwd=tmp_path), "unknown scenario 'exercise9'")
    _one_line(cli_process("run", "--rtol", "-1", cwd=tmp_path), "argument --rtol: must be a finite number > 0")
    assert not (tmp_path / "out").exists()


def _one_line(out, text):
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and text in lines[0], out.stderr


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_not_realizable_file_is_refused(tmp_path):
    doc = auvtrack.scenario.reader.builtin_text("exercise3").replace("control_point = [0.5, 0.0, 0.0]",
                                                               "control_point = [0.0, 0.0, 0.0]")
    f = _write(tmp_path / "cg.toml", doc)
    out = cli("run", str(f), "--out", str(tmp_path / "o"))
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.startswith(f"error: {f}: vehicle: not realizable: x, y, z of E cannot be controlled with u, q, r")
    assert "det = 0" in out.stderr


def test_gimbal_lock_keeps_what_was_computed_and_exits_3(tmp_path):
    # A near-vertical descent looking straight ahead asks for theta -> -89.94 deg.
    doc = (auvtrack.scenario.reader.builtin_text("exercise2").replace("radius = 2.0", "radius = 0.01")
           .replace("climb_rate = 0.025", "climb_rate = 1.0").replace("position = [-0.5, 0.0, 0.0]",
                                                                        "position = [-0.5, -0.01, -3.0]"))
    f = _write(tmp_path / "dive.toml", doc)
    # An earlier complete run in the folder is replaced only by a complete new one.
    out = cli("run", str(f), "--out", str(tmp_path / "o"), "--t-final", "10", "--no-video")
    assert out.returncode == 3, out.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "failed" and "gimbal lock" in s["message"] and "deg at t =" in s["message"]
    data = read_csv(tmp_path / "o" / "trajectory.csv")
    assert 0 < data["t"][-1] <= s["t_end"] < 10
    assert np.all(np.abs(data["theta"]) < np.radians(89.9) + 1e-9)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".o.")]


def test_show_prints_a_loadable_scenario(tmp_path):
    out = cli("show", "exercise3")
    assert out.returncode == 0
    f = _write(tmp_path / "copy.toml", out.stdout)
    sc = auvtrack.load(str(f))
    assert sc.actuation.actuated_names == "u, q, r" and sc.current.velocity == (0.1, 0.05, 0.0)


@pytest.mark.parametrize("csv, summary, text", [
    (None, None, "not a saved run (trajectory.csv, summary.json missing)"),
    ("t,x\n", "{}", "not a saved run of auvtrack (columns y, z"),
    ("garbage\n1,2\n3\n", "{}", "not a saved run of auvtrack (columns t, x, y, z ... missing)"),
    ("t,x\n0,1\n", "{", "cannot read the saved run"),
])
def test_remaking_from_something_that_is_not_a_run(tmp_path, csv, summary, text):
    if csv is not None:
        (tmp_path / "trajectory.csv").write_text(csv)
        (tmp_path / "summary.json").write_text(summary)
    for command in ("plot", "report", "animate"):
        out = cli(command, str(tmp_path))
        assert out.returncode == 2 and "Traceback" not in out.stderr
        assert len(out.stderr.strip().splitlines()) == 1 and text in out.stderr, out.stderr


def test_unwritable_output_is_one_line(tmp_path):
    (tmp_path / "file").write_text("")
    out = cli("run", "exercise3", "--t-final", "1", "--no-video", "--out", str(tmp_path / "file" / "x"))
    assert out.returncode == 2 and "Traceback" not in out.stderr and out.stderr.startswith("error: ")


@pytest.mark.e2e
@pytest.mark.parametrize("args", [["--version"], ["list"], ["show", "exercise1"]])
def test_commands_that_compute_nothing_import_nothing_heavy(args):
    """``--version``, ``list`` and ``show`` answer without NumPy, SciPy, SymPy or Matplotlib (the import cost)."""
    import subprocess
    import sys

    code = ("import sys\nfrom auvtrack.cli.main import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            "print('loaded:', sorted(m for m in ('numpy', 'scipy', 'sympy', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "loaded: []"


def test_an_error_in_a_built_in_scenarios_key_names_the_scenario():
    """As a file's errors name the file: ``error: NAME: key: ...`` (before: the key alone)."""
    done = cli("run", "remus100-zigzag", "--t-final", "5", "--no-video")
    assert done.returncode == 2
    assert done.stderr.startswith("error: remus100-zigzag: controller.execute_s: 100 s is not before"), done.stderr
    assert cli("run", "exercise3", "--rtol", "1").stderr.startswith("error: exercise3: simulation.rtol: ")


@pytest.mark.parametrize("command", [["run", "exercise3"], ["sweep", "any.toml"], ["export", "any"]])
def test_an_empty_out_is_refused_not_taken_for_the_default(command, tmp_path):
    done = cli(*command, "--out", "", cwd=tmp_path)
    assert done.returncode == 2 and "argument --out: an empty name" in done.stderr, done.stderr
    assert not (tmp_path / "out").exists()
