"""Values that are valid TOML or JSON but no number or text this tool can use, and names Matplotlib misreads.

Found by a hostile-input review: each ended in an internal error (exit 1, a crash log) instead of one line
naming the file and the key (exit 2), or, for a ``$`` in a scenario's name, after the data were written.
"""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest

from auvtrack.errors import ConfigError
from auvtrack.rules import plain_values
from auvtrack.scenario.reader import builtin_text
from auvtrack.sweeps import parse_sweep
from clitools import cli

BIG = 10**400  # TOML and JSON allow integers of any length; the largest float is about 1.8e308
SMALL = """\
[vehicle]
actuated = ["u", "v", "w"]
controlled = ["x", "y", "z"]
[controller]
gain = 1.0
[reference]
path = "circle"
omega = 0.1
radius = {radius}
[simulation]
t_final = 2.0
"""


def _one_line(done, *parts: str) -> str:
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "internal error" not in lines[0] and all(p in lines[0] for p in parts), done.stderr
    return lines[0]


def test_plain_values_names_the_full_dotted_key_of_a_huge_integer_or_a_lone_surrogate():
    doc = {"sweep": {"vary": {"controller.gain": [1, BIG]}}, "a": [{"b": "\ud800"}]}
    with pytest.raises(ConfigError, match=r'^sweep\.vary\."controller\.gain"\[1\]: an integer of 401 digits'):
        plain_values(doc)
    with pytest.raises(ConfigError, match=r"^a\[0\]\.b: not text: a lone surrogate '\\ud800' at character 0"):
        plain_values({"a": [{"b": "ok \ud800"[3:]}]})
    ok = {"x": [1, 2.5, 10**300, -(2**1000), True, "text", None], "y": {"z": "é"}}
    assert plain_values(ok) is ok  # a float's range, booleans and any text are fine


def test_a_huge_integer_in_a_scenario_or_a_sweep_file_is_one_line_naming_the_key(tmp_path):
    scenario = tmp_path / "big.toml"
    scenario.write_text(SMALL.format(radius=BIG))
    for command in ("check", "run"):
        _one_line(cli(command, scenario, "--out", tmp_path / "o") if command == "run" else cli(command, scenario),
                  f"error: {scenario}: reference.radius: an integer of 401 digits")
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(SMALL.format(radius=2.0) + f'[sweep.vary]\n"controller.gain" = {{normal = [1.0, {BIG}]}}\n')
    _one_line(cli("sweep", sweep, "--out", tmp_path / "s"), f"error: {sweep}: "
              'sweep.vary."controller.gain".normal[1]: an integer of 401 digits')
    assert not (tmp_path / "o").exists() and not (tmp_path / "s").exists()


@pytest.fixture
def saved(tmp_path):
    folder = tmp_path / "run"
    assert cli("run", "exercise3", "--t-final", "2", "--no-video", "--out", folder).returncode == 0
    return folder


@pytest.mark.parametrize(("key", "value", "said"), [("t_end", BIG, "t_end: an integer of 401 digits"),
                                                    ("message", "\ud800", "message: not text: a lone surrogate"),
                                                    ("scenario", "a\udfffb", "scenario: not text")])
def test_a_saved_summary_with_a_huge_integer_or_a_lone_surrogate_is_one_line_for_every_command(saved, key, value,
                                                                                                said):
    summary = json.loads((saved / "summary.json").read_text())
    summary[key] = value
    (saved / "summary.json").write_text(json.dumps(summary))  # json escapes the surrogate as \udfff
    before = {p.name: p.read_bytes() for p in saved.iterdir()}
    for command in ("plot", "report", "export", "animate"):
        _one_line(cli(command, saved), f"{saved / 'summary.json'}: cannot read the saved run: {said}")
    assert {p.name: p.read_bytes() for p in saved.iterdir()} == before  # nothing written, nothing lost


def test_a_dollar_sign_pair_in_a_scenarios_name_is_drawn_as_written(tmp_path):
    """Matplotlib reads text between two $ as maths: 'm$$' made every title fail to parse."""
    source = tmp_path / "m$x^$.toml"
    source.write_text(builtin_text("exercise3"))
    done = cli("run", source, "--t-final", "20", "--video", "gif", "--out", tmp_path / "o")
    assert done.returncode == 0 and "internal error" not in done.stderr, done.stderr
    assert {"trajectory.png", "errors.png", "velocities.png", "report.html", "animation.gif"} <= {
        p.name for p in (tmp_path / "o").iterdir()}
    sweep = tmp_path / "s$$.toml"
    sweep.write_text(builtin_text("exercise3").replace("t_final = 200.0", "t_final = 5.0")
                     + '\n[sweep.vary]\n"controller.gain" = [5.0, 6.0]\n')
    done = cli("sweep", sweep, "--out", tmp_path / "s")
    assert done.returncode == 0 and (tmp_path / "s" / "sweep.png").is_file(), done.stderr


def test_a_normal_spread_of_minus_nought_is_a_spread_of_nought():
    """sd = -0.0 passed the sd < 0 rule, then NumPy refused it ('scale < 0'): an internal error."""
    text = builtin_text("exercise3") + ('\n[sweep]\nruns = 3\n[sweep.vary]\n'
                                        '"controller.gain" = {normal = [5.0, -0.0]}\n'
                                        '"initial.position" = {normal = [[-0.5, 0.0, 0.0], [0.1, -0.0, 0.1]]}\n')
    spec = parse_sweep(tomllib.loads(text), "minus-nought")
    rng = np.random.default_rng(0)
    for vary in spec.vary:
        value = vary.draw(rng)
        if vary.key == "controller.gain":
            assert value == 5.0
        else:
            assert value[1] == 0.0 and value[0] != -0.5


def test_the_oceans_constructors_refuse_what_a_file_refuses():
    """ChangingCurrent(speed_rate=1e300) built in Python was accepted and its run's sub-steps never ended; a
    file's gauss-markov time_constant = 1e300 made check end in an internal error (a spline of non-finite rates)."""
    from auvtrack.ocean.changes import ChangingCurrent
    from auvtrack.ocean.gauss_markov import GaussMarkovCurrent

    for kwargs, key in ((dict(speed_target=0.65, speed_rate=1e300, speed_time=0.0), "current.speed_rate"),
                        (dict(direction_target=160.0, direction_rate=0.1, direction_time=1e300),
                         "current.direction_time")):
        with pytest.raises(ConfigError, match=rf"^{key}: 1e\+300 is out of range"):
            ChangingCurrent(0.5, 150.0, **kwargs)
    with pytest.raises(ConfigError, match=r"^current\.speed: 1e-20 is out of range"):
        ChangingCurrent(1e-20, 150.0)
    with pytest.raises(ConfigError, match=r"^current\.time_constant: 1e\+300 is out of range"):
        GaussMarkovCurrent([0.1, 0.0, 0.0], 0.05, 1e300, 100.0, seed=1)


def test_a_gauss_markov_time_constant_beyond_any_scenario_is_one_line(tmp_path):
    path = tmp_path / "gm.toml"
    path.write_text(SMALL.format(radius=2.0) + '[current]\nkind = "gauss-markov"\nmean = [0.1, 0.0, 0.0]\n'
                    "sigma = 0.05\ntime_constant = 1e300\nseed = 1\n")
    _one_line(cli("check", path), f"error: {path}: current.time_constant: 1e+300 is out of range")


def test_an_integer_of_more_digits_than_python_converts_is_malformed_toml_not_an_internal_error(tmp_path):
    """tomllib raised Python's ValueError for over 4300 digits ('Exceeds the limit'), not TOMLDecodeError."""
    path = tmp_path / "huge.toml"
    path.write_text(SMALL.format(radius="1" + "0" * 5000))
    _one_line(cli("check", path), f"error: {path}: malformed TOML: Exceeds the limit (4300 digits)")


def test_plain_values_walks_a_deep_document_and_names_the_first_value_at_fault():
    deep: list = []
    inner = deep
    for _ in range(5000):  # deeper than Python's recursion limit
        inner.append([])
        inner = inner[0]
    assert plain_values(deep) is deep
    with pytest.raises(ConfigError, match=r"^a\[1\]: an integer of 401 digits"):
        plain_values({"a": [1, BIG, "\ud800"], "b": BIG})
    with pytest.raises(ConfigError, match=r"^x: an integer of about 6001 digits"):
        plain_values({"x": 10**6000})
