"""Physical bounds on scalar inputs (issue 18, accepted nonsense): refused alike from a file, a constructor and
:func:`dataclasses.replace`, in one line naming the full dotted key (the bounds: :mod:`auvtrack.rules`).

Before: a 1e-9 kg vehicle, an inertia of [0.2, 0.2, 3] (no body has it), a CG 1,000 km from O, g = 1e-12,
rtol = 1e9, t_final = 1e-15 s, E 1,000 km ahead, a velocity gain of 1e-12 and look-ahead and switch radii of
1e-12 m ran "ok"; a gain of 1e9 was refused as ``simulation`` (its step count), B = 1e9 N for a 31 kg hull and
an initial speed of 1e6 m/s ran into the wall budget or gimbal lock; a look-at point on the path was refused
as ``reference: ... float division by zero``. Validation only: no simulation runs here.
"""

from __future__ import annotations

import dataclasses

import pytest

import auvtrack
from auvtrack.errors import ConfigError
from auvtrack.guidance.laws import GuidanceSettings
from auvtrack.kinematics.actuation import Actuation
from auvtrack.scenario.reader import from_document
from auvtrack.scenario.settings import SimulationSettings
from auvtrack.vehicles import VehicleModel, get, names
from clitools import cli
from scenario_docs import document

HULL = {"mass": 31.0, "inertia": [0.2, 3.0, 3.0], "r_g": [0.0, 0.0, 0.02]}


def refused(build) -> ConfigError:
    with pytest.raises(ConfigError) as err:
        build()
    assert "\n" not in str(err.value)
    return err.value


def hull_document(**numbers) -> dict:
    doc = document("exercise3-dynamic", vehicle={"thrusters": "four-thruster"})
    doc["vehicle"]["dynamics"] = HULL | numbers
    return doc


# ---------------------------------------------------------------- the vehicle's numbers
@pytest.mark.parametrize("numbers, key, words", [
    ({"mass": 1e-9}, "mass", "1 g"),
    ({"mass": 1e9}, "mass", "100,000 t"),
    ({"inertia": [0.2, 0.2, 3.0]}, "inertia", "I_1 + I_2 >= I_3"),
    ({"inertia": [1e9, 1e9, 1e9]}, "inertia", "radius of gyration"),
    ({"inertia": [1e-12, 1e-12, 1e-12]}, "inertia", "radius of gyration"),
    ({"r_g": [1e6, 0.0, 0.0]}, "r_g", "1000 m"),
    ({"r_b": [0.0, 0.0, -1e5]}, "r_b", "1000 m"),
    ({"gravity": 1e-12}, "gravity", "Enceladus"),
    ({"gravity": 1e9}, "gravity", "Jupiter"),
    ({"rho": 1e-10, "volume": 0.03}, "rho", "sea water"),
])
def test_numbers_no_vehicle_has_are_refused_by_the_model_and_the_file(numbers, key, words):
    err = refused(lambda: VehicleModel(**HULL | numbers))
    assert err.key == key and words in err.message
    err = refused(lambda: from_document(hull_document(**numbers), "x"))
    assert err.key == f"vehicle.dynamics.{key}" and words in err.message


@pytest.mark.parametrize("numbers, key", [({"buoyancy": 1e9}, "buoyancy"), ({"buoyancy": 1e-12}, "buoyancy"),
                                          ({"volume": 1e-12}, "volume"), ({"volume": 1e3}, "volume")])
def test_a_buoyancy_no_hull_has_is_refused_on_the_plant(numbers, key):
    err = refused(lambda: from_document(hull_document(**numbers), "x"))
    assert err.key == f"vehicle.dynamics.{key}" and "B/W" in err.message
    spec = auvtrack.load("exercise3-dynamic").dynamics
    err = refused(lambda: dataclasses.replace(spec, model=VehicleModel(**HULL | numbers)))
    assert err.key == f"vehicle.dynamics.{key}"


def test_real_vehicles_pass_the_bounds():
    """Every built-in vehicle, a 100-tonne one, a flat one (I_1 + I_2 = I_3), Europa's sea, a lead-heavy hull."""
    for name in names():
        assert get(name).model is not None
    VehicleModel(1e5, [1e4, 1e5, 1e5], [0.0, 0.0, 0.02])
    VehicleModel(2.0, [1.0, 1.0, 2.0])
    VehicleModel(31.0, [0.2, 3.0, 3.0], gravity=1.31, rho=1020.0, volume=0.03)
    from_document(hull_document(buoyancy=31.0 * 9.81 * 0.1), "heavy")  # B/W = 0.1: sinks, within bounds


# ---------------------------------------------------------------- the controller, the run, the start
@pytest.mark.parametrize("changes, key", [
    ({"controller": {"gain": 1e9}}, "controller.gain"),
    ({"controller": {"gain": 1e-12}}, "controller.gain"),
    ({"controller": {"velocity_gain": 1e9}}, "controller.velocity_gain"),
    ({"controller": {"velocity_gain": [1.0, 1e-12, 1.0]}}, "controller.velocity_gain[1]"),
    ({"controller": {"model": {"mass": 1e9}}}, "controller.model.mass"),
    ({"controller": {"model": {"damping": 1e-9}}}, "controller.model.damping"),
    ({"simulation": {"rtol": 1.0}}, "simulation.rtol"),
    ({"simulation": {"rtol": 1e-15}}, "simulation.rtol"),
    ({"simulation": {"atol": 1.0}}, "simulation.atol"),
    ({"simulation": {"t_final": 1e-9, "sample": 1e-9}}, "simulation.t_final"),
    ({"simulation": {"t_final": 1e9, "sample": 1e5}}, "simulation.t_final"),
    ({"vehicle": {"control_point": [1e6, 0.0, 0.0]}}, "vehicle.control_point"),
    ({"initial": {"velocity": [-1e6, 0.0, 0.0, 0.0, 0.0, 0.0]}}, "initial.velocity[0]"),
    ({"initial": {"velocity": [0.1, 0.0, 0.0, 0.0, 0.0, 100.0]}}, "initial.velocity[5]"),
])
def test_controller_run_and_start_beyond_their_physics_are_refused_naming_the_key(changes, key):
    assert refused(lambda: from_document(document("exercise3-dynamic", **changes), "x")).key == key


def test_replace_refuses_what_the_file_refuses():
    spec = auvtrack.load("exercise3-dynamic").dynamics
    assert refused(lambda: dataclasses.replace(spec, velocity_gain=1e9)).key == "controller.velocity_gain"
    assert refused(lambda: dataclasses.replace(spec, model_factors={"mass": 1e-9})).key == "controller.model.mass"
    assert refused(lambda: dataclasses.replace(spec, initial_velocity=(1e6,) + (0.0,) * 5)).key == \
        "initial.velocity[0]"
    sim = SimulationSettings()
    for field, value in (("rtol", 1e9), ("atol", 1.0), ("t_final", 1e-15)):
        changes = {field: value}
        assert refused(lambda: dataclasses.replace(sim, **changes)).key == f"simulation.{field}"  # noqa: B023
    actuation = auvtrack.load("exercise1").actuation
    assert refused(lambda: dataclasses.replace(actuation, control_point=(1e6, 0.0, 0.0))).key == \
        "vehicle.control_point"
    with pytest.raises(ConfigError):
        Actuation(actuation.ha, actuation.he, (0.0, 2e3, 0.0))
    guidance = GuidanceSettings()
    assert refused(lambda: dataclasses.replace(guidance, look_ahead_h=1e-12)).key == "guidance.look_ahead_h"
    assert refused(lambda: GuidanceSettings(look_ahead=1e5)).key == "guidance.look_ahead"
    assert refused(lambda: dataclasses.replace(guidance, switch_radius=1e-12)).key == "guidance.switch_radius"


def test_a_fin_vehicle_started_at_an_absurd_speed_is_refused():
    doc = document("remus100-autopilot", initial={"ground_velocity": [1e6, 0.0, 0.0, 0.0, 0.0, 0.0]})
    assert refused(lambda: from_document(doc, "x")).key == "initial.ground_velocity[0]"
    doc = document("remus100-helix", initial={"velocity": [1e3, 0.0, 0.0, 0.0, 0.0, 0.0]})
    assert refused(lambda: from_document(doc, "x")).key == "initial.velocity[0]"


def test_a_look_at_point_on_the_path_is_blamed_on_look_at():
    """The spiral passes over (0, -2, -3) at t = 0: rho = 0, the roll's rate is 0/0."""
    doc = document("exercise1", reference={"look_at": [0.0, -2.0, -3.0]})
    err = refused(lambda: from_document(doc, "x"))
    assert err.key == "reference.look_at" and "passes over" in err.message


def test_the_command_line_gives_one_line_and_status_2(tmp_path):
    text = (tmp_path / "s.toml")
    text.write_text(auvtrack.scenario.reader.builtin_text("exercise1").replace("gain = 10.0", "gain = 1e9"))
    out = cli("check", text)
    assert out.returncode == 2 and out.stderr.count("\n") == 1
    assert out.stderr.startswith(f"error: {text}: controller.gain: 1e+09 1/s is outside")
    out = cli("run", "exercise1", "--rtol", "5", "--out", tmp_path / "o", "--no-video")
    assert out.returncode == 2 and "simulation.rtol" in out.stderr and not (tmp_path / "o").exists()


# ---------------------------------------------------------------- actuators
@pytest.mark.parametrize("changes, key", [
    ({"max_thrust": 1e9}, "max_thrust"), ({"min_thrust": -1e9}, "min_thrust"),
    ({"position": (1e6, 0.0, 0.0)}, "position"), ({"time_constant": 1e-12}, "time_constant"),
])
def test_a_thruster_no_vehicle_carries_is_refused(changes, key):
    """Before: 1e9 N, a thruster 1,000 km from O and a lag of 1e-12 s (stiff: the wall budget) were accepted."""
    from auvtrack.kinematics.thrusters import PRESETS

    good = PRESETS["four-thruster"][0]
    assert refused(lambda: dataclasses.replace(good, **changes)).key == key
    table = {"position": list(good.position), "direction": list(good.direction), "max_thrust": 25.0} | {
        k: list(v) if isinstance(v, tuple) else v for k, v in changes.items()}
    doc = document("exercise3-dynamic")
    doc["vehicle"]["thruster"] = [table] * 4
    assert refused(lambda: from_document(doc, "x")).key == f"vehicle.thruster[0].{key}"


def test_a_fin_lead_shorter_than_a_millisecond_is_refused():
    """Before: a lead of 1e-12 s was accepted and spent the whole wall budget on a stiff integration."""
    spec = auvtrack.load("remus100-helix").dynamics
    err = refused(lambda: dataclasses.replace(spec, lead=(1e-12, 0.1, 0.3)))
    assert err.key == "controller.actuator_lead" and "0.001 s" in err.message
    assert dataclasses.replace(spec, lead=(0.05, 0.1, 0.3)).lead == (0.05, 0.1, 0.3)


# ---------------------------------------------------------------- every kind of current
@pytest.mark.parametrize("current, key", [
    ({"kind": "changes", "speed": 1e6, "direction": 10.0}, "current.speed"),
    ({"kind": "changes", "speed": 0.5, "direction": 10.0, "speed_target": 1e6, "speed_rate": 0.1,
      "speed_time": 10.0}, "current.speed_target"),
    ({"kind": "gauss-markov", "mean": [1e6, 0.0, 0.0], "sigma": 0.1, "time_constant": 10.0}, "current.mean"),
    ({"kind": "gauss-markov", "mean": [0.1, 0.0, 0.0], "sigma": [0.1, 1e6, 0.1], "time_constant": 10.0},
     "current.sigma[1]"),
    ({"kind": "sum", "parts": [{"kind": "constant", "velocity": [1e3, 0.0, 0.0]}]}, "current.parts[0].velocity"),
    ({"kind": "sum", "parts": [{"kind": "constant", "velocity": [10.0, 0.0, 0.0]}] * 2}, "current"),
    ({"velocity": ["1000*sin(t)", 0.0, 0.0]}, "current.velocity"),
])
def test_every_kind_of_current_is_held_to_the_sea_s_speed(current, key):
    """Before: only a constant [current] velocity was bounded (15 m/s); these ran, up to 1e6 m/s."""
    doc = document("exercise3")
    doc["current"] = current
    err = refused(lambda: from_document(doc, "x"))
    assert err.key == key and "beyond any in the sea" in err.message


def test_the_path_refuses_a_switch_radius_as_the_settings_do():
    from auvtrack.guidance.track import Waypoints

    points = [[0.0, 0.0, 10.0], [200.0, 0.0, 10.0]]
    assert refused(lambda: Waypoints(points, 1e-12)).key == "guidance.switch_radius"
    assert Waypoints(points, 5.0).switch_radius == 5.0


def test_a_turn_radius_that_would_sample_the_path_at_billions_of_points_is_refused_before_any_is_made():
    """R sets the spacing of the rounded path's points along all of it: 1e-9 m on a 480 m path would be 1.8e12
    points (14 GB before it was killed); refused at once, naming the key and the least radius that fits."""
    import time

    from auvtrack.references.waypoints import Waypoints

    points = [[0.0, 0.0, 10.0], [200.0, 0.0, 10.0], [200.0, 80.0, 10.0], [0.0, 80.0, 10.0]]
    start = time.perf_counter()
    refused = r"reference.turn_radius: 1e-09 m would sample the path at 1.8.e\+12 points.*least 0.018. m"
    with pytest.raises(ConfigError, match=refused):
        Waypoints(points, 1.5, 1e-9)
    assert time.perf_counter() - start < 1.0
    assert Waypoints(points, 1.5, 0.0185).pieces > 90_000  # just above the least radius: accepted


def test_a_reference_faster_than_any_vehicle_is_refused_before_the_run():
    """A spiral at omega = 1e6 rad/s moves E's reference at 2e6 m/s: it ran until the 30-s budget ended "failed";
    refused now with the speed, the time and the bound (the fastest underwater vehicles reach about 100 m/s)."""
    import tomllib

    from auvtrack.scenario.reader import builtin_text

    text = builtin_text("exercise3-dynamic").replace("omega = 0.1", "omega = 1e6")
    with pytest.raises(ConfigError, match=r"reference: moves at 2e\+06 m/s at t = 0 s, beyond 100 m/s"):
        from_document(tomllib.loads(text), "fast")


def test_a_profile_faster_than_the_sea_is_refused_at_its_row():
    """A profile is a current like the others: its velocities are held to the sea's speed (1e9 m/s at 10 m ran "ok")."""
    from auvtrack.ocean.profile import DepthProfile

    with pytest.raises(ConfigError, match=r"current.velocities\[1\]: a current of 1e\+09 m/s is beyond any in the sea"):
        DepthProfile(depths=[0.0, 10.0], velocities=[[0.3, 0.0, 0.0], [0.0, 1e9, 0.0]])
    assert DepthProfile(depths=[0.0, 10.0], velocities=[[0.3, 0.0, 0.0], [0.0, 0.05, 0.0]]) is not None
