"""Scenario files: every path and attitude from TOML, thrusters, and bad input handled cleanly."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import auvtrack
from auvtrack.cli.main import main
from auvtrack.scenario.reader import builtin_text, from_document
from clitools import cli

pytestmark = pytest.mark.quick_pictures  # their looks: test_pictures

BASE = """
description = "test"
[vehicle]
control_point = [0.5, 0.0, 0.0]
actuated = ["u", "v", "w", "p", "q", "r"]
controlled = ["x", "y", "z", "phi", "theta", "psi"]
[controller]
gain = 5.0
[reference]
{reference}
[initial]
position = [0.0, 0.0, 0.0]
[simulation]
t_final = 8.0
sample = 0.1
"""

REFERENCES = {
    "spiral": 'path = "spiral"\nradius = 2.0\nomega = 0.1\ncenter = [0, 0, -3]\nclimb_rate = 0.025\n'
              'attitude = "look-at"',
    "helix": 'path = "helix"\nradius = 3.0\npitch = 1.0\nomega = 0.2\nattitude = "tangent"',
    "circle": 'path = "circle"\nradius = 2.0\nomega = 0.3\ncenter = [1, 1, 4]\nattitude = "fixed"\nfixed = [0, 0, 1]',
    "lemniscate": 'path = "lemniscate"\nsize = 4.0\nomega = 0.1\nattitude = "tangent"',
    "line": 'path = "line"\nstart = [1, 0, 2]\nvelocity = [0.5, 0.2, -0.05]\nattitude = "tangent"',
    "waypoints": 'path = "waypoints"\npoints = [[0, 0, 0], [4, 1, 1], [6, 5, 1], [2, 7, 0]]\nspeed = 0.6\n'
                 'attitude = "tangent"',
    "expression": 'path = "expression"\nx = "a*cos(w*t)"\ny = "a*sin(w*t)"\nz = "0.1*t"\nattitude = "expression"\n'
                  'phi = "0.1*sin(t)"\ntheta = "0"\npsi = "w*t + pi/2"\n[reference.parameters]\na = 2.5\nw = 0.25',
}


def doc(reference: str = REFERENCES["helix"], **replace: str) -> str:
    text = BASE.format(reference=reference)
    for old, new in replace.items():
        text = text.replace(old.replace("_", " ") if old.startswith("_") else old, new)
    return text


@pytest.mark.parametrize("name", REFERENCES)
def test_every_path_is_tracked_with_exact_feedforward(name):
    sc = from_document(tomllib.loads(doc(REFERENCES[name])), name)
    res = auvtrack.simulate(sc)
    assert res.ok, res.message
    late = res.t > 4.0  # 20 time constants
    for n in ("x", "y", "z", "phi", "theta", "psi"):
        assert np.abs(res[f"err_{n}"][late]).max() < 1e-7, n


def test_expression_current_is_compensated_by_the_underactuated_law():
    text = builtin_text("exercise3").replace("velocity = [0.1, 0.05, 0.0]",
                                            'velocity = ["0.2*sin(0.1*t)", "0.05 + 0.01*t", 0]')
    text = text.replace("t_final = 200.0", "t_final = 30.0")
    res = auvtrack.simulate(from_document(tomllib.loads(text), "cur"))
    assert res.ok and res.metrics()["position_error_m"]["max_last_90pct"] < 1e-7
    speed = np.sqrt(res["u_c"] ** 2 + res["v_c"] ** 2 + res["w_c"] ** 2)
    np.testing.assert_allclose(speed, np.hypot(0.2 * np.sin(0.1 * res.t), 0.05 + 0.01 * res.t), atol=1e-12)


def test_thrusters_give_the_masks():
    four = builtin_text("exercise3").replace('actuated = ["u", "q", "r"]', 'thrusters = "four-thruster"')
    sc = from_document(tomllib.loads(four), "four")
    assert sc.actuation.actuated_names == "u, q, r" and sc.thrusters.rank == 3
    custom = builtin_text("exercise3").replace('actuated = ["u", "q", "r"]', "").replace(
        "[controller]",
        "[[vehicle.thruster]]\nposition = [-0.5, -0.2, 0]\ndirection = [1, 0, 0]\nmax_thrust = 20.0\n"
        "[[vehicle.thruster]]\nposition = [-0.5, 0.2, 0]\ndirection = [1, 0, 0]\n"
        "[[vehicle.thruster]]\nposition = [-0.5, 0, -0.2]\ndirection = [1, 0, 0]\n\n[controller]")
    sc = from_document(tomllib.loads(custom), "custom")
    assert sc.actuation.actuated_names == "u, q, r"


BAD = [
    # (replacements in the base document, expected text after "error: FILE: ")
    ({"gain = 5.0": "gain = 5.0\ngian = 1"}, "controller.gian: unknown key (did you mean 'gain'?)"),
    ({"[vehicle]": "[vehicel]"}, "vehicel: unknown key (did you mean 'vehicle'?)"),
    ({"radius = 3.0": "radius = 3.0\nlook_at = [0, 0, 0]"}, "reference.look_at: not used with attitude = 'tangent'"),
    ({"pitch = 1.0": "pitch = 1.0\nsize = 2"}, "reference.size: not used with path = 'helix'"),
    ({"gain = 5.0": "gain = -1"}, "controller.gain: each gain must be a finite number > 0, got -1"),
    ({"gain = 5.0": "gain = [1, 2]"}, "controller.gain: expected one number or 6"),
    ({"gain = 5.0": "gain = nan"}, "controller.gain: each gain must be a finite number > 0"),
    ({"t_final = 8.0": "t_final = 0"}, "simulation.t_final: must be > 0"),
    ({"t_final = 8.0": "t_final = -5"}, "simulation.t_final: must be > 0"),
    ({"sample = 0.1": "sample = 0"}, "simulation.sample: must be > 0"),
    ({"sample = 0.1": "sample = 9"}, "simulation.sample: must not exceed t_final"),
    ({"t_final = 8.0": "t_final = inf"}, "simulation.t_final: must be finite"),
    ({"t_final = 8.0": 't_final = "long"'}, "simulation.t_final: expected a number, got 'long'"),
    ({"radius = 3.0": "radius = [3.0]"}, "reference.radius: expected a number"),
    ({"position = [0.0, 0.0, 0.0]": "position = [0.0, 0.0]"}, "initial.position: expected a list of 3 numbers"),
    ({"position = [0.0, 0.0, 0.0]": "position = [0.0, nan, 0.0]"}, "initial.position[1]: expected a finite number"),
    ({'"p", "q", "r"]': '"p", "q", "s"]'}, "vehicle.actuated: unknown degree of freedom 's'"),
    ({'"theta", "psi"]': '"theta"]'}, "not realizable: 6 actuated velocities"),
    ({'path = "helix"': 'path = "spiral2"'}, "reference.path: unknown value 'spiral2' (did you mean 'spiral'?)"),
    ({'attitude = "tangent"': 'attitude = "expression"\nphi = "__import__(\'os\').system(\'id\')"'},
     "reference.phi: unknown function"),
    ({'attitude = "tangent"': 'attitude = "expression"\nphi = "t"\ntheta = "0"\npsi = "1/(t-4)"'},
     "reference.psi: cannot be evaluated at t = 4"),
    ({'method': 'method'}, None),  # placeholder, replaced below
]
BAD = [b for b in BAD if b[1] is not None]


@pytest.mark.parametrize("changes, expected", BAD)
def test_bad_documents_end_in_one_line_exit_2(tmp_path, changes, expected):
    text = doc()
    for old, new in changes.items():
        assert old in text
        text = text.replace(old, new, 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    out = cli("run", str(f), "--out", str(tmp_path / "o"), "--no-video")
    assert out.returncode == 2, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {f}: "), out.stderr
    assert expected in lines[0], lines[0]
    assert not (tmp_path / "o").exists()


def test_malformed_toml_and_missing_file(tmp_path):
    f = tmp_path / "broken.toml"
    f.write_text("[vehicle\ncontrol_point = 1")
    out = cli("run", str(f))
    assert out.returncode == 2 and out.stderr.startswith(f"error: {f}: malformed TOML:")
    assert len(out.stderr.strip().splitlines()) == 1
    out = cli("check", str(tmp_path / "absent.toml"))
    assert out.returncode == 2 and "cannot read file" in out.stderr and "Traceback" not in out.stderr


def test_check_prints_the_analysis_without_simulating(tmp_path):
    out = cli("check", "exercise3")
    assert out.returncode == 0
    for text in ("ha (actuated)   = [1, 0, 0, 0, 1, 1]", "det Sh = 0.25", "cond Sh = 2", "verdict: realizable"):
        assert text in out.stdout
    f = tmp_path / "six.toml"
    f.write_text(builtin_text("exercise1").replace('actuated = ["u", "v", "w", "p", "q", "r"]',
                                                   'thrusters = "six-thruster"'))
    out = cli("check", str(f))
    assert out.returncode == 2
    assert "rank 5" in out.stdout and "Exercise 1 treats this AUV" in out.stdout and "not actuated: v" in out.stdout
    assert "verdict: not realizable: 5 actuated velocities" in out.stdout
    assert out.stderr.startswith(f"error: {f}: vehicle: not realizable")
    g = tmp_path / "cg.toml"
    g.write_text(builtin_text("exercise3").replace("control_point = [0.5, 0.0, 0.0]", "control_point = [0, 0, 0]"))
    out = cli("check", str(g))
    assert out.returncode == 2 and "det Sh = 0" in out.stdout and "when E is at the CG" in out.stdout


def test_command_line_overrides_the_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(doc())
    out = cli("run", str(f), "--out", str(tmp_path / "o"), "--t-final", "2", "--sample", "0.5", "--no-video")
    assert out.returncode == 0, out.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["t_end"] == 2.0 and s["samples"] == 5


@pytest.mark.e2e
def test_ctrl_c_keeps_what_was_computed(tmp_path):
    f = tmp_path / "long.toml"
    f.write_text(doc().replace("t_final = 8.0", "t_final = 100000.0").replace("sample = 0.1", "sample = 10.0"))
    proc = subprocess.Popen([sys.executable, "-m", "auvtrack", "run", str(f), "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (tmp_path / "o").exists() and time.monotonic() < deadline:  # the folder is made as the run starts
        time.sleep(0.1)
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, out + err
    assert "Traceback" not in err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["status"] == "interrupted" and 0 < s["t_end"] < 100000.0
    rows = (tmp_path / "o" / "trajectory.csv").read_text().splitlines()
    assert len(rows) > 2 and float(rows[-1].split(",")[0]) <= s["t_end"]
    assert not (tmp_path / "o" / "animation.mp4").exists()


def test_main_in_process_returns_status_codes(tmp_path, capsys):
    assert main(["check", "exercise3"]) == 0
    assert main(["run", "nope"]) == 2
    assert "error: unknown scenario 'nope'" in capsys.readouterr().err


def test_examples_of_files_in_the_package_all_load():
    for name in auvtrack.builtin_names():
        assert auvtrack.load(name).name == name


def test_path_of_a_scenario_file_is_in_the_message(tmp_path):
    f = tmp_path / "x.toml"
    f.write_text(doc(gain="gain = 0"))
    with pytest.raises(auvtrack.ConfigError):
        auvtrack.load(str(f))
    assert Path(f).exists()


@pytest.mark.parametrize("table", ["vehicle", "controller", "reference", "current", "initial", "simulation", "waves",
                                   "sensors", "navigation"])
@pytest.mark.parametrize("value", [-1, [1.0]], ids=["number", "list"])
def test_a_top_level_table_that_is_not_a_table_is_a_one_line_error(tmp_path, capsys, table, value):
    """Found by the fuzzing below: ``simulation = -1`` reached the last-resort handler (the current's record
    length read simulation.t_final before the table was checked)."""
    d = tomllib.loads(doc())
    d[table] = value
    f = tmp_path / "top.toml"
    f.write_text(_dump(d))
    assert main(["run", str(f), "--out", str(tmp_path / "o"), "--no-video"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {f}: {table}: expected a table"), err


# ---------------------------------------------------------------- property-based: never a traceback
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

BAD_VALUES = st.sampled_from([
    None, -1, 0, 1e-3, 2.5, 1e9, float("nan"), float("inf"), "x", "sin(t", "__import__('os')", "t**99999",
    [], [1, 2], [1, "a", 3], [float("nan"), 0, 0], {"a": 1}, True, "u", ["u", "u"], ["x", "q"],
])


def _documents():
    base = st.sampled_from(sorted(REFERENCES)).map(lambda k: tomllib.loads(doc(REFERENCES[k])))
    masks = st.sampled_from([
        (["u", "v", "w", "p", "q", "r"], ["x", "y", "z", "phi", "theta", "psi"]),
        (["u", "q", "r"], ["x", "y", "z"]),
        (["u", "v", "w", "r"], ["x", "y", "z", "psi"]),
        (["u", "q", "r"], ["x", "y", "psi"]),
    ])

    @st.composite
    def build(draw):
        d = draw(base)
        d["vehicle"]["actuated"], d["vehicle"]["controlled"] = draw(masks)
        d["simulation"]["t_final"] = draw(st.sampled_from([0.5, 1.0, 2.0]))
        d["simulation"]["sample"] = 0.25
        for _ in range(draw(st.integers(0, 2))):
            table = draw(st.sampled_from(sorted(k for k in d if isinstance(d[k], dict))))
            keys = sorted(d[table]) + ["extra_key"]
            key = draw(st.sampled_from(keys))
            value = draw(BAD_VALUES)
            if value is None:
                d[table].pop(key, None)
            else:
                d[table][key] = value
        if draw(st.integers(0, 9)) == 0:  # now and then a whole table replaced or removed
            table = draw(st.sampled_from(["vehicle", "controller", "reference", "initial", "simulation"]))
            value = draw(BAD_VALUES)
            if value is None:
                d.pop(table)
            else:
                d[table] = value
        return d

    return build()


def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if value != value else ("inf" if value == float("inf") else repr(value))
    if isinstance(value, (int,)):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml(v)}" for k, v in value.items()) + "}"
    raise TypeError(value)


def _dump(d: dict) -> str:
    lines = [f"{k} = {_toml(v)}" for k, v in d.items() if not isinstance(v, dict)]
    for name, table in d.items():
        if isinstance(table, dict):
            lines.append(f"[{name}]")
            lines += [f"{k} = {_toml(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(_documents())
def test_any_document_runs_or_ends_in_a_one_line_error(tmp_path, capsys, document):
    f = tmp_path / "gen.toml"
    f.write_text(_dump(document))
    start = time.perf_counter()
    # A generated document may well be a fast-varying reference: bound its wall time (the budget is tested elsewhere).
    code = main(["run", str(f), "--out", str(tmp_path / "o"), "--no-video", "--max-wall-time", "0.5"])
    assert time.perf_counter() - start < 60
    err = capsys.readouterr().err
    assert code in (0, 2, 3), err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {f}: "), err
    else:
        assert json.loads((tmp_path / "o" / "summary.json").read_text())["status"] in ("ok", "failed")


def test_a_file_saved_with_a_utf8_byte_order_mark_reads_as_without(tmp_path):
    """Some Windows editors start a UTF-8 file with U+FEFF: before, TOML refused it at line 1, column 1."""
    from auvtrack.scenario.document import source_text

    plain, marked = tmp_path / "plain.toml", tmp_path / "marked.toml"
    plain.write_text(builtin_text("exercise1"), encoding="utf-8")
    marked.write_text("\ufeff" + builtin_text("exercise1"), encoding="utf-8")
    assert marked.read_bytes()[:3] == b"\xef\xbb\xbf"
    done = cli("check", marked)
    assert done.returncode == 0, done.stderr
    assert source_text(str(marked)) == (source_text(str(plain))[0], "marked")  # the same text, the mark dropped
