"""Quaternion runs with Fossen's 6-DOF plant and the computed torque (issue 21), against the Euler runs and limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvtrack
from auvtrack.simulation.simulate import simulate


def _head(result):
    return np.column_stack([result.data[k] for k in ("xe", "ye", "ze")])


@pytest.mark.parametrize("name", ["exercise1-dynamic", "exercise2-dynamic", "exercise3-dynamic"])
def test_away_from_the_vertical_the_dynamic_quaternion_runs_agree_with_the_euler_runs(name):
    euler = auvtrack.load(name).with_simulation(t_final=30.0)
    a, b = simulate(euler), simulate(euler.with_simulation(attitude="quaternion"))
    assert a.status == b.status == "ok"
    t = a.data["t"]
    after = t >= 2.0
    assert np.linalg.norm(_head(a) - _head(b), axis=1)[after].max() < 1e-6  # both at rtol 1e-6
    for k in ("phi", "theta", "psi"):
        d = np.remainder(a.data[k] - b.data[k] + math.pi, 2 * math.pi) - math.pi
        assert np.abs(d)[after].max() < 1e-6
    q = np.column_stack([b.data[f"q{i}"] for i in range(4)])
    assert np.abs(np.linalg.norm(q, axis=1) - 1.0).max() < 1e-12
    for k in ("tau_X", "tau_M", "u_cmd"):  # the cascade's columns, the same numbers
        assert np.nanmax(np.abs(a.data[k] - b.data[k])[after]) < 1e-4 * max(1.0, np.nanmax(np.abs(a.data[k])))


def test_the_bluerov2_flies_the_loop_through_the_verticals_within_its_thrust_limits():
    result = simulate(auvtrack.load("bluerov2-loop").with_simulation(t_final=30.0))
    assert result.status == "ok"
    theta = np.degrees(result.data["theta"])
    assert theta.max() > 170.0  # past +90 deg and over the top (continuous pitch)
    pos = np.linalg.norm(np.column_stack([result.data[f"err_{n}"] for n in "xyz"]), axis=1)
    assert pos.max() < 1e-6 and result.data["err_rot"].max() < 1e-6
    thrusts = np.column_stack([result.data[f"thrust_{i}"] for i in range(1, 9)])
    assert np.abs(thrusts).max() < 30.4 and not result.data["saturated"].any()


def test_the_euler_run_of_the_bluerov2_loop_stops_at_gimbal_lock():
    result = simulate(auvtrack.load("bluerov2-loop").with_simulation(attitude="euler", t_final=30.0))
    assert result.status == "failed" and 'attitude = "quaternion"' in result.message
    assert result.data["t"][-1] == pytest.approx(3 * math.pi * 89.9 / 90.0, abs=0.05)
