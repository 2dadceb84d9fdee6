"""The example scripts run headless and say what they should."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(script: str, *args: str) -> str:
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.mark.parametrize("n", [1, 2, 3])
def test_exercise_scripts(tmp_path, n):
    text = run(f"exercise{n}.py", str(tmp_path))
    assert f"exercise{n}: ok" in text
    assert (tmp_path / "trajectory.png").exists()
    if n == 3:
        assert "not realizable" in text and "det Sh = 0.25" in text and "roll (free)" in text


def test_lecture_program_script():
    text = run("lecture_program.py")
    assert "lecture-program  lag of E at t = 200 s: 0.18" in text

