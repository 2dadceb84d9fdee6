"""The REMUS 100 plant: its right-hand side against an independent recomputation, its relative velocities."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvtrack.kinematics.rotations import j1, j2
from auvtrack.ocean.currents import ConstantCurrent
from auvtrack.signals import ACTUATOR_NAMES
from auvtrack.vehicles.remus.model import Remus100
from auvtrack.vehicles.remus.plant import Remus100Plant
from test_remus100 import random_state, reference_acceleration


class SwirlingCurrent:
    """A current that changes in time, with its exact rate."""

    def __call__(self, t):
        return (0.3 * math.cos(0.2 * t), 0.3 * math.sin(0.2 * t), 0.05)

    def rate(self, t):
        return (-0.06 * math.sin(0.2 * t), 0.06 * math.cos(0.2 * t), 0.0)

    def describe(self):
        return ["0.3 cos(0.2 t)", "0.3 sin(0.2 t)", 0.05]


def test_rhs_is_the_published_model_with_the_pose_rate_and_the_lags():
    """nu_dot: an independent transcription of the published equations; eta_dot = J nu; lags to the clipped command."""
    rng = np.random.default_rng(5)
    model = Remus100()
    lag = np.array([0.1, 0.1, 1.0])
    lim = np.array([math.radians(15), math.radians(15), 1525.0])
    for _ in range(40):
        eta, nu, actual, current = random_state(rng)
        actual = np.clip(actual, -lim, lim)
        command = np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-2000, 2000)])
        plant = Remus100Plant(model, ConstantCurrent(tuple(current)))
        x = list(eta) + list(nu) + list(actual)
        dx = np.array(plant.rhs(3.0, x, list(command)))
        want = reference_acceleration(list(eta), list(nu), list(actual), list(current))
        np.testing.assert_allclose(dx[6:12], want, rtol=1e-10, atol=1e-10 * np.abs(want).max())
        np.testing.assert_allclose(dx[:3], j1(eta[3:]) @ nu[:3], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(dx[3:6], j2(eta[3:]) @ nu[3:], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(dx[12:], (np.clip(command, -lim, lim) - actual) / lag, rtol=1e-12)


@pytest.mark.parametrize("axes", ["yaw", "full"])
def test_measure_gives_the_velocity_relative_to_the_water_in_the_models_convention(axes):
    rng = np.random.default_rng(8)
    model = Remus100(current_axes=axes)
    for _ in range(10):
        eta, nu, actual, current = random_state(rng)
        current[2] = 0.1
        plant = Remus100Plant(model, ConstantCurrent(tuple(current)))
        x = list(eta) + list(nu) + list(np.clip(actual, -0.2, 0.2))
        got_eta, nu_r = plant.measure(x)
        nu_c1, _ = model.current_velocity(eta, nu, current)
        assert list(got_eta) == list(eta)
        np.testing.assert_allclose(nu_r, nu - np.concatenate([nu_c1, np.zeros(3)]), rtol=1e-14, atol=1e-14)
        if axes == "full":
            np.testing.assert_allclose(nu_c1, j1(eta[3:]).T @ current, rtol=1e-12, atol=1e-14)


def test_a_current_that_changes_in_time_enters_with_its_rate():
    model = Remus100(current_axes="full")
    plant = Remus100Plant(model, SwirlingCurrent())
    eta, nu, actual = [0, 0, 5, 0.1, -0.2, 0.7], [1.4, 0.1, -0.05, 0.01, 0.02, -0.03], [0.05, -0.02, 1000.0]
    for t in (0.0, 4.0, 9.0):
        x = eta + nu + actual
        dx = plant.rhs(t, x, actual)
        np.testing.assert_allclose(dx[6:12], model.acceleration(eta, nu, actual, SwirlingCurrent()(t),
                                                                SwirlingCurrent().rate(t)), rtol=1e-12)
        _, nu_r = plant.measure_at(t, x)
        nu_c1, _ = model.current_velocity(eta, nu, SwirlingCurrent()(t))
        np.testing.assert_allclose(nu_r[:3], np.array(nu[:3]) - nu_c1, rtol=1e-14)
        assert plant.relative(t, x)[6:12] == list(nu_r) and plant.relative(t, x)[12:] == actual


def test_outputs_relative_velocity_current_forces_and_actuators():
    model = Remus100(current_axes="full")
    plant = Remus100Plant(model, ConstantCurrent((0.2, -0.1, 0.0)), initial_velocity=(1.5, 0, 0, 0, 0, 0),
                          initial_actuators=(0.01, -0.02, 1200.0))
    x0 = plant.initial_state([0, 0, 10, 0, 0.1, 0.5])
    assert len(x0) == 15 and x0[6] == 1.5 and x0[12:] == [0.01, -0.02, 1200.0]
    states = np.array([x0, x0[:12] + [0.3, 0.3, 2000.0]])
    inputs = np.array([[0.5, -0.5, 3000.0], [0.0, 0.1, 100.0]])
    data = plant.outputs(np.array([0.0, 1.0]), states, inputs)
    names = {s.name for s in plant.signals}
    assert set(data) == names and set(ACTUATOR_NAMES) <= names
    np.testing.assert_allclose(data["u"] + data["u_c"], data["u_g"])
    np.testing.assert_allclose(data["u_g"], [1.5, 1.5])
    np.testing.assert_allclose(data["delta_r_cmd"], [math.radians(15), 0.0])  # the command, clipped
    np.testing.assert_allclose(data["n_rpm_cmd"], [1525.0, 100.0])
    _, nu_r = plant.measure(x0)
    np.testing.assert_allclose([data[n][0] for n in ("tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N")],
                               model.actuator_forces(x0[6:12], nu_r, x0[12:]), rtol=1e-12)
    units = {s.name: s.unit for s in plant.signals}
    assert units["delta_r"] == "rad" and units["n_rpm"] == "rpm" and units["u"] == "m/s"
