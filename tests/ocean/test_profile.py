"""Depth profile: exact at the nodes, C1, shape preserving, held beyond the ends, bad tables refused."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from auvtrack.errors import ConfigError
from auvtrack.ocean.field import WaterField
from auvtrack.ocean.profile import DepthProfile

from .helpers import fd_space

DEPTHS = [0.0, 2.0, 5.0, 10.0, 30.0]
VELOCITIES = [[0.30, 0.00, 0.00], [0.28, 0.05, 0.01], [0.20, 0.08, 0.00], [0.05, 0.02, -0.01], [0.0, 0.0, 0.0]]


@pytest.fixture(params=["pchip", "flat"])
def profile(request):
    return DepthProfile(DEPTHS, VELOCITIES, ends=request.param)


def test_is_a_water_field_whose_mean_is_itself(profile):
    assert isinstance(profile, WaterField)
    assert profile.mean is profile
    d = profile.describe()
    assert d["kind"] == "profile" and d["depths"] == DEPTHS and d["velocities"] == VELOCITIES


def test_exact_at_the_nodes(profile):
    for z, v in zip(DEPTHS, VELOCITIES):
        assert profile.velocity(0.0, (0.0, 0.0, z)) == tuple(v)


def test_matches_scipy_pchip_between_the_nodes():
    """The float evaluation (binary search, Horner) against SciPy's own PchipInterpolator."""
    prof = DepthProfile(DEPTHS, VELOCITIES)
    z = np.random.default_rng(0).uniform(0.0, 30.0, 500)
    ref = PchipInterpolator(DEPTHS, VELOCITIES)
    dref = ref.derivative()
    for zi in z:
        v, s = prof.velocity_slope(zi)
        np.testing.assert_allclose(v, ref(zi), rtol=0, atol=1e-14)
        np.testing.assert_allclose(s, dref(zi), rtol=0, atol=1e-13)


def test_gradient_is_the_derivative_and_continuous(profile):
    """Jacobian vs central differences (only the z column is non-zero); slopes equal either side of a node."""
    rng = np.random.default_rng(1)
    for z in rng.uniform(0.01, 29.99, 200):
        if min(abs(z - d) for d in DEPTHS) < 1e-3:
            continue
        rate, jac = profile.gradient(3.0, (5.0, -2.0, z))
        assert rate == (0.0, 0.0, 0.0)
        np.testing.assert_allclose(np.array(jac), fd_space(profile, 3.0, (5.0, -2.0, z), 1e-6), atol=2e-9)
    for z in DEPTHS[1:-1]:
        left = np.array(profile.velocity_slope(z - 1e-9)[1])
        right = np.array(profile.velocity_slope(z + 1e-9)[1])
        np.testing.assert_allclose(left, right, atol=1e-7)


def test_held_beyond_the_ends(profile):
    for z in (-5.0, -1e-9, 30.0, 31.0, 1e4):
        end = VELOCITIES[0] if z < 0 else VELOCITIES[-1]
        assert profile.velocity(0.0, (0.0, 0.0, z)) == tuple(end)
        assert profile.gradient(0.0, (0.0, 0.0, z))[1] == ((0.0,) * 3,) * 3


def test_flat_ends_make_the_slope_vanish_at_the_end_nodes():
    flat = DepthProfile(DEPTHS, VELOCITIES, ends="flat")
    np.testing.assert_allclose(flat.velocity_slope(1e-9)[1], 0.0, atol=1e-8)
    np.testing.assert_allclose(flat.velocity_slope(30.0 - 1e-9)[1], 0.0, atol=1e-8)
    plain = DepthProfile(DEPTHS, VELOCITIES)
    assert abs(plain.velocity_slope(1e-9)[1][0]) > 1e-3  # PCHIP's own end slope: the jump the note describes


def test_shape_preserving_no_overshoot():
    """Monotone data stay monotone and within their range (the sheared current of issue 20)."""
    prof = DepthProfile([0.0, 1.0, 2.0, 10.0], [[0.3, 0, 0], [0.29, 0, 0], [0.1, 0, 0], [0.05, 0, 0]])
    u = np.array([prof.velocity(0.0, (0, 0, z))[0] for z in np.linspace(-1, 11, 2001)])
    assert np.all(np.diff(u) <= 1e-15)
    assert u.max() <= 0.3 and u.min() >= 0.05


def test_a_single_node_is_a_constant():
    prof = DepthProfile([4.0], [[0.1, -0.2, 0.0]])
    for z in (-3.0, 4.0, 50.0):
        assert prof.velocity(1.0, (0, 0, z)) == (0.1, -0.2, 0.0)
        assert prof.gradient(1.0, (0, 0, z))[1] == ((0.0,) * 3,) * 3


def test_two_nodes_are_linear_between():
    prof = DepthProfile([0.0, 10.0], [[0.3, 0, 0], [0.05, 0, 0]])
    assert prof.velocity(0, (0, 0, 4.0))[0] == pytest.approx(0.3 - 0.025 * 4.0, abs=1e-15)


def test_csv_file(tmp_path):
    f = tmp_path / "profile.csv"
    lines = ["# a sheared current", "z,vx,vy,vz"] + [
        ",".join(str(c) for c in [z, *v]) for z, v in zip(DEPTHS, VELOCITIES)
    ]
    f.write_text("\n".join(lines) + "\n\n")
    prof = DepthProfile(file=f)
    assert prof.describe()["file"] == str(f)
    for z, v in zip(DEPTHS, VELOCITIES):
        assert prof.velocity(0.0, (0, 0, z)) == tuple(v)


@pytest.mark.parametrize(
    ("depths", "velocities", "key", "words"),
    [
        ([0.0, 5.0, 3.0], [[0, 0, 0]] * 3, "current.depths", "strictly increasing"),
        ([0.0, 5.0, 5.0], [[0, 0, 0]] * 3, "current.depths", "strictly increasing"),
        ([0.0, float("nan"), 3.0], [[0, 0, 0]] * 3, "current.depths", "not a finite number"),
        ([0.0, float("inf")], [[0, 0, 0]] * 2, "current.depths", "not a finite number"),
        ([0.0, 5.0], [[0, 0, 0], [0, float("nan"), 0]], "current.velocities", "not finite"),
        ([0.0, 5.0, 6.0], [[0, 0, 0]] * 2, "current.velocities", "lengths differ"),
        ([0.0, 5.0], [[0, 0], [0, 0]], "current.velocities", "[vx, vy, vz]"),
        (["a", "b"], [[0, 0, 0]] * 2, "current.depths", "numbers"),
        ([0.0, 1.0], [["x", 0, 0], [0, 0, 0]], "current.velocities", "[vx, vy, vz]"),
        ([], [], "current.depths", "at least one"),
        ([[0.0, 1.0]], [[0, 0, 0]], "current.depths", "flat list"),
        ([0.0, 1e12], [[0, 0, 0]] * 2, "current.depths[1]", "out of range"),  # every number within 1e9
    ],
)
def test_bad_tables_are_refused_naming_the_key(depths, velocities, key, words):
    with pytest.raises(ConfigError) as err:
        DepthProfile(depths, velocities)
    assert err.value.key == key
    assert words in err.value.message


def test_the_key_prefix_is_the_callers():
    with pytest.raises(ConfigError) as err:
        DepthProfile([1.0, 0.0], [[0, 0, 0]] * 2, key="current[1]")
    assert err.value.key == "current[1].depths"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("z,vx,vy,vz\n0,0.1,0,0\n5,abc,0,0\n", "line 3: vx = 'abc' is not a number"),
        ("0,0.1,0,0\n5,0.2,0\n", "line 2: expected 4 columns"),
        ("0,0.1,0,0\n5,0.2,0,0\n3,0,0,0\n", "strictly increasing"),
        ("0,0.1,0,0\nnan,0.2,0,0\n", "not a finite number"),
        ("z,vx,vy,vz\n", "no rows"),
        ("", "no rows"),
    ],
)
def test_bad_files_are_refused_naming_the_key_and_file(tmp_path, text, words):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ConfigError) as err:
        DepthProfile(file=f)
    assert err.value.key == "current.file"
    assert words in err.value.message and str(f) in err.value.message


def test_a_missing_or_unreadable_file_is_refused(tmp_path):
    with pytest.raises(ConfigError) as err:
        DepthProfile(file=tmp_path / "nope.csv")
    assert err.value.key == "current.file" and "does not exist" in err.value.message and "nope.csv" in err.value.message
    with pytest.raises(ConfigError) as err:
        DepthProfile(file=tmp_path)  # a folder
    assert err.value.key == "current.file" and "it is a folder" in err.value.message
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ConfigError) as err:
        DepthProfile(file=binary)
    assert err.value.key == "current.file"


def test_table_and_file_together_or_neither_or_unknown_ends(tmp_path):
    with pytest.raises(ConfigError) as err:
        DepthProfile([0.0], [[0, 0, 0]], file=tmp_path / "x.csv")
    assert err.value.key == "current"
    with pytest.raises(ConfigError) as err:
        DepthProfile()
    assert err.value.key == "current"
    with pytest.raises(ConfigError) as err:
        DepthProfile([0.0], [[0, 0, 0]], ends="linear")
    assert err.value.key == "current.ends"


def test_a_fifo_a_device_or_a_huge_file_is_refused_at_once_without_reading_it(tmp_path):
    """Bounded work: a FIFO would block the reader for ever and /dev/zero would fill the memory (before, a
    profile file was read whole, whatever it was); a file past MAX_PROFILE_BYTES is refused by its size."""
    import os

    from auvtrack.ocean.profile import MAX_PROFILE_BYTES

    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    big = tmp_path / "big.csv"
    with open(big, "wb") as fh:
        fh.truncate(MAX_PROFILE_BYTES + 1)  # sparse: nothing written
    cases = [(fifo, "not a regular file"), ("/dev/zero", "not a regular file"), (big, f"{MAX_PROFILE_BYTES + 1} bytes")]
    for path, words in cases:
        with pytest.raises(ConfigError) as err:
            DepthProfile(file=path)
        assert err.value.key == "current.file" and words in err.value.message and str(path) in err.value.message
