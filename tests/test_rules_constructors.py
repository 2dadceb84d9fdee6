"""Rules in constructors: a file, a constructor call and dataclasses.replace are refused alike, naming the key.

Issue 17 item 5 and issue 18 class 6 (the library accepted what files refuse) and class 5 (messages
that mislead: keys without "did you mean", a bare ``model:``, a key without its controller type).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.scenario.dynamics import Dynamics
from auvtrack.scenario.reader import from_document
from auvtrack.vehicles import VehicleModel
from scenario_docs import document


def refusal(build) -> ConfigError:
    with pytest.raises(ConfigError) as err:
        build()
    assert "\n" not in str(err.value)
    return err.value


@pytest.fixture(scope="module")
def thrusters() -> Dynamics:
    dyn = auvtrack.load("exercise3-dynamic").dynamics
    assert dyn is not None
    return dyn


@pytest.fixture(scope="module")
def fins() -> Dynamics:
    dyn = auvtrack.load("remus100-helix").dynamics
    assert dyn is not None
    return dyn


# ---------------------------------------------------------------- the dynamics spec, replaced
@pytest.mark.parametrize("changes, key, words", [
    ({"rate": -5.0}, "controller.rate", "> 0"),
    ({"rate": math.nan}, "controller.rate", "finite"),
    ({"rate": 0.0}, "controller.rate", "> 0"),
    ({"rate": "10"}, "controller.rate", "expected a number"),
    ({"rate": 1e-9}, "controller.rate", "(K_v)/2 = 1 Hz"),
    ({"initial_velocity": (math.nan,) * 6}, "initial.velocity", "6 finite numbers"),
    ({"initial_velocity": (0.0,) * 5}, "initial.velocity", "6 finite numbers"),
    ({"model": None}, "vehicle.dynamics", "expected a vehicle model"),
    ({"thrusters": ()}, "vehicle.thruster", "no thrusters"),
    ({"thrusters": ("thruster",)}, "vehicle.thruster", "tuple of Thruster"),
    ({"velocity_gain": (2.0, -1.0, 2.0)}, "controller.velocity_gain[1]", "> 0"),
    ({"velocity_gain": True}, "controller.velocity_gain", "expected a number"),
    ({"model_factors": {"mas": 1.1}}, "controller.model.mas", "did you mean 'mass'?"),
    ({"model_factors": {"damping": 0.0}}, "controller.model.damping", "> 0"),
    ({"vehicle": "four-thruster"}, "vehicle.dynamics.model", "unknown vehicle"),
    ({"initial_actuators": (0.0, 0.0, 0.0)}, "initial.actuators", "only for a vehicle steered by fins"),
])
def test_replace_on_a_thruster_vehicle_is_refused_naming_the_file_key(thrusters, changes, key, words):
    err = refusal(lambda: dataclasses.replace(thrusters, **changes))
    assert err.key == key and words in err.message


@pytest.mark.parametrize("changes, key, words", [
    ({"lead": (-0.1, 0.1, 0.1)}, "controller.actuator_lead", "each > 0"),
    ({"lead": (0.1, 0.1, 1e9)}, "controller.actuator_lead", "at most the actuator's own"),
    ({"initial_actuators": (5.0, 0.0, 0.0)}, "initial.actuators[0]", "beyond the limit 0.261799"),
    ({"initial_actuators": (0.0, 0.0, 1e7)}, "initial.actuators[2]", "beyond the limit 1525"),
    ({"initial_actuators": (0.0, math.nan, 0.0)}, "initial.actuators", "3 finite numbers"),
    ({"model_factors": {"mass": 1.1}}, "controller.model", "steered by fins"),
    ({"ideal": True}, "vehicle.thruster", "steered by fins"),
])
def test_replace_on_a_fin_vehicle_is_refused_naming_the_file_key(fins, changes, key, words):
    err = refusal(lambda: dataclasses.replace(fins, **changes))
    assert err.key == key and words in err.message


def test_a_file_and_replace_give_the_same_line(thrusters, fins):
    """One rule, one wording: the file's refusal is the constructor's."""
    file_err = refusal(lambda: from_document(document("remus100-helix", initial={"actuators": [0.0, 0.0, 1e7]})))
    replace_err = refusal(lambda: dataclasses.replace(fins, initial_actuators=(0.0, 0.0, 1e7)))
    assert str(file_err) == str(replace_err)
    file_err = refusal(lambda: from_document(document("exercise3-dynamic", controller={"rate": -5.0})))
    assert str(file_err) == str(refusal(lambda: dataclasses.replace(thrusters, rate=-5.0)))
    file_err = refusal(lambda: from_document(document("exercise3-dynamic", controller={"model": {"damp": 2.0}})))
    assert file_err.key == "controller.model.damp" and "did you mean 'damping'?" in file_err.message


def test_an_ideal_vehicle_must_be_said(thrusters):
    """No thrusters is an ideal vehicle only when asked for (a file: [vehicle] actuated and no thrusters)."""
    ideal = dataclasses.replace(thrusters, thrusters=(), ideal=True)
    assert ideal.ideal and ideal.thrusters == ()
    err = refusal(lambda: dataclasses.replace(thrusters, ideal=True))
    assert err.key == "vehicle.thruster" and "together" in err.message
    doc = document("exercise3-dynamic", vehicle={"actuated": ["u", "q", "r"]})
    s = from_document(doc, "ideal")
    assert s.dynamics is not None and s.dynamics.ideal and s.dynamics.thrusters == ()


def test_a_gain_count_that_fits_no_actuation_is_refused_when_the_scenario_is_built():
    s = auvtrack.load("exercise3-dynamic")  # u, q, r actuated
    err = refusal(lambda: dataclasses.replace(s, dynamics=dataclasses.replace(s.dynamics, velocity_gain=(1.0, 2.0))))
    assert err.key == "controller.velocity_gain" and "one number or 3" in err.message
    err = refusal(lambda: dataclasses.replace(s.dynamics, velocity_gain=(1.0,) * 7))
    assert err.key == "controller.velocity_gain" and "at most 6" in err.message


def test_replace_keeps_a_valid_spec_and_normalises_its_numbers(thrusters):
    copy = dataclasses.replace(thrusters, velocity_gain=[3, 2, 1], rate=20, initial_velocity=np.zeros(6))
    assert copy.velocity_gain == (3.0, 2.0, 1.0) and copy.rate == 20.0 and copy.initial_velocity == (0.0,) * 6
    assert all(type(v) is float for v in copy.velocity_gain + copy.initial_velocity)


# ---------------------------------------------------------------- the controller's rate against the run
def test_a_rate_at_or_below_half_the_cascades_gain_is_refused():
    """exercise3-dynamic: Lambda = 1, K_v = 2 1/s. Held for h, E's error and its rate evolve by
    [[1 - h^2 K L / 2, h - h^2 (L + K) / 2], [-h K L, 1 - h (L + K)]], stable (Jury) while (L + K) h < 2:
    rate > 1.5 Hz. At 1.5 Hz an eigenvalue is -1."""
    h = 1 / 1.5
    k, lam = 2.0, 1.0
    step = np.array([[1 - h * h / 2 * k * lam, h - h * h / 2 * (lam + k)], [-h * k * lam, 1 - h * (lam + k)]])
    assert np.abs(np.linalg.eigvals(step)).max() == pytest.approx(1.0, abs=1e-12)
    for rate in (1.0, 1.5):
        err = refusal(lambda rate=rate: from_document(document("exercise3-dynamic", controller={"rate": rate})))
        assert err.key == "controller.rate" and "(Lambda + K_v)/2 = 1.5 Hz" in err.message
    assert from_document(document("exercise3-dynamic", controller={"rate": 1.51})).sample_rate == 1.51
    # the kinematic gain counts: Lambda = 4 puts the bound at 3 Hz
    err = refusal(lambda: from_document(document("exercise3-dynamic", controller={"rate": 2.5, "gain": 4.0})))
    assert "(Lambda + K_v)/2 = 3 Hz" in err.message
    # the spec alone knows K_v only: its own loop's bound
    s = auvtrack.load("exercise3-dynamic")
    err = refusal(lambda: dataclasses.replace(s.dynamics, rate=1.0))
    assert "(K_v)/2 = 1 Hz" in err.message
    err = refusal(lambda: dataclasses.replace(s, dynamics=dataclasses.replace(s.dynamics, rate=1.2)))
    assert "(Lambda + K_v)/2 = 1.5 Hz" in err.message


def test_the_bound_is_where_the_sampled_run_stops_converging():
    """Just above the bound the run converges (measured before this rule: at 1.05 Hz, which K_v / 2 alone accepts,
    E's error grew to 2.4 m in 60 s)."""
    s = auvtrack.load("exercise3-dynamic").with_simulation(t_final=40.0)
    r = auvtrack.simulate(dataclasses.replace(s, dynamics=dataclasses.replace(s.dynamics, rate=1.6)))
    e = np.linalg.norm(np.column_stack([r["err_x"], r["err_y"], r["err_z"]]), axis=1)
    assert r.ok and e[r["t"] > 30].max() < 0.01


def test_a_hold_as_long_as_the_run_is_refused():
    """controller.rate = 1e-9 held one sample for the whole run; a hold must be shorter than t_final."""
    doc = document("exercise3-dynamic", controller={"rate": 5.0, "velocity_gain": 0.5, "gain": 0.5},
                   simulation={"t_final": 0.2})
    err = refusal(lambda: from_document(doc))
    assert err.key == "controller.rate" and "1 / t_final = 5 Hz" in err.message
    s = auvtrack.load("exercise3-dynamic")
    err = refusal(lambda: dataclasses.replace(s, dynamics=dataclasses.replace(s.dynamics, rate=5.0)).with_simulation(
        t_final=0.1))
    assert err.key == "controller.rate" and "t_final = 0.1 s" in err.message


# ---------------------------------------------------------------- damping that injects energy
def _damping(block) -> list[list[float]]:
    d = np.eye(6)
    d[:2, :2] = block
    return d.tolist()


def test_an_indefinite_linear_damping_is_refused_naming_its_eigenvalue():
    """[[1, 5], [5, 1]] has a non-negative diagonal and eigenvalues 6 and -4 (along (1, -1)/sqrt 2):
    moving that way the water does work -4 |nu|^2 on the vehicle."""
    err = refusal(lambda: VehicleModel(31.0, [0.1, 4.0, 4.0], linear_damping=_damping([[1.0, 5.0], [5.0, 1.0]])))
    assert err.key == "linear_damping" and "smallest eigenvalue is -4," in err.message
    assert "[-0.707, 0.707, 0, 0, 0, 0]" in err.message or "[0.707, -0.707, 0, 0, 0, 0]" in err.message
    doc = document("exercise3-dynamic", vehicle={"thrusters": "four-thruster"})
    doc["vehicle"]["dynamics"] = {"mass": 31.0, "inertia": [0.1, 4.0, 4.0],
                                  "linear_damping": _damping([[1.0, 5.0], [5.0, 1.0]])}
    err = refusal(lambda: from_document(doc))
    assert err.key == "vehicle.dynamics.linear_damping" and "-4" in err.message


def test_a_dissipative_or_gyroscopic_coupling_is_accepted():
    """The symmetric part decides: [[2, 1], [1, 2]] (eigenvalues 1, 3) and [[1, 5], [-5, 1]] (symmetric part I,
    the skew part does no work) take energy out."""
    for block in ([[2.0, 1.0], [1.0, 2.0]], [[1.0, 5.0], [-5.0, 1.0]]):
        model = VehicleModel(31.0, [0.1, 4.0, 4.0], linear_damping=_damping(block))
        nu = np.array([1.0, -1.0, 0.0, 0.0, 0.0, 0.0])
        assert nu @ model.linear_damping @ nu > 0


def test_a_quadratic_damping_that_injects_energy_is_refused():
    """D_quad = [[1, -5], [-5, 1]] along nu = (1, 1)/sqrt 2: nu^T D (|nu| nu) = (1 - 5 - 5 + 1) / 2^1.5 = -2.83."""
    d = _damping([[1.0, -5.0], [-5.0, 1.0]])
    nu = np.array([1.0, 1.0, 0, 0, 0, 0]) / math.sqrt(2)
    assert nu @ np.array(d) @ (np.abs(nu) * nu) == pytest.approx(-8 / 2**1.5)
    err = refusal(lambda: VehicleModel(31.0, [0.1, 4.0, 4.0], quadratic_damping=d))
    assert err.key == "quadratic_damping" and "injects energy" in err.message
    VehicleModel(31.0, [0.1, 4.0, 4.0], quadratic_damping=_damping([[1.0, 0.5], [0.5, 1.0]]))  # dissipative


HOSTILE = (None, "x", math.nan, math.inf, -1.0, 0.0, 1e300, True, [], (1.0,) * 7, {}, object())
SECTIONS = ("vehicle.", "controller.", "initial.")


@pytest.mark.parametrize("name", [f.name for f in dataclasses.fields(Dynamics)])
def test_every_field_of_the_spec_refuses_hostile_values_with_a_file_key(thrusters, fins, name):
    """No bare TypeError or AttributeError: each hostile value is kept (when it means something) or refused
    with the scenario file's dotted key."""
    for spec in (thrusters, fins):
        for value in HOSTILE:
            try:
                dataclasses.replace(spec, **{name: value})
            except ConfigError as err:
                assert err.key.startswith(SECTIONS) and "\n" not in str(err), (name, value, err)


def test_an_empty_gain_list_with_a_rate_is_a_config_error():
    """The rate's bound reads max(Lambda): an empty gain list must still end in the gain's own refusal."""
    err = refusal(lambda: from_document(document("exercise3-dynamic", controller={"gain": [], "rate": 10.0})))
    assert err.key == "controller.gain"
