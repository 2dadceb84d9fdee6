"""Actuated DOFs from thruster geometry (Figures 5 and 6)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from auvtrack.thrusters import PRESETS, Thruster, analyse, configuration_matrix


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
