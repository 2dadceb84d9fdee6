"""A saved run is read back only when it is whole: every column its kind implies, as many rows as its summary says.

Issue 18, class "saved runs accepted when damaged": a dynamic thruster run without its ``saturated`` column,
a one-row trajectory.csv whose summary.json says 51 samples, were drawn as if whole; a summary without
``settings`` leaked NumPy's "All-NaN slice" RuntimeWarning (an internal error under ``-W error``).
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
import warnings

import pytest

from clitools import cli

pytestmark = [pytest.mark.xdist_group("saved-kinds"), pytest.mark.quick_pictures]  # their looks: test_pictures

RUNS = {"thrusters": "exercise3-dynamic", "fins": "remus100-helix", "autopilot": "remus100-autopilot",
        "kinematic": "exercise3"}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    made = {}
    for kind, name in RUNS.items():
        folder = tmp_path_factory.mktemp(kind) / "run"
        done = cli("run", name, "--t-final", "5", "--no-video", "--out", folder)
        assert done.returncode == 0, done.stderr
        made[kind] = folder
    return made


def _copy(runs, kind, tmp_path):
    folder = tmp_path / kind
    shutil.copytree(runs[kind], folder)
    (folder / "transient.csv").unlink(missing_ok=True)
    return folder


def _rows(folder):
    return list(csv.reader((folder / "trajectory.csv").open()))


def _write(folder, rows):
    with (folder / "trajectory.csv").open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)


def _drop(folder, column):
    rows = _rows(folder)
    i = rows[0].index(column)
    _write(folder, [r[:i] + r[i + 1:] for r in rows])


def _refused(folder, *words):
    for command in ("plot", "report"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            done = cli(command, folder)
        err = done.stderr
        assert done.returncode == 2 and err.count("\n") == 1, err
        assert "trajectory.csv" in err and all(w in err for w in words), err


@pytest.mark.parametrize("kind, column", [
    ("thrusters", "saturated"), ("fins", "saturated"), ("fins", "u_g"), ("fins", "w_g"),
    ("autopilot", "u_g"), ("autopilot", "v_g"), ("thrusters", "tau_N"),
])
def test_a_column_the_runs_kind_implies_is_required(runs, tmp_path, kind, column):
    folder = _copy(runs, kind, tmp_path)
    assert column in _rows(folder)[0]
    _drop(folder, column)
    _refused(folder, f"column {column} missing")


@pytest.mark.parametrize("kind", sorted(RUNS))
@pytest.mark.parametrize("keep", [1, 8])
def test_a_table_shorter_than_its_summary_says_is_refused(runs, tmp_path, kind, keep):
    folder = _copy(runs, kind, tmp_path)
    rows = _rows(folder)
    samples = json.loads((folder / "summary.json").read_text())["samples"]
    assert samples == len(rows) - 1 > keep
    _write(folder, rows[:1 + keep])
    _refused(folder, f"{keep} row", f"summary.json says {samples} samples")


def test_a_table_whose_last_row_is_not_the_runs_end_is_refused(runs, tmp_path):
    folder = _copy(runs, "thrusters", tmp_path)
    summary = json.loads((folder / "summary.json").read_text())
    summary["t_end"], summary["samples"] = 9.0, summary["samples"]
    (folder / "summary.json").write_text(json.dumps(summary))
    _refused(folder, "last row at t = 5 s", "ended at 9 s")


def _strict(*args):
    """``python -W error -m auvtrack ARGS``: any warning is an error, as a user running with -W error sees."""
    return subprocess.run([sys.executable, "-W", "error", "-m", "auvtrack", *map(str, args)], capture_output=True,
                          text=True, timeout=300)


@pytest.mark.parametrize("kind", sorted(RUNS))
def test_a_summary_without_settings_is_read_without_warnings(runs, tmp_path, kind, capsys):
    """Before: thrusters and fins ended in 'internal error: RuntimeWarning: All-NaN slice encountered'.

    The command in this process with every warning an error (as ``python -W error`` makes them); one
    kind also in a real ``python -W error`` process."""
    from auvtrack.cli.main import main

    folder = _copy(runs, kind, tmp_path)
    summary = json.loads((folder / "summary.json").read_text())
    del summary["settings"]
    (folder / "summary.json").write_text(json.dumps(summary))
    for command in ("plot", "report"):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            code = main([command, str(folder)])
        err = capsys.readouterr().err
        assert code == 0 and err == "", err
    assert (folder / "velocities.png").is_file() or kind == "autopilot"
    if kind == "fins":
        done = _strict("plot", folder)
        assert done.returncode == 0 and done.stderr == "", done.stderr
