"""A generated corpus of hostile and broken inputs, run through the command line in-process.

Each input (files, output paths, expressions, magnitudes, saved runs, signals)
must end with exit status 0, 2, 3, 130 or 143; status 2 with exactly one line
``error: ...`` on stderr; never a traceback nor the last-resort handler (see
conftest.py); nothing outside the output folder changed; no temporary file left.
The durations are collected and printed at the end (``pytest -s``): a hang
guard is asserted, not a speed.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from auvtrack.cli.main import main
from auvtrack.results.folder import MARKER, OWN_FILES, RunFolder

OK_CODES = {0, 2, 3, 130, 143}
HANG = 30.0  #: s: a guard against hangs, not a speed requirement
TIMES: list[tuple[float, str, int]] = []

BASE = """\
description = "corpus"
[vehicle]
control_point = [0.5, 0.0, 0.0]
actuated = ["u", "v", "w", "p", "q", "r"]
controlled = ["x", "y", "z", "phi", "theta", "psi"]
[controller]
gain = 5.0
[reference]
{reference}
[simulation]
t_final = 2.0
sample = 0.25
"""
HELIX = 'path = "helix"\nradius = 3.0\npitch = 1.0\nomega = 0.2\nattitude = "tangent"'


def document(reference: str = HELIX, simulation: str = "", **replace: str) -> str:
    text = BASE.format(reference=reference) + simulation
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def expression_reference(x: str, y: str = "0.1*t", z: str = "0") -> str:
    return f'path = "expression"\nx = {json.dumps(x)}\ny = {json.dumps(y)}\nz = {json.dumps(z)}\nattitude = "fixed"'


# ------------------------------------------------------------------ the harness
def _snapshot(root: Path, skip: Path | None = None) -> dict:
    """Every entry under ``root`` (not following links), except the files auvtrack owns in ``skip``."""
    seen = {}
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            p = Path(folder) / name
            if skip is not None and (p == skip or p in skip.parents
                                     or (p.parent == skip and (name in OWN_FILES or name == MARKER))):
                continue
            st = p.lstat()
            seen[str(p.relative_to(root))] = (st.st_mode, st.st_size if not p.is_dir() else 0, st.st_mtime_ns
                                              if not p.is_dir() else 0)
    return seen


def _leftovers(root: Path) -> list[str]:
    return [str(p) for p in root.rglob("*") if ".tmp-" in p.name or ".old-" in p.name]


@pytest.fixture
def sandbox(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


class _Sketch:
    """Stands in for a Matplotlib figure where the drawing itself is not under test (it is slow)."""

    def savefig(self, path):
        Path(path).write_bytes(b"\x89PNG sketch")


@pytest.fixture
def sketches(monkeypatch):
    """Pictures and report replaced by tiny files: the corpus tests the boundary, test_pictures the drawing."""
    import auvtrack.views.plotting as plotting
    import auvtrack.views.report as report

    monkeypatch.setattr(plotting, "FIGURES", {name: (lambda result: _Sketch()) for name in plotting.FIGURES})
    monkeypatch.setattr(report, "write_report", lambda result, path: Path(path).write_text("<html></html>"))


def run(sandbox: Path, capsys, args: list[str], out: str | None = None, expect=None, label: str = "") -> int:
    """``main(args)`` with every property of the corpus checked; returns the exit status."""
    out_path = (sandbox / out).resolve() if out else None
    before = {None: _snapshot(sandbox), out_path: _snapshot(sandbox, out_path)}
    start = time.perf_counter()
    try:
        code = main(args)
    except SystemExit as exc:  # argparse
        code = exc.code
    elapsed = time.perf_counter() - start
    captured = capsys.readouterr()
    TIMES.append((elapsed, label or " ".join(args)[:100], code))
    if os.environ.get("CORPUS_VERBOSE"):
        print(f"{elapsed:6.2f} s  exit {code}  {TIMES[-1][1]}", file=sys.__stderr__)
    err = captured.err
    assert code in OK_CODES, err
    assert "Traceback" not in err and "internal error" not in err, err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert elapsed < HANG, (label, elapsed)
    kept = None if code == 2 else out_path  # a refusal changes nothing at all
    assert _snapshot(sandbox, kept) == before[kept], f"{label or args}: something outside the output changed"
    assert not _leftovers(sandbox)
    if expect is not None:
        assert code in (expect if isinstance(expect, tuple) else (expect,)), (code, err)
    return code


@pytest.fixture(scope="module", autouse=True)
def _report_times():
    import auvtrack.simulation.simulate  # noqa: F401
    import auvtrack.views.plotting  # noqa: F401  (imports are paid once, not by the first input)

    yield
    if TIMES:
        refusals = [t for t in TIMES if t[2] == 2]
        print(f"\ncorpus: {len(TIMES)} inputs; longest {max(TIMES)[0]:.2f} s ({max(TIMES)[1]})")
        if refusals:
            print(f"corpus: slowest refusal {max(refusals)[0]:.2f} s ({max(refusals)[1]})")


# ------------------------------------------------------------------ 1. output folders
def _user_folders(rng: random.Random, n: int):
    """Folders holding a user's files: random names, dotfiles, a .git folder, a scenario file."""
    for i in range(n):
        stems, suffixes = ["notes", ".hidden", "data", "run", "summary"], ["txt", "csv", "toml"]
        files = {f"{rng.choice(stems)}{i}.{rng.choice(suffixes)}": rng.randbytes(rng.randint(0, 64))
                 for _ in range(rng.randint(1, 3))}
        yield f"user{i}", files, rng.random() < 0.5


def test_output_folders_that_are_not_auvtrack_s_are_refused_or_only_gain_its_files(sandbox, sketches, capsys):
    rng = random.Random(7)
    (sandbox / "s.toml").write_text(document())
    forced = 0
    for name, files, with_git in _user_folders(rng, 8):
        folder = sandbox / name
        folder.mkdir()
        for f, data in files.items():
            (folder / f).write_bytes(data)
        if with_git:
            (folder / ".git").mkdir()
            (folder / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
        run(sandbox, capsys, ["run", "s.toml", "--out", name, "--no-video"], name, expect=2)
        if forced < 2:  # with --force: only auvtrack's files appear, the user's stay as they were
            forced += 1
            run(sandbox, capsys, ["run", "s.toml", "--out", name, "--no-video", "--force"], name, expect=0)
            assert all((folder / f).read_bytes() == data for f, data in files.items())
            assert (folder / "trajectory.csv").is_file() and (folder / MARKER).is_file()
    (sandbox / "afile").write_text("mine")
    (sandbox / "fifo").exists() or os.mkfifo(sandbox / "fifo")
    (sandbox / "own").mkdir()
    (sandbox / "own" / "report.html").mkdir()
    cwd = str(sandbox)
    for out in (".", "./", "..", "/", cwd, cwd + "/", "user0/..", "afile", "afile/sub", "fifo", "s.toml"):
        run(sandbox, capsys, ["run", "s.toml", "--out", out, "--no-video"], None, expect=2, label=f"--out {out}")
    run(sandbox, capsys, ["run", "s.toml", "--out", "own", "--no-video", "--force"], "own", expect=2)
    os.symlink(sandbox / "user5", sandbox / "link")
    run(sandbox, capsys, ["run", "s.toml", "--out", "link", "--no-video"], None, expect=2)


def test_a_folder_auvtrack_made_is_rewritten_and_keeps_the_user_s_additions(sandbox, sketches, capsys):
    (sandbox / "s.toml").write_text(document())
    run(sandbox, capsys, ["run", "s.toml", "--out", "r", "--no-video"], "r", expect=0)
    (sandbox / "r" / "my-notes.txt").write_text("mine")
    first = (sandbox / "r" / "trajectory.csv").read_text()
    run(sandbox, capsys, ["run", "s.toml", "--out", "r", "--no-video", "--t-final", "1"], "r", expect=0)
    assert (sandbox / "r" / "my-notes.txt").read_text() == "mine"
    assert (sandbox / "r" / "trajectory.csv").read_text() != first
    # A second command on the same folder while the first holds it is refused, nothing touched.
    with RunFolder(sandbox / "r"):
        run(sandbox, capsys, ["run", "s.toml", "--out", "r", "--no-video"], None, expect=2)
        run(sandbox, capsys, ["plot", "r"], None, expect=2)


@pytest.mark.e2e
def test_the_lock_lets_one_of_two_processes_win(sandbox):
    (sandbox / "s.toml").write_text(document())
    cmd = [sys.executable, "-m", "auvtrack", "run", "s.toml", "--out", "same", "--no-video"]
    procs = [subprocess.Popen(cmd, cwd=sandbox, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]
    codes = sorted(c for c, _ in results)
    assert codes in ([0, 0], [0, 2]), results  # sequential if one ended before the other began
    for code, err in results:
        assert "Traceback" not in err
        if code == 2:
            assert "another auvtrack command is writing" in err and len(err.strip().splitlines()) == 1
    assert json.loads((sandbox / "same" / "summary.json").read_text())["status"] == "ok"
    assert not _leftovers(sandbox)


# ------------------------------------------------------------------ 2. files
def test_files_that_are_not_small_regular_text_are_refused_at_once(sandbox, capsys):
    os.mkfifo(sandbox / "fifo.toml")
    os.symlink("/dev/zero", sandbox / "zero.toml")
    os.symlink("fifo.toml", sandbox / "link-to-fifo.toml")
    (sandbox / "dir.toml").mkdir()
    with open(sandbox / "sparse.toml", "wb") as fh:  # 10 GB, without writing them
        fh.truncate(10**10)
    (sandbox / "big.toml").write_text("# " + "x" * 256_001)
    (sandbox / "latin1.toml").write_bytes(document().encode() + b"# \xe9t\xe9\n")
    (sandbox / "empty.toml").write_text("")
    (sandbox / "nul.toml").write_bytes(b"\x00" * 100)
    names = ["fifo.toml", "zero.toml", "link-to-fifo.toml", "dir.toml", "sparse.toml", "big.toml", "latin1.toml",
             "empty.toml", "nul.toml", "absent.toml", "/dev/zero", "/dev/null"]
    rng = random.Random(3)
    for depth in (50, 500, 5000, 100_000):  # nested arrays, inline tables, table headers
        kind = rng.choice(["array", "inline", "mixed"])
        body = {"array": "[" * depth + "]" * depth, "inline": "{a = " * depth + "1" + "}" * depth,
                "mixed": "[{a = " * (depth // 2) + "1" + "}]" * (depth // 2)}[kind]
        (sandbox / f"deep{depth}.toml").write_text(document() + f"extra = {body}\n")
        names.append(f"deep{depth}.toml")
    for name, text in {  # dotted keys, on which Python's TOML parser is quadratic
        "header": "[" + ".".join(["a"] * 20000) + "]\n",
        "spaced": "[" + " . ".join(["a"] * 20000) + "]\n",
        "quoted": "[" + ".".join(['"a"'] * 20000) + "]\n",
        "key": ".".join(["a"] * 50000) + " = 1\n",
        "inline": "a = {" + ".".join(["b"] * 50000) + " = 1}\n",
    }.items():
        (sandbox / f"dotted-{name}.toml").write_text(text)
        names.append(f"dotted-{name}.toml")
    for name in names:
        for command in ("check", "run"):
            run(sandbox, capsys, [command, name, "--no-video"] if command == "run" else [command, name], None,
                expect=2, label=f"{command} {name}")


# ------------------------------------------------------------------ 3. expressions
def _constant_blowups(rng: random.Random, n: int):
    """Constant parts that explode: power towers, exponential towers, huge products, complex or undefined values."""
    for _ in range(n):
        kind = rng.choice(["tower", "exp", "product", "complex", "zero", "domain"])
        if kind == "tower":
            e = str(rng.randint(2, 99))
            for _ in range(rng.randint(3, 6)):
                e = f"({e})**{rng.randint(20, 64)}"
        elif kind == "exp":
            e = "exp(" * rng.randint(3, 8) + str(rng.randint(10, 900)) + ")" * 0
            e += ")" * e.count("(")
        elif kind == "product":
            e = "*".join(["999999999999999"] * rng.randint(25, 60))
        elif kind == "complex":
            e = f"(-{rng.randint(2, 9)})**(1/{rng.choice([3, 5, 7])})"
        elif kind == "zero":
            e = f"{rng.randint(1, 9)}/({rng.randint(1, 9)} - {rng.randint(1, 9)} + 0*0)"
            e = e if eval(e.split("/")[1]) == 0 else e.replace("+ 0*0", f"- ({e.split('/')[1]})")  # noqa: S307
        else:
            e = rng.choice(["log(-1)", "sqrt(-2)", "asin(3)", "acos(-7)", "log(0)"])
        yield f"t + 0*({e})"


def _complex_trees(rng: random.Random, n: int):
    """Random valid-looking functions of t, some deep or wide enough to be refused for their derivatives."""
    funcs = ["sin", "cos", "exp", "tanh", "atan", "sqrt", "log", "cosh"]

    def tree(depth):
        if depth == 0 or rng.random() < 0.15:
            return rng.choice(["t", f"{rng.uniform(0.1, 3):.3g}*t", "(t+1)"])
        r = rng.random()
        if r < 0.5:
            return f"{rng.choice(funcs)}({tree(depth - 1)})"
        op = rng.choice(["+", "*", "/", "-"])
        return f"({tree(depth - 1)}{op}{tree(depth - 1)})"

    for _ in range(n):
        kind = rng.choice(["deep", "wide", "product", "tree"])
        if kind == "deep":
            e = "".join(f"{rng.choice(funcs[:5])}(" for _ in range(rng.randint(8, 20))) + "t" + ")" * 50
            e = e[: e.index("t") + 1] + ")" * e[: e.index("t")].count("(")
        elif kind == "wide":
            e = "+".join(f"sin(cos(exp(sin({rng.randint(1, 9)}*t))))" for _ in range(rng.randint(5, 28)))
        elif kind == "product":
            e = "*".join(f"exp(sin({k}*t))" for k in range(1, rng.randint(8, 50)))
        else:
            e = tree(rng.randint(4, 9))
        yield e[:1000]


@pytest.mark.parametrize("family", ["constants", "trees"])
def test_every_expression_is_accepted_or_refused_quickly(sandbox, capsys, family):
    rng = random.Random(11 if family == "constants" else 12)
    gen = _constant_blowups(rng, 24) if family == "constants" else _complex_trees(rng, 16)
    for i, text in enumerate(gen):
        f = sandbox / f"e{i}.toml"
        f.write_text(document(expression_reference(text)))
        code = run(sandbox, capsys, ["check", str(f.name)], None, label=f"check x = {text[:60]}")
        if family == "constants":
            assert code == 2


def _valid_at_zero_then_broken(rng: random.Random, n: int):
    """Expressions defined at the checked times but complex, infinite or undefined between them."""
    for _ in range(n):
        c = round(rng.uniform(0.5, 1.9), 3)  # checks are at t = 0, 0.2, ..., 2 for t_final = 2
        while abs(c * 5 - round(c * 5)) < 0.2:
            c = round(rng.uniform(0.5, 1.9), 3)
        w = 0.02
        yield c, rng.choice([
            f"(abs(t-{c})-{w})**0.5",
            f"sqrt(abs(t-{c})-{w})",
            f"log(abs(t-{c})-{w})",
            f"1/(abs(t-{c})-{w})**3 * 0.001",
            f"asin(1/(1+{w}) + abs(t - {c}) * 0 + 0.5*exp(-1000*(t-{c})**2))",
        ])


def test_references_that_break_during_the_run_end_it_as_failed_with_the_data_kept(sandbox, sketches, capsys):
    rng = random.Random(5)
    for i, (c, text) in enumerate(_valid_at_zero_then_broken(rng, 5)):
        f = sandbox / f"b{i}.toml"
        f.write_text(document(expression_reference(text)))
        out = f"o{i}"
        code = run(sandbox, capsys, ["run", f.name, "--out", out, "--no-video", "--max-wall-time", "3"], out,
                   expect=(2, 3))
        if code == 3:
            s = json.loads((sandbox / out / "summary.json").read_text())
            assert s["status"] == "failed" and 0 < s["t_end"] < c + 0.05, s["message"]
            assert s["samples"] >= 1 and (sandbox / out / "trajectory.csv").read_text().count("\n") >= 2
    # A line through its own look-at point, between two checked times: exactly at a sample (the row cannot
    # be computed: failed), or between samples (the solver may step over it).
    for start, expect in (("-1.25", 3), ("-1.3", (0, 3))):
        f = sandbox / "line.toml"
        f.write_text(document(f'path = "line"\nstart = [{start}, 0, 0]\nvelocity = [1, 0, 0]\nattitude = "look-at"\n'
                              'look_at = [0, 0, 0]'))
        run(sandbox, capsys, ["run", f.name, "--out", f"line{start}", "--no-video"], f"line{start}", expect=expect)


def _thrusters_document(direction: str) -> str:
    thrusters = "\n".join(f"[[vehicle.thruster]]\nposition = [{x}, {y}, 0]\ndirection = {direction}"
                           for x, y in ((-0.5, -0.2), (-0.5, 0.2), (-0.5, 0.0)))
    return document(**{'actuated = ["u", "v", "w", "p", "q", "r"]\ncontrolled = ["x", "y", "z", "phi", "theta", "psi"]':
                       'controlled = ["x", "y", "z"]', "[controller]": thrusters + "\n[controller]"})


def _magnitudes(rng: random.Random):
    """Numbers no scenario means: huge coordinates, vanishing speeds and directions, huge gains, tiny steps."""
    big = [10.0 ** k for k in (16, 30, 100, 200, 307)] + [1.7e308]
    tiny = [10.0 ** -k for k in (16, 50, 200, 300)] + [5e-324, 1e-320]
    for v in big:
        yield f"waypoints {v:g}", document(f'path = "waypoints"\npoints = [[0, 0, 0], [{v!r}, 1, 0], [0, {v!r}, 0]]\n'
                                           'speed = 1.0\nattitude = "tangent"')
    for v in tiny:
        yield f"speed {v:g}", document(f'path = "waypoints"\npoints = [[0, 0, 0], [1, 1, 0]]\nspeed = {v!r}\n'
                                       'attitude = "tangent"')
        yield f"direction {v:g}", _thrusters_document(f"[{v!r}, {v!r}, 0]")
        yield f"max_step {v:g}", document(simulation=f"max_step = {v!r}\n")
        yield f"atol {v:g}", document(simulation=f"atol = {v!r}\n")
    for v in big[:3] + [1e12, 1e10]:
        yield f"gain {v:g}", document(**{"gain = 5.0": f"gain = {v!r}"})
        yield f"t_final {v:g}", document(**{"t_final = 2.0": f"t_final = {v!r}"})
        yield f"radius {v:g}", document(**{"radius = 3.0": f"radius = {v!r}"})
    for dt in (1e-5, 1e-7, 1e-12):
        yield f"sample {dt:g}", document(**{"sample = 0.25": f"sample = {dt!r}"})


def test_absurd_magnitudes_are_refused_up_front_and_check_refuses_what_run_refuses(sandbox, sketches, capsys):
    rng = random.Random(1)
    for i, (label, text) in enumerate(_magnitudes(rng)):
        f = sandbox / f"m{i}.toml"
        f.write_text(text)
        checked = run(sandbox, capsys, ["check", f.name], None, label=f"check {label}")
        ran = run(sandbox, capsys, ["run", f.name, "--out", f"m{i}", "--no-video"], f"m{i}", label=f"run {label}")
        assert (checked == 2) == (ran == 2), label
        assert checked == 2, label  # none of these is a scenario anyone means
    # The same rule for options given on the command line.
    (sandbox / "s.toml").write_text(document())
    run(sandbox, capsys, ["run", "s.toml", "--sample", "1e-9", "--out", "x"], None, expect=2)
    run(sandbox, capsys, ["run", "s.toml", "--t-final", "1e300", "--out", "x"], None, expect=2)


def test_the_wall_budget_ends_runs_that_need_far_more_steps_than_planned(sandbox, sketches, capsys):
    cases = {
        # 50 m/s at 1000 rad/s: within what a vehicle reaches (a faster reference is refused before the run).
        # 20 s of it need about 5 s of integration here, ten times the budget (2 s took 0.46 s: the budget
        # was met on a quick machine once the expression was compiled by an earlier test)
        "fast": document(expression_reference("0.05*sin(1000*t)"), "max_step = inf\n",
                         **{"t_final = 2.0": "t_final = 20.0"}),
        "stiff": document(**{"gain = 5.0": "gain = 1e6"}) + "max_step = inf\n",
    }
    for name, text in cases.items():
        (sandbox / f"{name}.toml").write_text(text)
        run(sandbox, capsys, ["run", f"{name}.toml", "--out", name, "--no-video", "--max-wall-time", "0.5"],
            name, expect=3)
        s = json.loads((sandbox / name / "summary.json").read_text())
        assert s["status"] == "failed" and "time budget" in s["message"], s["message"]
        t_final = 20.0 if name == "fast" else 2.0
        assert s["t_end"] < t_final / 2 and (sandbox / name / "trajectory.csv").is_file()
    (sandbox / "faster.toml").write_text(document(expression_reference("sin(1000000*t)"), "max_step = inf\n"))
    run(sandbox, capsys, ["run", "faster.toml", "--out", "faster", "--no-video"], "faster", expect=2)


# ------------------------------------------------------------------ 4. saved runs
@pytest.fixture(scope="module")
def saved_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("saved") / "run"
    src = folder.parent / "s.toml"
    src.write_text(document())
    assert main(["run", str(src), "--out", str(folder), "--no-video"]) == 0
    return {n: (folder / n).read_text() for n in ("trajectory.csv", "summary.json")}


def _broken_runs(saved: dict, rng: random.Random):
    csv, summary = saved["trajectory.csv"], json.loads(saved["summary.json"])
    header, *rows = csv.splitlines()
    yield "empty csv", "", saved["summary.json"]
    yield "header only", header + "\n", saved["summary.json"]
    for bad in ("nan", "inf", "-inf", "x", "", "1e999"):
        r = list(rows)
        k = rng.randrange(len(r))
        cells = r[k].split(",")
        cells[rng.randrange(len(cells))] = bad
        r[k] = ",".join(cells)
        yield f"cell {bad!r}", "\n".join([header, *r]) + "\n", saved["summary.json"]
    yield "short row", "\n".join([header, *rows[:-1], rows[-1].rsplit(",", 3)[0]]) + "\n", saved["summary.json"]
    yield "times backwards", "\n".join([header, *reversed(rows)]) + "\n", saved["summary.json"]
    yield "columns renamed", csv.replace("theta", "tehta", 1), saved["summary.json"]
    for text in ("[]", "null", '"run"', "3", "{", "", "[" * 10000):
        yield f"summary {text[:8]!r}", csv, text
    wrong = ["x", [], {}, [0], None, 1.5, [float(10)] * 7, ["nope"], True]
    for key in ("description", "actuated", "controlled", "control_point", "gain", "current_inertial",
                "initial_pose", "document", "simulation"):
        for value in rng.sample(wrong, 2):
            s = json.loads(json.dumps(summary))
            s["settings"][key] = value
            if key == "gain" and value in ([0], [float(10)] * 7):
                s["settings"][key] = [0.0]
            yield f"settings.{key} = {value!r}", csv, json.dumps(s)
    for key, value in (("status", 3), ("controlled", ["q"]), ("integration", []), ("settings", "x"),
                       ("integration", {"nfev": "many"}), ("message", None), ("scenario", [])):
        s = json.loads(json.dumps(summary))
        s[key] = value
        yield f"{key} = {value!r}", csv, json.dumps(s)


def test_broken_saved_runs_end_in_one_line_naming_the_file(sandbox, capsys, saved_run):
    rng = random.Random(9)
    for i, (label, csv, summary) in enumerate(_broken_runs(saved_run, rng)):
        folder = sandbox / f"r{i}"
        folder.mkdir()
        (folder / "trajectory.csv").write_text(csv)
        (folder / "summary.json").write_text(summary)
        # animate only where the run is refused before drawing (600 frames are slow); plot and report else
        command = ("plot", "report", "animate")[i % (2 if label.startswith("settings.") else 3)]
        run(sandbox, capsys, [command, folder.name], folder.name, expect=(0, 2), label=f"{command}: {label}")
        assert TIMES[-1][2] == 2 or label.startswith("settings."), label
    # Files in a saved run that are not regular files.
    special = sandbox / "special"
    special.mkdir()
    os.mkfifo(special / "trajectory.csv")
    (special / "summary.json").write_text(saved_run["summary.json"])
    run(sandbox, capsys, ["plot", "special"], "special", expect=2)
    (special / "trajectory.csv").unlink()
    (special / "trajectory.csv").write_text(saved_run["trajectory.csv"])
    (special / "summary.json").unlink()
    (special / "summary.json").mkdir()
    run(sandbox, capsys, ["report", "special"], "special", expect=2)
    run(sandbox, capsys, ["plot", "absent"], None, expect=2)


# ------------------------------------------------------------------ 5. signals
MOMENTS = {  # where to raise the signal: (module, attribute) wrapped so that it signals first
    "loading": ("auvtrack.scenario.reader", "from_document"),
    "integrating": ("auvtrack.simulation.simulate", "_Guarded.__call__"),
    "sampling": ("auvtrack.simulation.loop", "ClosedLoop.outputs"),
    "writing the csv": ("auvtrack.results.result", "Result.to_csv"),
    "drawing": ("auvtrack.views.plotting", "errors_figure"),  # (in FIGURES)
    "the report": ("auvtrack.views.report", "write_report"),
    "the video": ("auvtrack.views.animation", "Animation._drawn"),  # every frame of a video
}


def _signal_at(monkeypatch, moment: str, signum: int) -> None:
    import importlib

    module_name, attr = MOMENTS[moment]
    module = importlib.import_module(module_name)
    owner, name = (getattr(module, attr.split(".")[0]), attr.split(".")[1]) if "." in attr else (module, attr)
    original = getattr(owner, name)
    if moment == "drawing":
        import auvtrack.views.plotting as plotting

        original = plotting.FIGURES["errors.png"]
    fired = []

    def wrapped(*args, **kwargs):
        if not fired:
            fired.append(1)
            signal.raise_signal(signum)
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, wrapped)
    if moment == "drawing":
        import auvtrack.views.plotting as plotting

        monkeypatch.setitem(plotting.FIGURES, "errors.png", wrapped)
    if moment == "the report":
        import auvtrack.views.report as report

        monkeypatch.setattr(report, "write_report", wrapped)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_at_any_moment_ends_the_run_cleanly(sandbox, sketches, capsys, monkeypatch, signum):
    (sandbox / "s.toml").write_text(document(**{"t_final = 2.0": "t_final = 1.0"}))
    rng = random.Random(int(signum))
    moments = list(MOMENTS)
    rng.shuffle(moments)
    for moment in moments[:4] if signum == signal.SIGTERM else moments:
        with monkeypatch.context() as m:
            _signal_at(m, moment, signum)
            out = f"o-{moment.replace(' ', '-')}"
            args = ["run", "s.toml", "--out", out] + ([] if moment == "the video" else ["--no-video"])
            if moment == "sampling":  # several blocks of rows, so that there is a safe point between them
                args += ["--sample", "0.00045"]
            run(sandbox, capsys, args, out, expect=128 + signum, label=f"{signal.Signals(signum).name} {moment}")
        summary = sandbox / out / "summary.json"
        if moment in ("integrating", "sampling"):
            s = json.loads(summary.read_text())
            assert s["status"] == "interrupted" and (sandbox / out / "trajectory.csv").is_file()
        elif moment in ("drawing", "the report", "the video"):  # the data was written before the pictures
            assert json.loads(summary.read_text())["status"] == "ok"
            assert not any(p.name.startswith("animation") for p in (sandbox / out).iterdir())
        elif moment == "writing the csv":  # acted on at once: neither data file half-written, nor one alone
            assert not summary.exists() and not (sandbox / out / "trajectory.csv").exists()
        else:
            assert not (sandbox / out).exists()


def _interrupt_later(pid: int, signum: int, delay: float) -> threading.Timer:
    timer = threading.Timer(delay, os.kill, (pid, signum))
    timer.start()
    return timer


@pytest.fixture(scope="module")
def startup():
    """Seconds a fresh interpreter takes to reach auvtrack's entry point (it depends on the machine's load)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import auvtrack.__main__"], check=True, timeout=120)
    return time.perf_counter() - start


@pytest.mark.e2e
@pytest.mark.parametrize("delay, signum", [(0.5, signal.SIGINT), (2.6, signal.SIGINT), (4.0, signal.SIGTERM)],
                         ids=["SIGINT-while-importing", "SIGINT-2.6s", "SIGTERM-4s"])
def test_a_signal_to_the_real_command_is_never_a_traceback(tmp_path, startup, delay, signum):
    # Before the entry point the interpreter itself is starting: no program can handle a signal then.
    delay = 1.5 * startup if delay < 1 else startup + delay
    env = dict(os.environ, MPLBACKEND="nonsense")  # also: the backend of the environment is not used
    proc = subprocess.Popen([sys.executable, "-m", "auvtrack", "run", "exercise3", "--out", str(tmp_path / "o")],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    _interrupt_later(proc.pid, signum, delay)
    out, err = proc.communicate(timeout=300)
    assert "Traceback" not in err and "Exception ignored" not in err, err
    assert proc.returncode in (0, 128 + signum), err  # 0 only if it ended before the signal
    if proc.returncode and (tmp_path / "o" / "summary.json").exists():
        assert json.loads((tmp_path / "o" / "summary.json").read_text())["status"] in ("ok", "interrupted")
    assert not _leftovers(tmp_path)


@pytest.mark.internal_error_expected
def test_the_last_resort_handler_writes_the_traceback_to_a_log(sandbox, capsys, monkeypatch):
    import auvtrack.cli.main as cli

    def broken():
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(cli.check_command, "list_scenarios", broken)
    code = main(["list"])
    err = capsys.readouterr().err
    assert code == 1 and len(err.strip().splitlines()) == 1
    assert err.startswith("error: internal error: ZeroDivisionError: a bug (the traceback is in ")
    log = Path(err.split("the traceback is in ")[1].split(";")[0])
    assert "Traceback" in log.read_text() and "a bug" in log.read_text()
    log.unlink()


@pytest.mark.parametrize("sweep", [
    'runs = 1000000000\nseed = 1\n[sweep.vary]\n"controller.gain" = { uniform = [1.0, 5.0] }',
    "[sweep.vary]\n" + "\n".join(f'"{key}" = [{", ".join(str(1.0 + i) for i in range(32))}]'
                                 for key in ("controller.gain", "reference.radius", "reference.omega",
                                             "simulation.t_final")),
])
def test_a_sweep_of_more_runs_than_the_cap_is_refused_before_anything_is_written(sandbox, capsys, sweep):
    from auvtrack.scenario.reader import builtin_text
    from auvtrack.sweeps.spec import MAX_RUNS

    (sandbox / "big.toml").write_text(builtin_text("exercise3") + "\n[sweep]\n" + sweep + "\n")
    run(sandbox, capsys, ["sweep", "big.toml", "--out", "sweep-out"], out="sweep-out", expect=2)
    assert not (sandbox / "sweep-out").exists()
    assert 32**4 > MAX_RUNS  # the grid above is over the cap as well (1,048,576 runs)


@pytest.mark.parametrize("where", [["--workers", "10000"], ["--scheduler", "nonsense"], ["--scheduler", "tcp://:x"]])
def test_impossible_places_to_run_a_sweep_are_one_line_refusals(sandbox, capsys, where):
    from auvtrack.scenario.reader import builtin_text

    sweep = '[sweep]\n[sweep.vary]\n"controller.gain" = [1.0, 2.0]\n'
    (sandbox / "s.toml").write_text(builtin_text("exercise3") + "\n" + sweep)
    run(sandbox, capsys, ["sweep", "s.toml", "--out", "sweep-out", *where], out="sweep-out", expect=2)
