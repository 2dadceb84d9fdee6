"""A lagged actuator never leaves its limits, whatever the integrator's tolerance (issue 18, class 1)."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.kinematics.thrusters import PRESETS
from auvtrack.scenario.reader import builtin_text, from_document


def _lagged_and_pushed() -> str:
    """exercise3-dynamic with 0.05 s thruster lags, started 3 m off the reference: the thrusters saturate."""
    tables = "".join(
        f"[[vehicle.thruster]]\nposition = {list(t.position)}\ndirection = {list(t.direction)}\n"
        f"max_thrust = {t.max_thrust}\nmin_thrust = {t.min_thrust}\ntime_constant = 0.05\n"
        for t in PRESETS["four-thruster"])
    text = builtin_text("exercise3-dynamic").replace("[vehicle.dynamics]", tables + "\n[vehicle.dynamics]")
    doc = tomllib.loads(text)
    doc["initial"]["position"] = [p + d for p, d in zip(doc["initial"]["position"], (3.0, -2.0, 1.0))]
    return doc


@pytest.mark.parametrize("method, rtol", [("RK45", 1e-2), ("RK23", 1e-3)])
def test_lagged_thrusts_stay_within_their_limits_at_loose_tolerances(method, rtol):
    sc = from_document(_lagged_and_pushed(), "pushed").with_simulation(t_final=20.0, method=method, rtol=rtol,
                                                                         atol=1e-3)
    r = auvtrack.simulate(sc)
    assert r.status == "ok"
    thrusts = np.column_stack([r[f"thrust_{i + 1}"] for i in range(4)])
    assert np.all(np.isfinite(thrusts))
    assert thrusts.max() <= 25.0 and thrusts.min() >= -20.0
    assert thrusts.max() == pytest.approx(25.0, abs=1e-6) or thrusts.min() == pytest.approx(-20.0, abs=1e-6)


def test_the_remus_fins_act_within_their_stops_even_from_a_state_past_them():
    """An integrator's overshoot of the fin lag (4.5e-7 rad at loose tolerances) is never applied nor reported."""
    sc = auvtrack.load("remus100-helix")
    plant = sc.plant()
    x = np.array(plant.initial_state(list(sc.initial_pose)), dtype=float)
    limit = math.radians(15.0)
    past = x.copy()
    past[12], past[13], past[14] = limit + 4.5e-7, -limit - 1e-3, 1525.0 + 1.0
    at = x.copy()
    at[12], at[13], at[14] = limit, -limit, 1525.0
    u = [0.0, 0.0, 1000.0]
    np.testing.assert_array_equal(plant.rhs(0.0, past.tolist(), u)[6:12], plant.rhs(0.0, at.tolist(), u)[6:12])
    out = plant.outputs(np.array([0.0]), past[None], np.array([u]))
    assert out["delta_r"][0] == limit and out["delta_s"][0] == -limit and out["n_rpm"][0] == 1525.0
