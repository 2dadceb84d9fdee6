"""Built-in vehicles and the [vehicle.dynamics] reader: published numbers, Lamb's factors, physics of the hull."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from auvtrack import vehicles
from auvtrack.errors import ConfigError
from auvtrack.kinematics.thrusters import analyse, configuration_matrix
from auvtrack.vehicles import bluerov2
from auvtrack.vehicles.config import dynamics_from_table
from auvtrack.vehicles.hull import spheroid_k_factors
from dynamics_helpers import energy_balance, free_frequency


@pytest.mark.parametrize("name", vehicles.names())
def test_every_vehicle_has_a_positive_definite_mass_matrix_and_says_where_o_is(name):
    v = vehicles.get(name)
    m = v.model.mass_matrix
    assert np.allclose(m, m.T) and np.linalg.eigvalsh(m)[0] > 0
    assert v.model.origin != "unspecified"
    assert all(th.max_thrust is not None for th in v.thrusters)


def test_unknown_vehicle_lists_the_names():
    with pytest.raises(ConfigError, match="bluerov2-heavy"):
        vehicles.get("bluerov3")


def test_bluerov2_heavy_numbers():
    v = vehicles.get("bluerov2-heavy")
    m = v.model
    assert m.weight - m.buoyancy == pytest.approx(13.5 * 9.82 - 1000 * 9.82 * 0.0134)  # 0.98 N heavy
    assert m.mass_matrix[2, 2] == pytest.approx(13.5 + 18.68)
    assert analyse(v.thrusters).rank == 6  # fully actuated
    assert bluerov2.T200_MAX_THRUST == pytest.approx(-140.3 + 389.9 - 404.1 + 176.0 + 8.9)
    # T1 by hand: at (0.156, 0.111, 0.085) pushing along (1, -1, 0)/sqrt 2; moment r x d.
    d = np.array([1, -1, 0]) / math.sqrt(2)
    r = np.array([0.156, 0.111, 0.085])
    moment = [r[1] * d[2] - r[2] * d[1], r[2] * d[0] - r[0] * d[2], r[0] * d[1] - r[1] * d[0]]
    np.testing.assert_allclose(configuration_matrix(v.thrusters)[:, 0], [*d, *moment], atol=1e-15)
    # The vertical four push up and, all together, give no moment.
    b = configuration_matrix(v.thrusters)
    np.testing.assert_allclose(b[:, 4:] @ np.ones(4), [0, 0, -4, 0, 0, 0], atol=0.01)


def _lamb_by_quadrature(a: float, b: float):
    """Lamb's alpha0, beta0 as the ellipsoid integrals, and k1, k2, k' from Lamb's general formulas."""
    alpha0 = a * b * b * quad(lambda s: 1 / ((a * a + s) ** 1.5 * (b * b + s)), 0, np.inf)[0]
    beta0 = a * b * b * quad(lambda s: 1 / ((a * a + s) ** 0.5 * (b * b + s) ** 2), 0, np.inf)[0]
    k1, k2 = alpha0 / (2 - alpha0), beta0 / (2 - beta0)
    d2 = b * b - a * a
    k_prime = d2**2 * (alpha0 - beta0) / ((a * a + b * b) * (2 * d2 + (a * a + b * b) * (beta0 - alpha0)))
    return k1, k2, k_prime


@pytest.mark.parametrize("ratio", [1.05, 2.0, 5.0, 1.6 / 0.19])
def test_lamb_k_factors_equal_the_potential_flow_integrals(ratio):
    np.testing.assert_allclose(spheroid_k_factors(ratio, 1.0), _lamb_by_quadrature(ratio, 1.0), rtol=1e-7)


def test_lamb_k_factors_tend_to_the_sphere():
    k1, k2, kp = spheroid_k_factors(1.0001, 1.0)
    np.testing.assert_allclose([k1, k2, kp], [0.5, 0.5, 0.0], atol=1e-3)


def test_the_hull_carries_the_published_remus_numbers():
    m = vehicles.get("four-thruster-auv").model
    a, b = 0.8, 0.095
    mass = 4 / 3 * math.pi * 1026 * a * b * b
    assert m.mass == pytest.approx(mass) and mass == pytest.approx(31.03, abs=0.005)
    assert m.weight == m.buoyancy and tuple(m.r_g) == (0, 0, 0.02)
    k1, k2, kp = spheroid_k_factors(a, b)
    iy = 0.2 * mass * (a * a + b * b)
    np.testing.assert_allclose(np.diag(m.added_mass), [mass * k1, mass * k2, mass * k2, 0.3 * 0.4 * mass * b * b,
                                                       kp * iy, kp * iy])
    mm = m.mass_matrix
    w_roll = math.sqrt(m.weight * 0.02 / mm[3, 3])
    assert m.linear_damping[3, 3] == pytest.approx(2 * 0.3 * w_roll * mm[3, 3])
    assert m.quadratic_damping[0, 0] == pytest.approx(0.5 * 1026 * 0.42 * math.pi * b * b)  # 6.1 N s^2/m^2


def test_the_four_thruster_auv_loses_energy_at_the_rate_of_its_damping():
    model = vehicles.get("four-thruster-auv").model
    energy, dissipated = energy_balance(model, [0, 0, 2, 0.3, -0.2, 0.5, 1.0, 0.2, -0.1, 0.5, 0.2, -0.3], 10.0)
    assert np.all(np.diff(energy) < 1e-12)
    np.testing.assert_allclose(energy[0] - energy, dissipated, atol=1e-8 * energy[0])


def test_the_hull_rolls_and_pitches_at_the_frequency_of_its_linearisation():
    # O at CO, 2 cm above the CG: sway-roll coupling M_24 = -m z_g lowers the effective roll inertia by 4 %
    # (roll 2 % faster than sqrt(W z_g / M_44)); in pitch the surge coupling changes it by 0.08 %.
    bare = vehicles.get("four-thruster-auv").model
    model = vehicles.VehicleModel(bare.mass, bare.inertia, bare.r_g, bare.r_b, rho=bare.rho, gravity=bare.gravity,
                                  added_mass=bare.added_mass)  # no damping
    m, w_bg = model.mass_matrix, model.weight * 0.02
    roll = math.sqrt(w_bg / (m[3, 3] - m[1, 3] ** 2 / m[1, 1]))
    pitch = math.sqrt(w_bg / (m[4, 4] - m[0, 4] ** 2 / m[0, 0]))
    assert free_frequency(model, 3) == pytest.approx(roll, rel=1e-4)
    assert free_frequency(model, 4) == pytest.approx(pitch, rel=1e-4)
    assert roll / math.sqrt(w_bg / m[3, 3]) == pytest.approx(1.0205, abs=5e-4)


def test_lecture_layouts_actuate_what_the_lecture_says():
    assert analyse(vehicles.get("four-thruster-auv").thrusters).actuated_names == ["u", "q", "r"]
    assert analyse(vehicles.get("six-thruster-auv").thrusters).actuated_names == ["u", "w", "p", "q", "r"]


def test_reader_builds_the_same_model_as_the_constructor():
    table = {"mass": 31.0, "inertia": [0.11, 4.0, 4.0], "r_g": [0, 0, 0.02], "volume": 0.03, "rho": 1026.0,
             "added_mass": [[1.0 if i == j else 0.0 for j in range(6)] for i in range(6)],
             "linear_damping": [1, 2, 3, 4, 5, 6], "quadratic_damping": [6, 5, 4, 3, 2, 1], "origin": "CO"}
    model = dynamics_from_table(table)
    ref = vehicles.VehicleModel(31.0, [0.11, 4.0, 4.0], [0, 0, 0.02], volume=0.03, rho=1026.0,
                                added_mass=np.ones(6), linear_damping=[1, 2, 3, 4, 5, 6],
                                quadratic_damping=[6, 5, 4, 3, 2, 1])
    np.testing.assert_allclose(model.mass_matrix, ref.mass_matrix)
    assert model.buoyancy == pytest.approx(1026 * 9.81 * 0.03) and model.origin == "CO"
    eta, nu = [0, 0, 1, 0.1, 0.2, 0.3], [0.5, -0.2, 0.1, 0.3, -0.1, 0.2]
    np.testing.assert_allclose(model.forces(eta, nu), ref.forces(eta, nu))
    assert dynamics_from_table({"model": "bluerov2-heavy"}).name == "bluerov2-heavy"


@pytest.mark.parametrize("table, key, words", [
    ({"mass": -1.0, "inertia": [1, 1, 1]}, "vehicle.dynamics.mass", "must be > 0"),
    ({"mass": 1.0}, "vehicle.dynamics.inertia", "missing"),
    ({"mass": 1.0, "inertia": [1, 1]}, "vehicle.dynamics.inertia", "3 numbers"),
    ({"mass": 1.0, "inertia": [1, 1, 1], "added_mass": [[1] * 6] * 5}, "vehicle.dynamics.added_mass", "6 rows"),
    ({"mass": 1.0, "inertia": [1, 1, 1], "added_mass": [-5, 0, 0, 0, 0, 0]}, "vehicle.dynamics.added_mass", ">= 0"),
    ({"mass": 1.0, "inertia": [1, 1, 1], "buoyancy": 5, "volume": 1}, "vehicle.dynamics.buoyancy", "not both"),
    ({"model": "bluerov2"}, "vehicle.dynamics.model", "did you mean 'bluerov2-heavy'"),
    ({"model": "bluerov2-heavy", "mass": 3}, "vehicle.dynamics.mass", "not used with model"),
    ({"mass": 1.0, "inertia": [1, 1, 1], "masss": 3}, "vehicle.dynamics.masss", "did you mean 'mass'"),
])
def test_reader_errors_name_the_dotted_key(table, key, words):
    with pytest.raises(ConfigError) as err:
        dynamics_from_table(table)
    assert err.value.key == key and words in err.value.message
