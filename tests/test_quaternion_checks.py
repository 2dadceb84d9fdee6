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
