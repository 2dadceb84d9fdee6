"""The example scripts run headless and say what they should."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(script: str, *args: str) -> str:
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.mark.e2e
@pytest.mark.parametrize("n", [1, 2, 3])
def test_exercise_scripts(tmp_path, n):
    from PIL import Image

    text = run(f"exercise{n}.py", str(tmp_path))
    assert f"exercise{n}: ok" in text
    with Image.open(tmp_path / "trajectory.png") as img:  # a real picture, not just a file
        assert img.format == "PNG" and img.size == (800, 750) and np.asarray(img.convert("L")).std() > 10
    if n == 3:
        assert "not realizable" in text and "det Sh = 0.25" in text and "roll (free)" in text


@pytest.mark.e2e
def test_lecture_program_script():
    text = run("lecture_program.py")
    assert "lecture-program  lag of E at t = 200 s: 0.18" in text


@pytest.mark.e2e
def test_batch_script_sweeps_in_worker_processes():
    text = run("batch.py", "40", "2")
    assert "batch: 40 runs, 40 ok" in text
    worst = float(text.split("worst ")[1].split(" m")[0])
    assert worst < 1e-8  # 5 s = 50 time constants of Lambda = 10: down to the integrator tolerance


@pytest.mark.parametrize("path", sorted((EXAMPLES / "scenarios").glob("*.toml")), ids=lambda p: p.stem)
def test_example_scenario_files_check_and_track(path, tmp_path):
    import json

    from clitools import cli

    out = cli("check", str(path))
    assert out.returncode == 0 and "verdict: realizable" in out.stdout, out.stderr
    out = cli("run", str(path), "--out", str(tmp_path / "run"), "--no-video", "--t-final", "40")
    assert out.returncode == 0, out.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["metrics"]["position_error_m"]["final"] < 1e-6


@pytest.mark.e2e
def test_navigation_monte_carlo_script():
    """Three short seeded runs with the controller on the estimate: the averaged NEES and NIS are reported."""
    text = run("navigation_monte_carlo.py", "3", "12", "1")
    assert "navigation Monte Carlo: 3 runs of 12 s, 3 ok" in text
    mean = float(text.split("mean ")[1].split()[0])
    assert 5.0 < mean < 40.0  # 15 for a consistent filter; 3 runs over 2 s leave a wide margin
    for name in ("dvl", "depth", "compass", "usbl"):
        assert f"NIS {name}" in text
