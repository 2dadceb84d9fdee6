"""Actuated DOFs from thruster geometry (Figures 5 and 6)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from auvtrack.errors import ConfigError
from auvtrack.kinematics.thrusters import (
    PRESETS,
    Thruster,
    analyse,
    configuration_matrix,
    thrust_limits,
    time_constants,
)


def test_figure_6_four_thrusters_actuate_u_q_r():
    a = analyse(PRESETS["four-thruster"])
    assert a.rank == 3 and a.actuated_names == ["u", "q", "r"] and not a.coupled


def test_figure_5_six_thrusters_have_rank_5_and_no_sway():
    a = analyse(PRESETS["six-thruster"])
    assert a.rank == 5
    assert a.actuated_names == ["u", "w", "p", "q", "r"]
    assert "v" not in a.actuated_names


def test_columns_are_force_and_moment():
    th = Thruster((1.0, 2.0, 3.0), (0.0, 0.0, 2.0))  # direction normalised
    np.testing.assert_allclose(configuration_matrix([th])[:, 0], [0, 0, 1, 2.0, -1.0, 0])


def test_a_slanted_thruster_alone_is_coupled():
    a = analyse([Thruster((0.0, 0.0, 0.0), (1.0, 1.0, 0.0))])
    assert a.rank == 1 and a.actuated_names == [] and a.coupled
    assert "coupled" in a.describe()


def test_a_vectored_pair_gives_surge_and_sway():
    a = analyse([Thruster((0, 0, 0), (1, 1, 0)), Thruster((0, 0, 0), (1, -1, 0))])
    assert a.actuated_names == ["u", "v"] and not a.coupled


coord = st.integers(-20, 20).map(lambda k: k / 10)  # positions on a 10 cm grid: no near-degenerate geometry


@given(st.lists(st.tuples(st.tuples(coord, coord, coord), st.sampled_from(
    [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0)])), min_size=1, max_size=8))
def test_actuated_directions_really_are_reachable(spec):
    thrusters = [Thruster(p, d) for p, d in spec]
    a = analyse(thrusters)
    b = configuration_matrix(thrusters)
    for i, actuated in enumerate(a.ha):
        e = np.zeros(6)
        e[i] = 1
        x, *_ = np.linalg.lstsq(b, e, rcond=None)
        reachable = np.allclose(b @ x, e, atol=1e-6)
        assert reachable == actuated, (i, a.ha)
    assert a.rank == np.linalg.matrix_rank(b)


@pytest.mark.parametrize("name", PRESETS)
def test_presets_describe(name):
    text = analyse(PRESETS[name]).describe()
    assert "rank" in text and "B =" in text


def test_b_f_is_the_sum_of_forces_and_their_moments_by_hand():
    # Three thrusters worked out on paper: forces f_i d_i at r_i, moments r_i x (f_i d_i) about O.
    th = [Thruster((-0.6, 0.15, 0.0), (1, 0, 0)),   # starboard, forward: X = f, N = -0.15 f
          Thruster((0.2, 0.0, 0.1), (0, 0, -2)),    # below O pointing up: Z = -f, M = 0.2 f
          Thruster((0.0, -0.1, 0.0), (0, 1, 0))]    # port, pushing to starboard: Y = f, no moment
    f = np.array([10.0, 4.0, -3.0])
    expected = [10.0, -3.0, -4.0, 0.0, 0.2 * 4.0, -0.15 * 10.0]
    np.testing.assert_allclose(configuration_matrix(th) @ f, expected, atol=1e-14)


def test_thruster_limits_and_time_constants():
    th = [Thruster((0, 0, 0), (1, 0, 0), 25.0, -20.0, 0.2), Thruster((0, 0, 0), (1, 0, 0), 30.0),
          Thruster((0, 0, 0), (0, 1, 0))]
    lower, upper = thrust_limits(th)
    np.testing.assert_array_equal(lower, [-20.0, -30.0, -np.inf])
    np.testing.assert_array_equal(upper, [25.0, 30.0, np.inf])
    np.testing.assert_array_equal(time_constants(th), [0.2, 0.0, 0.0])


@pytest.mark.parametrize("kwargs, key", [
    (dict(direction=(0, 0, 0)), "direction"),
    (dict(position=(0, 0)), "position"),
    (dict(max_thrust=0.0), "max_thrust"),
    (dict(max_thrust=10.0, min_thrust=10.0), "min_thrust"),
    (dict(min_thrust=-5.0), "min_thrust"),
    (dict(time_constant=-0.1), "time_constant"),
])
def test_thruster_constructor_names_the_bad_argument(kwargs, key):
    args = dict(position=(0, 0, 0), direction=(1, 0, 0)) | kwargs
    with pytest.raises(ConfigError) as err:
        Thruster(**args)
    assert err.value.key == key
