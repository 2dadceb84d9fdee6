"""The closed loop as parts: a plant with velocity states and a stage are additions, not edits."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import auvtrack
from auvtrack import Actuation, ClosedLoop, ConstantCurrent, KinematicController
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.kinematics.rotations import j1, j1_entries
from auvtrack.references import LookAt, Reference, Spiral
from auvtrack.signals import Signal, signals_for
from auvtrack.simulation.blocks import Plant, Stage
from auvtrack.simulation.core import solve

SPIRAL = Reference(Spiral(), LookAt())
CURRENT = ConstantCurrent((0.1, 0.05, 0.0))
pose = st.tuples(*[st.floats(-3, 3)] * 3, st.floats(-1, 1), st.floats(-1.2, 1.2), st.floats(-3, 3))


class DriftingPlant:
    """A plant written only in this test: pose plus velocity states for the unactuated DOFs.

    The actuated velocities relative to the water follow the input V_adr at once; the unactuated
    ones are states that decay with time constant ``tau`` from where they start (the vehicle is not
    at rest relative to the water on them, unlike the lecture's assumption).
    """

    def __init__(self, actuation: Actuation, current, tau: float = 3.0):
        self.act, self.unact = actuation.actuated, actuation.unactuated
        self.current, self.tau = current, tau
        self.state_names = ("x", "y", "z", "phi", "theta", "psi") + tuple(f"nu_{j}" for j in self.unact)
        self.input_names = tuple(f"adr_{j}" for j in self.act)
        self.signals = signals_for(self.state_names[:6]) + (
            Signal("drift_speed", "m/s", "body", "norm of the unactuated linear velocities"),)

    def initial_state(self, pose):
        return list(pose) + [0.3] * len(self.unact)

    def measure(self, x):
        nu_r = [0.0] * 6
        for j, v in zip(self.unact, x[6:]):
            nu_r[j] = v
        return x[:6], nu_r

    def rhs(self, t, x, u):
        phi, th, psi = x[3:6]
        R = np.array(j1_entries(math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), math.cos(psi),
                                math.sin(psi)))
        nu = np.array(self.measure(x)[1])
        nu[list(self.act)] = u
        nu[:3] += R.T @ self.current(t)
        J2 = np.array([[1, math.sin(phi) * math.tan(th), math.cos(phi) * math.tan(th)],
                       [0, math.cos(phi), -math.sin(phi)],
                       [0, math.sin(phi) / math.cos(th), math.cos(phi) / math.cos(th)]])
        return list(R @ nu[:3]) + list(J2 @ nu[3:]) + [-v / self.tau for v in x[6:]]

    def outputs(self, t, states, inputs):
        lin = [k for k, j in enumerate(self.unact) if j < 3]
        return {"drift_speed": np.linalg.norm(states[:, 6:][:, lin], axis=1),
                **{n: states[:, i] for i, n in enumerate(self.state_names[:6])}}


class WaterRelative:
    """A stage written only in this test: hands the plant V_adr (eq. 38) instead of V_adt."""

    signals = (Signal("adr_u", "m/s", "body", "commanded surge relative to the water"),)

    def __call__(self, t, x, command):
        return list(command.v_adr)

    def outputs(self, t, states, values):
        return {"adr_u": np.array([v[0] for v in values])}


def _e_rate(loop: ClosedLoop, t: float, x: np.ndarray) -> np.ndarray:
    """d/dt eta_E along the flow, by central differences of E's pose (independent of the law's algebra)."""
    dx = np.asarray(loop(t, x))
    r_e = np.asarray(loop.controller.actuation.control_point)
    h = 1e-6
    head = lambda y: np.concatenate([y[:3] + j1(y[3:6]) @ r_e, y[3:6]])  # noqa: E731
    return (head(x + h * dx) - head(x - h * dx)) / (2 * h)


def test_the_parts_satisfy_their_protocols():
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    assert isinstance(KinematicPlant(a, CURRENT), Plant)
    assert isinstance(DriftingPlant(a, CURRENT), Plant)
    assert isinstance(WaterRelative(), Stage)


@settings(max_examples=30)
@given(pose, st.floats(0, 100), st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3))
def test_the_law_takes_the_unactuated_velocities_from_the_plant_state(x, t, drift):
    """With nonzero unactuated velocities in the state, E still obeys d eta_E/dt = deta_d + Lambda e (eq. 23)."""
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    c = KinematicController(a, 10.0, SPIRAL, CURRENT)
    loop = ClosedLoop(c, DriftingPlant(a, CURRENT), stages=[WaterRelative()])
    state = np.array(list(x) + drift)
    eta, nu_r = loop.plant.measure(state.tolist())
    cmd = c.command(t, eta, nu_r)
    _, deta_d = SPIRAL(t)
    np.testing.assert_allclose(_e_rate(loop, t, state)[:3], np.array(deta_d[:3]) + 10 * cmd.error, atol=1e-6)
    np.testing.assert_allclose(cmd.nu_water[[1, 2, 3]], drift)
    if max(abs(d) for d in drift[:2]) > 0.05:  # v, w move E: the lecture's zero drift would not track this plant
        blind = c.command(t, eta)
        assert np.max(np.abs(blind.v_adt - cmd.v_adt)) > 1e-3


def test_a_plant_and_a_stage_added_from_outside_run_through_the_same_core():
    a = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    c = KinematicController(a, 4.0, SPIRAL, CURRENT)
    loop = ClosedLoop(c, DriftingPlant(a, CURRENT), stages=[WaterRelative()])
    x0 = loop.initial_state((-0.5, -2.0, -3.0, 0.0, 0.0, 0.0))
    assert len(x0) == 9 and loop.state_names[6:] == ("nu_1", "nu_2", "nu_3")
    traj = solve(loop, x0, 6.0, 0.05, rtol=1e-10, atol=1e-10)
    assert traj.status == "ok" and traj.states.shape == (121, 9)
    data = loop.outputs(traj.t, traj.states)
    # The drift states decay as exp(-t / tau) (they are not driven): closed form.
    np.testing.assert_allclose(data["drift_speed"], np.hypot(0.3, 0.3) * np.exp(-traj.t / 3.0), rtol=1e-7)
    # Starting on E's reference minus a known offset, the error decays as exp(-4 t) despite the drift.
    err = np.linalg.norm(np.column_stack([data[f"err_{n}"] for n in "xyz"]), axis=1)
    np.testing.assert_allclose(err, err[0] * np.exp(-4.0 * traj.t), rtol=1e-5, atol=1e-9)
    names = [s.name for s in loop.signals]
    assert names[0] == "t" and "drift_speed" in names and "adr_u" in names and set(names) == set(data)


def test_closed_loop_with_the_default_plant_is_the_scenarios():
    """``ClosedLoop(controller)`` builds the kinematic plant: same right-hand side as the scenario's loop."""
    sc = auvtrack.load("exercise3")
    loop, default = sc.closed_loop(), ClosedLoop(sc.controller())
    x = np.array([0.1, -1.9, -2.8, 0.2, -0.3, 0.4])
    for t in (0.0, 3.3, 150.0):
        assert loop(t, x) == default(t, x)


def test_kinematic_plant_velocity_columns_are_v_adr_and_zero(run_scenario):
    res = run_scenario("exercise3", t_final=5.0)
    sc = auvtrack.load("exercise3")
    c = sc.controller()
    for k in (0, 13, 50):
        cmd = c.command(res.t[k], res.columns(["x", "y", "z", "phi", "theta", "psi"])[k])
        np.testing.assert_array_equal(res.columns(["u", "v", "w", "p", "q", "r"])[k], cmd.nu_water)
        np.testing.assert_array_equal(res.columns(["u_c", "v_c", "w_c"])[k], cmd.current_body)


def test_solve_is_a_plain_core():
    """Arrays in, arrays out: any f(t, x), here dx/dt = -x with a closed form, no scenario."""
    traj = solve(lambda t, x: [-v for v in x], [1.0, 2.0, 0.0, 0.0, 0.0, 0.0], 2.0, 0.5, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(traj.states[:, :2], np.outer(np.exp(-traj.t), [1.0, 2.0]), rtol=1e-9)
    np.testing.assert_allclose(traj.t, [0, 0.5, 1.0, 1.5, 2.0])


def _compositions():
    """Every kind of run the library makes: (name, the scenario)."""
    import dataclasses

    out = [(name, auvtrack.load(name)) for name in auvtrack.builtin_names()]
    cascade = auvtrack.load("exercise3-dynamic")
    out.append(("exercise3-dynamic at 20 Hz", dataclasses.replace(
        cascade, dynamics=dataclasses.replace(cascade.dynamics, rate=20.0))))
    autopilot = auvtrack.load("remus100-autopilot")
    out.append(("remus100-autopilot at 50 Hz", dataclasses.replace(
        autopilot, controller=dataclasses.replace(autopilot.controller, rate=50.0))))
    return out


def test_every_run_is_one_closed_loop_class_and_its_driver_follows_the_hold():
    """Kinematic, dynamic (continuous or held), setpoint (continuous or a stage holding its output): one class."""
    seen = set()
    for name, scenario in _compositions():
        loop = scenario.closed_loop()
        assert type(loop) is ClosedLoop, name
        rate = getattr(getattr(scenario, "dynamics", None), "rate", None)
        own = [s for s in loop.stages if getattr(s, "sampled", False)]
        navigation = getattr(scenario, "navigation", None)
        expected = "held" if own else ("sampled" if rate else "continuous")
        if navigation is not None and navigation.estimated:  # the chain on the estimate, held at the IMU's samples
            expected = "navigated"
        assert loop.driver == expected, name
        assert loop.sampled == (expected != "continuous"), name
        assert len(loop.initial_state(scenario.initial_pose)) == len(loop.state_names), name
        seen.add((loop.controller is None, bool(loop.stages), expected))
    # the law alone, the law and stages, stages alone; continuous, a held chain
    assert {(False, False, "continuous"), (False, True, "continuous"), (False, True, "sampled"),
            (True, True, "continuous"), (True, True, "held")} <= seen


def test_a_stage_with_states_of_its_own_extends_the_loop_state():
    """The setpoint autopilot in continuous time: its seven states follow the plant's, their rates too."""
    scenario = auvtrack.load("remus100-autopilot")
    loop = scenario.closed_loop()
    stage = loop.stages[0]
    x = np.array(loop.initial_state(scenario.initial_pose)) + 0.01
    dx = loop(0.0, x)
    command, rates = stage.continuous(x.tolist())
    assert len(dx) == len(x) == loop.n + len(stage.state_names)
    assert dx[loop.n:] == rates
    assert dx[:loop.n] == loop.plant.rhs(0.0, x[:loop.n].tolist(), command)
