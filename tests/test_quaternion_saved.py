"""A quaternion run's files: q0 .. q3 and err_rot in trajectory.csv, unit q, and the saved run read back."""

from __future__ import annotations

import csv

import numpy as np

import auvtrack
from auvtrack.results.saved import read_saved
from auvtrack.simulation.simulate import simulate


def test_a_quaternion_run_writes_q_and_err_rot_and_reads_back(tmp_path):
    result = simulate(auvtrack.load("exercise1-loop").with_simulation(t_final=10.0))
    result.to_csv(tmp_path / "trajectory.csv")
    result.to_json(tmp_path / "summary.json")
    with open(tmp_path / "trajectory.csv", newline="") as fh:
        header = next(csv.reader(fh))
    assert header[-5:] == ["q0", "q1", "q2", "q3", "err_rot"]
    data = np.genfromtxt(tmp_path / "trajectory.csv", delimiter=",", names=True)
    q = np.column_stack([data[f"q{i}"] for i in range(4)])
    assert np.abs(np.linalg.norm(q, axis=1) - 1.0).max() <= 1e-12
    assert np.degrees(data["theta"]).max() > 90.0  # past the vertical at t = 9.42 s
    saved = read_saved(tmp_path)
    back = saved["data"] if isinstance(saved, dict) and "data" in saved else saved
    assert np.array_equal(np.asarray(back["err_rot"]), result.data["err_rot"])
    assert "rotation_error_rad" in result.summary()["metrics"]
    euler = simulate(auvtrack.load("exercise1").with_simulation(t_final=1.0))
    assert "q0" not in euler.data and "rotation_error_rad" not in euler.summary()["metrics"]
