"""Runs with ``simulation.attitude = "quaternion"`` (issue 21), against independent truth.

* exact exponential decay of the attitude error's rotation angle and of E's position error through
  theta = +-90 deg on the vertical loop (fitted rate against the gain, then the integrator's floor);
* the unit norm of the integrated quaternion (raw states, before any projection);
* agreement of E's trajectory and the attitude with the Euler runs away from the vertical;
* Euler angles derived from q equal the Euler plant's own;
* refusals: a bad value of the key, the Euler run stopping at gimbal lock and naming the remedy.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.scenario.settings import SimulationSettings
from auvtrack.simulation.core import solve
from auvtrack.simulation.simulate import simulate


def _states(scenario):
    """The raw loop states and the outputs of a continuous run (no projection between them)."""
    loop = scenario.closed_loop()
    sim = scenario.simulation
    run = solve(loop, loop.initial_state(scenario.initial_pose), sim.t_final, sim.sample, method=sim.method,
                rtol=sim.rtol, atol=sim.atol, max_step=scenario.default_max_step())
    assert run.status in ("ok", "completed"), run.message
    return run, loop.outputs(run.t, run.states)


@pytest.fixture(scope="module")
def loop_run():
    scenario = auvtrack.load("exercise1-loop")
    scenario = scenario.with_simulation(t_final=30.0)
    return scenario, *_states(scenario)


def _rate(t, e, lo, hi):
    """The decay rate of e over [lo, hi] s: minus the slope of a least-squares line through log(e)."""
    keep = (t >= lo) & (t <= hi)
    return -np.polyfit(t[keep], np.log(e[keep]), 1)[0]


def test_on_the_loop_the_rotation_angle_and_the_position_error_decay_as_exp_minus_lambda_t(loop_run):
    scenario, run, data = loop_run
    t, lam = data["t"], scenario.gain[0]
    theta = np.degrees(data["theta"])
    assert theta.max() > 200.0 and (np.abs(theta - 90.0) < 0.5).any() and (np.abs(theta - 270.0) < 0.5).any()
    rot = data["err_rot"]
    pos = np.sqrt(data["err_x"] ** 2 + data["err_y"] ** 2 + data["err_z"] ** 2)
    # e(t) e^(lambda t) is constant while the error is above the floor, also across theta = 90 deg (t = 9.42 s)
    for e in (rot, pos):
        assert _rate(t, e, 0.0, 20.0) == pytest.approx(lam, rel=1e-4)
        above = t <= 20.0
        scaled = e[above] * np.exp(lam * t[above])
        assert np.abs(scaled / scaled[0] - 1.0).max() < 1e-3
    # the rotation angle is q_e's: compared with the closed form theta_e(0) exp(-lambda t)
    assert np.abs(rot[t <= 20.0] - rot[0] * np.exp(-lam * t[t <= 20.0])).max() < 1e-9
    # then the floor, through theta = -90 deg (t = 28.3 s) as well
    late = t >= 25.0
    assert rot[late].max() < 1e-10 and pos[late].max() < 1e-10


def test_the_quaternion_stays_unit_without_projection(loop_run):
    _, run, data = loop_run
    raw = np.linalg.norm(run.states[:, 3:7], axis=1)
    assert np.abs(raw - 1.0).max() <= 1e-9
    written = np.sqrt(sum(data[f"q{i}"] ** 2 for i in range(4)))
    assert np.abs(written - 1.0).max() <= 1e-12


def test_euler_angles_of_q_are_continuous_through_the_vertical_and_give_the_same_rotation(loop_run):
    from auvtrack.attitude.quaternion import rotation_matrix
    from auvtrack.kinematics.rotations import j1

    _, _, data = loop_run
    angles = np.column_stack([data[n] for n in ("phi", "theta", "psi")])
    q = np.column_stack([data[f"q{i}"] for i in range(4)])
    assert np.abs(j1(angles) - rotation_matrix(q)).max() < 1e-9
    steps = np.abs(np.diff(angles[data["t"] > 5.0], axis=0))
    assert steps.max() < 0.02  # 0.1 s samples of a 0.0167 rad/0.1 s pitch: no branch jump anywhere


@pytest.mark.parametrize("name", ["exercise1", "exercise2", "exercise3"])
def test_away_from_the_vertical_quaternion_and_euler_runs_agree(name):
    euler = auvtrack.load(name).with_simulation(t_final=30.0)
    quat = euler.with_simulation(attitude="quaternion")
    a, b = simulate(euler), simulate(quat)
    assert a.status == b.status == "ok"
    t = a.data["t"]
    after = t >= 5.0
    head = lambda r: np.column_stack([r.data[k] for k in ("xe", "ye", "ze")])  # noqa: E731
    assert np.linalg.norm(head(a) - head(b), axis=1)[after].max() < 1e-8
    for k in ("phi", "theta", "psi"):  # q's continuous Euler angles are the Euler plant's own (exercise3's free roll)
        d = np.remainder(a.data[k] - b.data[k] + math.pi, 2 * math.pi) - math.pi
        assert np.abs(d)[after].max() < 1e-8
    assert "q0" not in a.data and "err_rot" not in a.data
    assert np.abs(np.linalg.norm(np.column_stack([b.data[f"q{i}"] for i in range(4)]), axis=1) - 1).max() < 1e-12
    # The reference's own Euler angles and the errors, as the Euler run writes them (before, in 34 of exercise3's
    # 2001 rows, the other branch of R_d: theta_ref = pi for a look-at reference whose pitch is 0).
    for k in ("phi_ref", "theta_ref", "psi_ref"):
        np.testing.assert_allclose(b.data[k], a.data[k], rtol=0, atol=1e-9)
    for k in ("err_phi", "err_theta", "err_psi"):
        np.testing.assert_allclose(b.data[k][after], a.data[k][after], rtol=0, atol=1e-8)


def test_the_euler_run_of_the_loop_stops_at_gimbal_lock_naming_the_quaternion():
    result = simulate(auvtrack.load("exercise1-loop").with_simulation(attitude="euler"))
    assert result.status == "failed"
    assert result.message.startswith("gimbal lock: theta reached 89.9 deg")
    assert 'attitude = "quaternion"' in result.message and "\n" not in result.message
    assert result.data["t"][-1] == pytest.approx(3 * math.pi * 89.9 / 90.0, abs=0.05)  # theta_d = w t, w = 1/6


def test_a_bad_attitude_is_refused_by_its_key():
    with pytest.raises(ConfigError, match=r'simulation.attitude: expected "euler" or "quaternion", got \'foo\''):
        SimulationSettings(attitude="foo")
    from auvtrack.scenario.reader import from_document

    document = auvtrack.scenario.bundled.builtin_document("exercise1") if hasattr(
        auvtrack.scenario.bundled, "builtin_document") else None
    if document is None:
        import tomllib

        from auvtrack.scenario.bundled import builtin_text

        document = tomllib.loads(builtin_text("exercise1"))
    document["simulation"]["attitude"] = 3
    with pytest.raises(ConfigError, match="simulation.attitude"):
        from_document(document, "bad")


def test_unequal_angle_gains_are_refused_with_quaternions():
    scenario = auvtrack.load("exercise1")
    with pytest.raises(ConfigError, match="controller.gain"):
        auvtrack.scenario.kinematic.Scenario(**{**scenario.__dict__, "gain": (1.0, 1.0, 1.0, 1.0, 2.0, 1.0),
                                                "simulation": SimulationSettings(attitude="quaternion")})


@pytest.mark.parametrize("lateral, when", [([1.0, 0.0, 0.0], 0.0), ([0.0, 0.0, 1.0], 9.4)],
                         ids=["at-the-start", "mid-run"])
def test_a_lateral_axis_along_the_path_is_refused_naming_it(lateral, when):
    """exercise1-loop starts along +x and climbs vertically at t = 9.42 s: a lateral axis along either leaves
    body y no direction (before: NaN at t = 0 and an internal error; a 180 deg flip of the reference and "ok")."""
    import tomllib

    from auvtrack.scenario.bundled import builtin_text
    from auvtrack.scenario.reader import from_document

    text = builtin_text("exercise1-loop").replace("lateral = [0.0, 1.0, 0.0]", f"lateral = {lateral}")
    assert f"lateral = {lateral}" in text
    with pytest.raises(ConfigError, match=r"^reference\.lateral: .* parallel to the path's direction") as info:
        from_document(tomllib.loads(text), "loop")
    assert f"t = {when:.4g} s" in str(info.value)

