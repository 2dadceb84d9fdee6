"""The Python API fails as clearly as the command line: constructors validate and name the argument."""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace

import pytest

import auvtrack
from auvtrack import Actuation, ConfigError, NotRealizableError, SimulationSettings
from auvtrack.ocean.currents import ConstantCurrent
from auvtrack.references import Fixed, LookAt, Spiral, Waypoints, circle, helix, lemniscate, line
from auvtrack.scenario.reader import builtin_text, from_document

nan, inf = math.nan, math.inf

BAD_CALLS = [
    (lambda: Spiral(radius=-1), "reference.radius", "> 0"),
    (lambda: Spiral(radius=nan), "reference.radius", "finite"),
    (lambda: Spiral(omega=inf), "reference.omega", "finite"),
    (lambda: Spiral(center=(0, 0)), "reference.center", "3 finite numbers"),
    (lambda: Spiral(climb_rate="fast"), "reference.climb_rate", "expected a number"),
    (lambda: helix(-2.0, 1.0, 0.1), "reference.radius", "> 0"),
    (lambda: helix(2.0, nan, 0.1), "reference.pitch", "finite"),
    (lambda: circle(2.0, 0.1, center=(0, nan, 0)), "reference.center", "3 finite numbers"),
    (lambda: lemniscate(0.0, 0.1), "reference.size", "> 0"),
    (lambda: line((0, 0, 0), (0, 0)), "reference.velocity", "3 finite numbers"),
    (lambda: Waypoints([[0, 0, 0]], 1.0), "reference.points", "at least 2 points"),
    (lambda: Waypoints([[0, 0, 0], [1, 1, nan]], 1.0), "reference.points[1]", "finite"),
    (lambda: Waypoints([[0, 0, 0], [0, 0, 0]], 1.0), "reference.points[1]", "repeats the previous point"),
    (lambda: Waypoints([[0, 0, 0], [1, 0, 0]], 0.0), "reference.speed", "> 0"),
    (lambda: LookAt((0, 0, inf)), "reference.look_at", "3 finite numbers"),
    (lambda: Fixed((0, 0)), "reference.fixed", "3 finite numbers"),
    (lambda: ConstantCurrent((0.1, nan, 0)), "current.velocity", "3 finite numbers"),
    (lambda: SimulationSettings(max_step=nan), "simulation.max_step", "> 0"),
    (lambda: SimulationSettings(max_step=0.0), "simulation.max_step", "> 0"),
    (lambda: SimulationSettings(max_steps=0), "simulation.max_steps", "whole number >= 1"),
    (lambda: SimulationSettings(max_steps=2.5), "simulation.max_steps", "whole number >= 1"),
    (lambda: SimulationSettings(t_final=-1), "simulation.t_final", "> 0"),
    (lambda: SimulationSettings(method="Euler"), "simulation.method", "unknown method"),
    (lambda: auvtrack.load("exercise3").with_simulation(max_step=0), "simulation.max_step", "> 0"),
    (lambda: Actuation((True,) * 7, (True,) * 6), "vehicle.actuated", "6"),
    (lambda: Actuation((True,) * 6, (1, 0, 1)), "vehicle.controlled", "6"),
    (lambda: Actuation((True,) * 6, ("x",) * 6), "vehicle.controlled", "6"),
    (lambda: Actuation((True,) * 6, (True,) * 6, (0, 0)), "vehicle.control_point", "3 finite numbers"),
]


@pytest.mark.parametrize("call, key, text", BAD_CALLS)
def test_constructors_refuse_bad_arguments_naming_them(call, key, text):
    with pytest.raises(ConfigError) as info:
        call()
    assert isinstance(info.value, ValueError)
    assert info.value.key == key and text in info.value.message, str(info.value)
    assert "\n" not in str(info.value)


EX3 = auvtrack.load("exercise3")


@pytest.mark.parametrize("changes, key, text", [
    # the pose's entries named by their keys in a file (initial_pose[4] was named, not initial.attitude[1])
    ({"initial_pose": (0, 0, 0, 0, 1.6, 0)}, "initial.attitude[1]", "89.9 deg"),
    ({"initial_pose": (0, 0, 0, 0, 0)}, "initial", "6 finite numbers"),
    ({"initial_pose": (0, 0, nan, 0, 0, 0)}, "initial.position", "3 finite numbers"),
    ({"initial_pose": (0, 0, 0, 0, 0, 1e300)}, "initial.attitude[2]", "out of range"),
    ({"gain": (1.0, 2.0)}, "controller.gain", "expected one number or 3"),
    ({"gain": (1.0, -2.0, 3.0)}, "controller.gain", "> 0"),
    ({"simulation": "fast"}, "simulation", "SimulationSettings"),
    ({"current": (0.1, 0, 0)}, "current", "a current"),
    ({"reference": Spiral()}, "reference", "Reference"),
    ({"as_printed": True}, "controller.as_printed", "spiral"),
])
def test_a_scenario_built_in_python_is_validated_like_a_file(changes, key, text):
    with pytest.raises(ConfigError) as info:
        replace(EX3, **changes)
    assert info.value.key == key and text in info.value.message, str(info.value)


def test_an_unrealizable_actuation_is_refused_by_the_scenario():
    cg = Actuation.from_names("u q r", "x y z", (0.5, 0, 0))
    cg = Actuation(cg.ha, cg.he, (0.0, 0.0, 0.0), validate=False)
    with pytest.raises(NotRealizableError, match="Sh is singular"):
        replace(EX3, actuation=cg)


def test_a_reference_not_finite_on_the_run_is_refused_when_built():
    from auvtrack.references import ExpressionPath, Reference
    from auvtrack.references.expressions import parse

    bad = Reference(ExpressionPath(parse("1/(t - 60)", "reference.x"), parse("0", "reference.y"),
                                   parse("0", "reference.z")), Fixed())
    with pytest.raises(ConfigError, match="reference.x: cannot be evaluated at t = 60"):
        replace(EX3, reference=bad)


def test_file_and_python_give_the_same_message():
    text = builtin_text("exercise2").replace("radius = 2.0", "radius = -2.0")
    with pytest.raises(ConfigError) as from_file:
        from_document(tomllib.loads(text), "x")
    with pytest.raises(ConfigError) as from_python:
        Spiral(radius=-2.0)
    assert str(from_file.value) == str(from_python.value)


def test_valid_objects_are_unchanged():
    assert replace(EX3, initial_pose=(0.0, -1.0, -3.0, 0.0, 0.2, 0.0)).initial_pose[4] == 0.2
    assert SimulationSettings(max_step=inf).max_step == inf and SimulationSettings().max_step is None
    assert Spiral(radius=3).radius == 3.0
