"""dataclasses.replace and constructor calls refused as a file is, naming the file's dotted key.

Found by a review that replaced every field of every built-in scenario's value objects with bad values.
"""

from __future__ import annotations

import dataclasses

import pytest

import auvtrack
from auvtrack.autopilots.depth_heading import DepthHeadingGains
from auvtrack.errors import ConfigError


@pytest.mark.parametrize("name", ["remus100-alos", "remus100-los-survey"])
def test_guidance_settings_survive_a_replace_that_changes_nothing_or_one_look_ahead(name):
    """replace(settings) raised 'give look_ahead, or look_ahead_h and look_ahead_v, not both' with nothing
    changed (the built object held both forms), so every replace of a guided run's settings was refused."""
    guidance = auvtrack.load(name).controller.guidance
    assert dataclasses.replace(guidance) == guidance and guidance.look_ahead is None
    wider = dataclasses.replace(guidance, look_ahead_h=2 * guidance.delta_h)
    assert (wider.delta_h, wider.delta_v) == (2 * guidance.delta_h, guidance.delta_v)
    with pytest.raises(ConfigError, match=r"^guidance\.look_ahead_h: must be a finite number"):
        dataclasses.replace(guidance, look_ahead_h=float("nan"))


def test_a_control_point_beyond_any_scenario_is_refused_by_its_key_not_an_overflow():
    actuation = auvtrack.load("exercise3").actuation
    for value, said in ((1e300, r"1e\+300"), (1e-20, "1e-20")):
        with pytest.raises(ConfigError, match=rf"^vehicle\.control_point\[0\]: {said} is out of range"):
            dataclasses.replace(actuation, control_point=(value, 0.5, 0.0))


def test_a_gain_that_is_no_number_is_a_config_error_naming_controller_gain():
    scenario = auvtrack.load("exercise3")
    for gain in (("x", 10.0, 10.0), [[1.0], [2.0, 3.0]]):
        with pytest.raises(ConfigError, match=r"^controller\.gain: each gain must be a finite number > 0"):
            dataclasses.replace(scenario, gain=gain)


def test_an_autopilot_gain_is_named_by_its_key_in_the_file():
    gains = auvtrack.load("remus100-autopilot").controller.gains
    for bad in (float("nan"), -1.0, "x"):
        with pytest.raises(ConfigError) as err:
            dataclasses.replace(gains, k_d=bad)
        assert err.value.key == "controller.gains.k_d"
    assert dataclasses.replace(gains) == gains == DepthHeadingGains()


def test_guidance_numbers_keep_the_readers_magnitude_rule(tmp_path):
    """kappa = 1e300 ran an ILOS survey to 'ok' with the rudder at its stop; a waypoint at 1e300 m was valid to
    check, then overflowed in the leg lengths."""
    from auvtrack.scenario.reader import builtin_text
    from clitools import cli

    guidance = auvtrack.load("remus100-alos").controller.guidance
    for key in ("kappa", "gamma_h", "gamma_v"):
        with pytest.raises(ConfigError, match=rf"^guidance\.{key}: 1e\+300 is out of range"):
            dataclasses.replace(guidance, **{key: 1e300})
    text = builtin_text("remus100-alos")
    assert "[-20.0, 200.0, 10.0]" in text
    path = tmp_path / "far.toml"
    path.write_text(text.replace("[-20.0, 200.0, 10.0]", "[-20.0, 1e300, 10.0]"))
    done = cli("check", path)
    assert done.returncode == 2 and done.stderr.strip() == (
        f"error: {path}: guidance.waypoints[1][1]: 1e+300 is out of range (0, or 1e-15 <= |x| <= 1e9)"), done.stderr


def test_a_vehicle_model_refuses_what_a_file_refuses_by_the_entry():
    """VehicleModel(linear_damping=[0, 1e300, ...]) was accepted (its run then failed on a non-finite rate),
    r_g = [1e300, 0, 0] raised OverflowError, a text or a ragged inertia NumPy's ValueError."""
    from auvtrack.vehicles.model import VehicleModel

    base = dict(mass=30.0, inertia=[1.0, 1.0, 1.0])
    for kwargs, said in ((dict(linear_damping=[0, 1e300, 0, 0, 0, 0]), r"linear_damping\[1\]: 1e\+300 is out of range"),
                         (dict(r_g=[1e300, 0, 0]), r"r_g\[0\]: 1e\+300 is out of range"),
                         (dict(r_b=[1e-20, 0, 0]), r"r_b\[0\]: 1e-20 is out of range"),
                         (dict(r_g=["x", 0, 0]), r"r_g: expected numbers"),
                         (dict(inertia=[[1, 0], [0, 1, 2]]), r"inertia: expected numbers")):
        with pytest.raises(ConfigError, match=rf"^{said}"):
            VehicleModel(**(base | kwargs))
