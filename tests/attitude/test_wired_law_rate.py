"""The rate of the quaternion attitude law (the computed torque's feedforward) against finite differences.

``command_rate`` is held to central differences of ``command`` along a motion integrated in closed form
(q and q_d each turning about a fixed body axis at a constant rate, omega_d changing linearly), and
``log_rate`` to differences of the log map along ``R exp(S(w) t)``: independent of the formulas they check.
"""

from __future__ import annotations

import numpy as np
import pytest

from attitude.helpers import random_quaternions
from auvtrack.attitude.error import command, command_rate, log_rate
from auvtrack.attitude.quaternion import from_rotation_vector, product, to_rotation_vector

RNG = np.random.default_rng(2026)


def _turned(q, w, s):
    """q (x) exp(w s): q turned about the body axis w (rad/s) for s seconds."""
    return product(*q, *from_rotation_vector(*(np.asarray(w) * s)))


@pytest.mark.parametrize("trial", range(6))
def test_command_rate_is_the_derivative_of_command_along_the_motion(trial):
    q, q_d = random_quaternions(RNG, 2)
    w, w_d = RNG.normal(size=3), RNG.normal(size=3)
    k, h = 1.7, 1e-5

    def omega_c(s):  # the reference turns at the constant w_d while its reported omega_d is w_d: consistent
        return np.array(command(_turned(q_d, w_d, s), _turned(q, w, s), tuple(w_d), k))

    fd = (omega_c(h) - omega_c(-h)) / (2 * h)
    assert np.abs(fd - np.array(command_rate(q_d, q, w_d, (0.0, 0.0, 0.0), w, k))).max() < 1e-7


def test_command_rate_carries_the_reference_acceleration():
    q, q_d = random_quaternions(RNG, 2)
    w_d, dw_d = RNG.normal(size=3), RNG.normal(size=3)
    h = 1e-5
    # held attitude q_d, only omega_d changes: the rate is R_e^T omega_d' (with the vehicle turning with it)
    a = np.array(command(q_d, q, tuple(w_d + h * dw_d), 0.0))
    b = np.array(command(q_d, q, tuple(w_d - h * dw_d), 0.0))
    from auvtrack.attitude.error import error_quaternion
    from auvtrack.attitude.quaternion import rotation_entries
    from auvtrack.kinematics.products import rotate_back

    omega = rotate_back(rotation_entries(*error_quaternion(q_d, q)), *w_d)  # omega_e = 0: no turning term
    got = np.array(command_rate(q_d, q, w_d, dw_d, omega, 0.0))
    assert np.abs((a - b) / (2 * h) - got).max() < 1e-9


@pytest.mark.parametrize("angle", [0.0, 1e-6, 0.3, 2.0, 3.1])
def test_log_rate_against_differences_of_the_log_map(angle):
    axis = RNG.normal(size=3)
    v = axis / np.linalg.norm(axis) * angle
    w = RNG.normal(size=3)
    q = from_rotation_vector(*v)
    h = 1e-6
    fd = (np.array(to_rotation_vector(*_turned(q, w, h))) - np.array(to_rotation_vector(*_turned(q, w, -h)))) / (2 * h)
    assert np.abs(fd - np.array(log_rate(*v, *w))).max() < 1e-7
