"""The reference attitudes as the quaternion law reads them (issue 21): q_d and omega_d against finite differences.

:meth:`auvtrack.kinematics.quaternion_law.QuaternionController.attitude_reference` takes a regular Euler
rule through ``from_euler`` and ``J2^-1`` and a tangent with a lateral axis through its frame; both must
give omega_d = vee(R_d^T R_d') of the rotation they give, which central differences of R(q_d) check
independently at random times (and which a plausible mistake fails).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from attitude.helpers import Loop, angular_velocity_errors, assert_angular_velocity
from auvtrack.attitude.quaternion import rotation_matrix
from auvtrack.kinematics.actuation import Actuation
from auvtrack.kinematics.quaternion_law import QuaternionController
from auvtrack.references import Reference
from auvtrack.references.attitudes import ExpressionAttitude, Fixed, LookAt, Tangent
from auvtrack.references.expressions import T
from auvtrack.references.paths import Spiral, loop

RNG = np.random.default_rng(21)
SPIRAL = Spiral(radius=2.0, omega=0.1, center=(0.0, 0.0, -3.0), climb_rate=0.025)
LOOP = loop(radius=3.0, speed=0.5, center=(0.0, 0.0, 5.0))
FULL = Actuation(ha=(True,) * 6, he=(True,) * 6, control_point=(0.5, 0.0, 0.0))

CASES = {
    "look-at": (SPIRAL, LookAt((0.0, 0.0, 0.0))),
    "tangent": (SPIRAL, Tangent()),
    "fixed": (SPIRAL, Fixed((0.3, -0.4, 1.1))),
    "expression": (SPIRAL, ExpressionAttitude(0.3 * sp.sin(T), 0.2 * T - 1.0, 0.5 * sp.cos(0.7 * T))),
    "tangent-lateral-loop": (LOOP, Tangent(lateral=(0.0, 1.0, 0.0))),
}


def _as_rotation(law: QuaternionController):
    """``t -> (R(q_d), omega_d, 0)``: the helper's form (its omega' error is not used here)."""
    def rotation(t):
        q_d, omega_d = law.attitude_reference(t)
        return rotation_matrix(q_d), np.asarray(omega_d), np.zeros(3)
    return rotation


@pytest.mark.parametrize("name", list(CASES))
def test_the_laws_omega_d_is_the_angular_velocity_of_its_q_d_at_random_times(name):
    path, attitude = CASES[name]
    law = QuaternionController(FULL, 1.0, Reference(path, attitude))
    times = RNG.uniform(0.5, 37.0, 10)
    if name == "tangent-lateral-loop":  # the verticals and the top of the loop (w = 1/6 rad/s), exactly
        times = np.concatenate([times, [3 * math.pi, 6 * math.pi, 9 * math.pi]])
    rotation = _as_rotation(law)
    for t in times.tolist():
        assert angular_velocity_errors(rotation, t, h=1e-4)[0] < 1e-8, (name, t)


@pytest.mark.parametrize("name", list(CASES))
def test_the_computed_torques_omega_d_and_its_rate_match_finite_differences(name):
    path, attitude = CASES[name]
    law = QuaternionController(FULL, 1.0, Reference(path, attitude))

    def rotation(t):
        q_d, omega_d, domega_d = law.attitude_jet(t)
        return rotation_matrix(q_d), np.asarray(omega_d), np.asarray(domega_d)

    vertical = {"tangent-lateral-loop": [3 * math.pi, 9 * math.pi], "expression": [(1.0 + math.pi / 2) / 0.2]}
    times = RNG.uniform(0.5, 37.0, 8).tolist() + vertical.get(name, [])  # also where theta_d = +-90 deg
    assert_angular_velocity(rotation, times)
    q_d, omega_d = law.attitude_reference(times[0])  # the kinematic law's own: the same numbers
    assert np.abs(rotation(times[0])[1] - omega_d).max() < 1e-14


class _EulerRatesAsOmega(QuaternionController):
    """A plausible mistake: omega_d taken as the Euler rates themselves (no J2^-1)."""

    def _reference(self, t):
        p, dp, q_d, _ = super()._reference(t)
        _, deta_d = self.reference(t)
        return p, dp, q_d, tuple(float(v) for v in deta_d[3:])


def test_the_check_catches_an_angular_velocity_that_is_wrong_by_construction():
    path, attitude = CASES["expression"]
    wrong = _as_rotation(_EulerRatesAsOmega(FULL, 1.0, Reference(path, attitude)))
    errors = [angular_velocity_errors(wrong, t)[0] for t in RNG.uniform(0.5, 37.0, 10).tolist()]
    assert max(errors) > 1e-2


def test_the_loop_path_is_the_closed_form_vertical_circle_to_its_jerk():
    t = RNG.uniform(0.0, 40.0, 25)
    got, want = LOOP.jet(t, 3), Loop(radius=3.0, speed=0.5, z0=8.0).jet(t, 3)
    for g, w in zip(got, want):
        assert np.abs(np.stack(np.broadcast_arrays(*g)) - np.stack(np.broadcast_arrays(*w))).max() < 1e-12
    turned = loop(radius=3.0, speed=0.5, heading=math.pi / 2)  # the y-z plane
    (_, dp, _) = turned(1.0)
    assert abs(dp[0]) < 1e-15 and dp[1] == pytest.approx(0.5 * math.cos(1.0 / 6.0))
