"""Safe expressions: a whitelist over ast, translated to SymPy, derivatives exact."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvtrack.errors import ConfigError
from auvtrack.references.expressions import CompiledVector, parse

HOSTILE = [
    ("__import__('os').system('id')", "unknown function"),
    ("t.__class__", "not allowed"),
    ("(1).__class__.__bases__", "not allowed"),
    ("lambda: 1", "not allowed"),
    ("[x for x in (1, 2)]", "not allowed"),
    ("{x: 1 for x in t}", "not allowed"),
    ("2**99999999", "exponent too large"),
    ("9**9**9", "exponent too large"),
    ("t**(10**20)", "exponent too large"),
    ("100000000000000000000 * t", "number out of range"),
    ("x" * 100_000, "too long"),
    ("open('/etc/passwd')", "unknown function"),
    ("sin(t)(1)", "unknown function"),
    ("sin(x=t)", "keyword arguments"),
    ("t if t else 1", "not allowed"),
    ("'a' * 3", "only numbers"),
    ("t; 1", "invalid expression"),
    ("t and 1", "not allowed"),
    ("t[0]", "not allowed"),
    ("os", "unknown name"),
    ("1e400", "number out of range"),
    ("sin(" * 150 + "t" + ")" * 150, "nested too deeply"),
    ("t" + "+t" * 300, "nested too deeply"),
]


@pytest.mark.parametrize("text, reason", HOSTILE)
def test_hostile_inputs_are_refused_with_the_key_and_the_piece(text, reason):
    start = time.perf_counter()
    with pytest.raises(ConfigError) as info:
        parse(text, "reference.x", {"a": 1.0})
    assert time.perf_counter() - start < 2.0
    assert str(info.value).startswith("reference.x: ")
    assert reason in str(info.value)
    assert len(str(info.value)) < 300


def test_parentheses_alone_are_harmless():
    assert str(parse("(" * 200 + "t" + ")" * 200, "k")) == "t"


def test_the_offending_piece_is_named():
    with pytest.raises(ConfigError, match=r"unknown function .*: \"__import__\('os'\).system\""):
        parse("1 + __import__('os').system('id')", "reference.x")


def test_values_match_python_math_and_parameters_are_used():
    f = CompiledVector([parse("a*sin(w*t) + sqrt(abs(t - 3)) - atan2(t, 2)**2 + e**(-t) + pi", "k",
                              {"a": 2.0, "w": 0.5})], 0, ["k"])
    for t in (0.0, 1.3, 7.0):
        expected = 2 * math.sin(0.5 * t) + math.sqrt(abs(t - 3)) - math.atan2(t, 2) ** 2 + math.exp(-t) + math.pi
        assert f(t)[0] == pytest.approx(expected, rel=1e-14)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.1, 50.0))
def test_first_and_second_derivatives_match_finite_differences(t):
    exprs = [parse(s, "k") for s in ("3*cos(0.2*t) + t**2/50", "log(1 + t) * tanh(t/10)", "exp(-t/20)*sinh(0.01*t)")]
    f = CompiledVector(exprs, 2, ["k"] * 3)
    v = np.array(f(t))
    h = 1e-4
    fp, fm = np.array(f(t + h)), np.array(f(t - h))
    np.testing.assert_allclose(v[3:6], (fp[:3] - fm[:3]) / (2 * h), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(v[6:9], (fp[3:6] - fm[3:6]) / (2 * h), rtol=1e-6, atol=1e-9)


def test_arrays_and_scalars_agree():
    f = CompiledVector([parse("sin(t)", "k"), parse("2", "k")], 1, ["k", "k"])
    t = np.linspace(0, 3, 7)
    arrays = f(t)
    assert all(a.shape == (7,) for a in arrays)
    for i, ti in enumerate(t):
        np.testing.assert_allclose([a[i] for a in arrays], f(float(ti)))


def test_not_finite_is_refused_before_the_run():
    f = CompiledVector([parse("1/(t - 2)", "reference.x")], 0, ["reference.x"])
    with pytest.raises(ConfigError, match="reference.x: cannot be evaluated at t = 2"):
        f.check_finite([0.0, 2.0], ["reference.x"])
    g = CompiledVector([parse("exp(exp(t))", "reference.y")], 0, ["reference.y"])
    with pytest.raises(ConfigError, match="reference.y"):
        g.check_finite([0.0, 10.0], ["reference.y"])


def test_the_same_expressions_are_compiled_once_and_a_refusal_is_not_kept():
    """A scenario, a sweep's cases and a check build the same reference again: its derivatives and functions are
    made once per process; what is refused is refused again, naming the key of that call."""
    from auvtrack.references.expressions import T

    x = parse("2*sin(t) + t**2", "reference.x")
    first, again = CompiledVector([x], 2, ["reference.x"]), CompiledVector([x], 2, ["reference.x"])
    assert again._scalar is first._scalar and again(0.5) == first(0.5)
    assert again(0.5) == pytest.approx((2 * math.sin(0.5) + 0.25, 2 * math.cos(0.5) + 1.0, -2 * math.sin(0.5) + 2.0))
    import sympy as sp

    huge = sp.Add(*[sp.sin((k + 1) * T) * sp.exp(sp.cos(k * T)) for k in range(400)])  # its derivative: too large
    for key in ("reference.y", "reference.z"):
        with pytest.raises(ConfigError, match=rf"^{key}: expression too complex: with its derivative"):
            CompiledVector([huge], 2, [key])
