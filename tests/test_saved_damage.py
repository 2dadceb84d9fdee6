"""Saved runs damaged after the fact are refused in one line that names the file and the column."""

from __future__ import annotations

import csv
import os
import shutil

import pytest

from clitools import cli

pytestmark = [pytest.mark.xdist_group("saved-dynamic"), pytest.mark.quick_pictures]  # their looks: test_pictures


@pytest.fixture(scope="module")
def dynamic_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dyn") / "run"
    done = cli("run", "exercise3-dynamic", "--t-final", "3", "--no-video", "--out", folder)
    assert done.returncode == 0, done.stderr
    return folder


def _copy(dynamic_run, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(dynamic_run, folder)
    return folder


def _edit(folder, column: str, value: str, row: int = 1) -> None:
    path = folder / "trajectory.csv"
    rows = list(csv.reader(path.open()))
    rows[row][rows[0].index(column)] = value
    with path.open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)


@pytest.mark.parametrize("column, value, words", [
    ("thrust_1", "abc", "column thrust_1 is 'abc', not a number"),
    ("thrust_2", "inf", "column thrust_2 is inf, not a finite number"),
    ("thrust_2", "1e300", "column thrust_2 is 1e+300 N, beyond its limits [-20, 25] N"),
    ("saturated", "2", "column saturated is 2: a flag, 0 or 1"),
])
def test_an_impossible_value_is_refused_naming_its_column(dynamic_run, tmp_path, column, value, words):
    folder = _copy(dynamic_run, tmp_path)
    _edit(folder, column, value)
    for command in ("plot", "report"):
        done = cli(command, folder)
        err = done.stderr
        assert done.returncode == 2 and err.count("\n") == 1 and words in err and "trajectory.csv" in err, err


def test_a_summary_that_is_no_regular_file_says_so_not_json(dynamic_run, tmp_path):
    folder = _copy(dynamic_run, tmp_path)
    (folder / "summary.json").unlink()
    os.symlink("/dev/zero", folder / "summary.json")
    done = cli("plot", folder)
    err = done.stderr
    assert done.returncode == 2 and err.count("\n") == 1 and "not JSON" not in err and "regular" in err, err
