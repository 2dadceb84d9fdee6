"""`check` and the sweep kernels with ``simulation.attitude = "quaternion"``: no false gimbal lock, the general path."""

from __future__ import annotations

import auvtrack
from auvtrack.checks.follow import follow_warnings
from auvtrack.sweeps import dynamic_kernel, kernel


def test_check_claims_no_gimbal_lock_for_a_quaternion_run_and_names_the_remedy_for_an_euler_one():
    loop = auvtrack.load("exercise1-loop")
    assert follow_warnings(loop) == []
    (warning,) = follow_warnings(loop.with_simulation(attitude="euler"))
    assert "gimbal lock" in warning and 'simulation.attitude = "quaternion"' in warning


def test_the_compiled_kernels_refuse_quaternion_runs_which_then_take_the_general_path():
    assert kernel.supports(auvtrack.load("exercise1")) is None
    assert kernel.supports(auvtrack.load("exercise1").with_simulation(attitude="quaternion")) == "attitude quaternion"
    assert dynamic_kernel.supports(auvtrack.load("exercise3-dynamic")) is None
    assert dynamic_kernel.supports(auvtrack.load("exercise3-dynamic").with_simulation(attitude="quaternion")) \
        == "attitude quaternion"


def test_a_sweep_of_the_loop_over_the_attitude_runs_both_through_the_general_path():
    import tomllib

    from auvtrack.scenario.bundled import builtin_text

    document = tomllib.loads(builtin_text("exercise1-loop"))
    document["simulation"]["t_final"] = 10.0  # past the vertical at t = 9.42 s
    rows = auvtrack.sweep(document, {"simulation.attitude": ["euler", "quaternion"]}).set_index("simulation.attitude")
    assert rows.loc["euler", "status"] == "failed" and rows.loc["euler", "message"].startswith("gimbal lock")
    assert rows.loc["quaternion", "status"] == "ok"
    assert set(rows["engine"]) == {"scipy"}
    assert rows.loc["quaternion", "rotation_error_rad.final"] < 1e-4  # 0.56 exp(-10) = 2.5e-5


def test_a_lateral_axis_an_euler_run_cannot_follow_from_the_start_is_refused_by_its_key():
    import tomllib

    import pytest

    from auvtrack.errors import ConfigError
    from auvtrack.scenario.bundled import builtin_text
    from auvtrack.scenario.reader import from_document

    text = builtin_text("exercise1-loop")
    inverted = text.replace("lateral = [0.0, 1.0, 0.0]", "lateral = [0.0, -1.0, 0.0]")  # flown inverted from t = 0
    assert from_document(tomllib.loads(inverted), "q").simulation.attitude == "quaternion"  # a rotation: fine
    with pytest.raises(ConfigError, match=r"^reference\.lateral: .*quaternion"):
        from_document(tomllib.loads(inverted.replace('attitude = "quaternion"', 'attitude = "euler"')), "e")
    with pytest.raises(ConfigError, match=r"^reference\.lateral: must not be zero"):
        from_document(tomllib.loads(text.replace("lateral = [0.0, 1.0, 0.0]", "lateral = [0, 0, 0]")), "z")
    with pytest.raises(ConfigError, match=r"^reference\.lateral"):
        from_document(tomllib.loads(text.replace("lateral = [0.0, 1.0, 0.0]", 'lateral = "up"')), "s")
