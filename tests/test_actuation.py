"""Masks, reduced matrices and the realizability check (eq. 11-12, 35)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.kinematics.actuation import Actuation, parse_mask
from auvtrack.kinematics.rotations import point_velocity_matrix

masks = st.lists(st.booleans(), min_size=6, max_size=6)


@st.composite
def realizable(draw):
    """(ha, he, r_E) that are realizable by construction: he drawn, then ha among the columns that make Sh regular."""
    r_e = draw(st.tuples(*[st.floats(-2, 2, allow_nan=False).filter(lambda v: abs(v) > 0.05)] * 3))
    k = draw(st.integers(1, 6))
    rows = sorted(draw(st.permutations(range(6)))[:k])
    s = point_velocity_matrix(r_e)
    choices = [cols for cols in itertools.combinations(range(6), k)
               if abs(np.linalg.det(s[np.ix_(rows, cols)])) > 1e-3]
    cols = draw(st.sampled_from(choices))  # never empty: the identity columns (cols = rows) are always regular
    return tuple(j in cols for j in range(6)), tuple(i in rows for i in range(6)), r_e


@given(realizable())
def test_sh_and_shu_are_s_sliced_by_the_masks(case):
    ha, he, r_e = case
    s = point_velocity_matrix(r_e)
    a = Actuation(ha, he, r_e)  # realizable: construction must succeed
    rows = [i for i in range(6) if he[i]]
    np.testing.assert_array_equal(a.sh, s[rows][:, [j for j in range(6) if ha[j]]])
    np.testing.assert_array_equal(a.shu, s[rows][:, [j for j in range(6) if not ha[j]]])
    assert a.hu == tuple(not x for x in ha)
    assert a.verdict().startswith("realizable")


#: a coordinate of E a scenario may give: 0, or 1e-15 <= |x| (the reader's and the constructor's magnitude rule)
COORDINATE = st.one_of(st.just(0.0), st.floats(-2, 2, allow_nan=False).filter(lambda v: abs(v) >= 1e-15))


@given(masks, masks, st.tuples(*[COORDINATE] * 3))
def test_refused_exactly_when_counts_differ_or_sh_is_singular(ha, he, r_e):
    """Independent truth: the rank of S sliced by the masks, computed here."""
    s = point_velocity_matrix(r_e)
    rows, cols = [i for i in range(6) if he[i]], [j for j in range(6) if ha[j]]
    ok = bool(rows) and len(rows) == len(cols) and np.linalg.matrix_rank(s[np.ix_(rows, cols)]) == len(rows)
    if ok:
        Actuation(tuple(ha), tuple(he), r_e)
    else:
        with pytest.raises(NotRealizableError):
            Actuation(tuple(ha), tuple(he), r_e)


def test_exercise3_sh_is_the_errata_matrix():
    ex = 0.5
    a = Actuation.from_names("u q r", "x y z", (ex, 0, 0))
    np.testing.assert_array_equal(a.sh, [[1, 0, 0], [0, 0, ex], [0, -ex, 0]])
    assert np.linalg.det(a.sh) == pytest.approx(ex**2)
    # The lecture's selection vectors (eq. 12) in 0/1 form name the same masks.
    assert a.ha == parse_mask([1, 0, 0, 0, 1, 1], "uvwpqr", "k")


def test_four_thruster_with_e_at_the_cg_is_not_realizable():
    with pytest.raises(NotRealizableError, match=r"not realizable: x, y, z of E cannot be controlled with u, q, r "
                       r"when E is at the CG: Sh is singular \(det = 0, rank 1 of 3\)"):
        Actuation.from_names("u q r", "x y z", (0, 0, 0))


def test_counts_must_match():
    with pytest.raises(NotRealizableError, match="4 actuated velocities .* but 3 controlled outputs"):
        Actuation.from_names("u v q r", "x y z", (0.5, 0, 0))


@pytest.mark.parametrize("bad, text", [(["u", "s"], "unknown degree of freedom 's'"),
                                       (["u", "u"], "listed twice"),
                                       ([1, 0, 1], "six 0/1 flags")])
def test_bad_masks_are_named(bad, text):
    with pytest.raises(ConfigError, match=text):
        parse_mask(bad, ("u", "v", "w", "p", "q", "r"), "vehicle.actuated")


def test_block_complete():
    assert Actuation.from_names("u q r", "x y z", (0.5, 0, 0)).block_complete
    assert not Actuation.from_names("u v w r", "x y z psi", (0.5, 0, 0)).block_complete
