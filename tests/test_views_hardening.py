"""Pictures and results chosen for what each run is (issue 18): saved dynamic runs, saturation, errors.png, lines.

Each test checks one class of defect against a truth computed here from the data, the settings or an
independent function (``auvtrack.references.cross_track``, the built-in vehicle's own thrusters).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import shutil
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack.autopilots.manoeuvre import limit_lines
from auvtrack.cli.messages import MAX_MESSAGE, one_line
from auvtrack.references import cross_track as path_cross_track
from auvtrack.results.result import Result
from auvtrack.scenario.bundled import builtin_text
from auvtrack.scenario.reader import from_document
from auvtrack.scenario.toml_text import dumps
from auvtrack.views.dynamic_plots import actuators_figure, thrusters_figure, velocity_tracking_figure
from auvtrack.views.panels import error_panels
from auvtrack.views.plotting import errors_figure, figures_for, flat_box, has_data, trajectory_figure
from auvtrack.views.run_kind import error_story
from clitools import cli

#: One worker makes the module's saved runs (its fixtures): xdist would otherwise make them on both.
pytestmark = [pytest.mark.xdist_group("views-hardening"), pytest.mark.quick_pictures]  # their looks: test_pictures


def _document(name: str, **tables) -> dict:
    doc = tomllib.loads(builtin_text(name))
    for key, value in tables.items():
        doc.setdefault(key, {}).update(value)
    return doc


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """Short saved runs of a thruster vehicle and of the REMUS 100: ``{name: folder}``."""
    root = tmp_path_factory.mktemp("saved")
    folders = {}
    for name, t_final in (("exercise3-dynamic", "3"), ("remus100-helix", "5")):
        out = cli("run", name, "--no-video", "--t-final", t_final, "--out", root / name)
        assert out.returncode == 0, out.stderr
        folders[name] = root / name
    return folders


def _edited(saved, tmp_path, name: str, edit) -> tuple:
    """A copy of a saved run whose trajectory.csv is changed by ``edit(header, rows)``; its files' bytes."""
    folder = tmp_path / name
    shutil.copytree(saved[name], folder)
    path = folder / "trajectory.csv"
    rows = list(csv.reader(path.open()))
    header, body = rows[0], rows[1:]
    header, body = edit(header, body)
    with path.open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows([header, *body])
    return folder, {p.name: p.read_bytes() for p in folder.iterdir()}


def _drop(column: str):
    def edit(header, body):
        k = header.index(column)
        return header[:k] + header[k + 1:], [row[:k] + row[k + 1:] for row in body]
    return edit


def _nan(column: str, line: int = 3):
    def edit(header, body):
        body[line - 2][header.index(column)] = "nan"
        return header, body
    return edit


@pytest.mark.parametrize("name, edit, column", [
    ("exercise3-dynamic", _drop("thrust_2"), "thrust_2"),
    ("exercise3-dynamic", _drop("thrust_4"), "thrust_4"),
    ("remus100-helix", _drop("delta_s"), "delta_s"),
    ("remus100-helix", _drop("n_rpm_cmd"), "n_rpm_cmd"),
    ("exercise3-dynamic", _drop("tau_M"), "tau_M"),
    ("exercise3-dynamic", _nan("thrust_3"), "thrust_3"),
    ("remus100-helix", _nan("delta_r"), "delta_r"),
    ("remus100-helix", _nan("n_rpm_cmd", line=7), "n_rpm_cmd"),
    ("exercise3-dynamic", _nan("u_cmd"), "u_cmd"),  # u is actuated: its V_adr is a number
    ("exercise3-dynamic", _nan("saturated"), "saturated"),
])
@pytest.mark.parametrize("command", ["plot", "report", "animate"])
def test_a_saved_run_short_of_a_column_or_with_nan_in_one_is_refused_naming_both(saved, tmp_path, name, edit, column,
                                                                                 command):
    folder, before = _edited(saved, tmp_path, name, edit)
    out = cli(command, folder)
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "trajectory.csv" in lines[0] and column in lines[0]
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before  # nothing written


def test_the_nan_a_dynamic_run_writes_is_read_back(saved):
    """V_adr of the velocities nobody actuates (v, w, p of exercise 3) is NaN by design: the run reads back."""
    result = Result.load(saved["exercise3-dynamic"])
    assert np.isnan(result["v_cmd"]).all() and np.isfinite(result["u_cmd"]).all()
    assert cli("plot", saved["exercise3-dynamic"]).returncode == 0


# ------------------------------------------------------------------ no empty picture, the ideal vehicle
@pytest.fixture(scope="module")
def ideal(tmp_path_factory):
    """``auvtrack show exercise3 > my.toml`` plus a [vehicle.dynamics] table: ``(file, check, run, folder)``."""
    root = tmp_path_factory.mktemp("ideal")
    doc = tomllib.loads(builtin_text("exercise3"))
    doc["vehicle"]["dynamics"] = {"model": "four-thruster-auv"}
    doc["simulation"].update(t_final=2.0, rtol=1e-6, atol=1e-6, method="RK45")
    path = root / "my.toml"
    path.write_text(dumps(doc))
    checked = cli("check", path)
    ran = cli("run", path, "--no-video", "--out", root / "out")
    return path, checked, ran, root / "out"


def test_an_ideal_dynamic_vehicle_is_said_so_by_check_and_run(ideal):
    from auvtrack.vehicles import get

    own = len(get("four-thruster-auv").thrusters)
    assert own > 0
    _, checked, ran, folder = ideal
    assert checked.returncode == 0 and ran.returncode == 0, ran.stderr
    assert "ideal vehicle" in checked.stdout and f"{own} built-in thrusters are NOT used" in checked.stdout
    assert "tau on u, q, r directly" in checked.stdout
    thrust = json.loads((folder / "summary.json").read_text())["thrust"]
    assert thrust["ideal"] is True and thrust["thrusters"] == 0
    assert f"{own} built-in thrusters unused" in thrust["meaning"]
    data = Result.load(folder)
    assert thrust["peak_tau"]["tau_X"] == pytest.approx(np.abs(data["tau_X"]).max())
    assert "ideal vehicle" in ran.stdout and "thrusters.png" not in ran.stdout
    assert not (folder / "thrusters.png").exists()


def test_no_picture_without_data_is_written(ideal):
    """The thrusters' figure of a vehicle without thrusters has nothing to draw: it is neither listed nor written."""
    _, _, _, folder = ideal
    result = Result.load(folder)
    assert not has_data(thrusters_figure(result))
    assert "thrusters.png" not in figures_for(result)
    for name, make in figures_for(result).items():
        assert has_data(make(result)), name
        assert (folder / name).exists()
    assert cli("plot", folder).returncode == 0 and not (folder / "thrusters.png").exists()


def test_plot_removes_an_empty_picture_an_earlier_version_left(ideal, tmp_path):
    """A thrusters.png an older auvtrack wrote empty (listed in the marker) goes; a user's own file stays."""
    from auvtrack.results.folder import MARKER

    _, _, _, made = ideal
    folder = tmp_path / "old"
    shutil.copytree(made, folder)
    (folder / "thrusters.png").write_bytes(b"\x89PNG empty")
    marker = json.loads((folder / MARKER).read_text())
    (folder / MARKER).write_text(json.dumps(marker | {"files": marker["files"] + ["thrusters.png"]}))
    (folder / "notes.txt").write_text("mine")
    assert cli("plot", folder).returncode == 0
    assert not (folder / "thrusters.png").exists() and (folder / "notes.txt").read_text() == "mine"
    assert "thrusters.png" not in json.loads((folder / MARKER).read_text())["files"]


# ------------------------------------------------------------------ saturation is asking for more
def test_a_command_asked_for_exactly_at_its_limit_is_not_saturation(run_scenario):
    result = run_scenario("remus100-autopilot", t_final=20.0)
    rpm, limit = result.settings["controller"]["rpm"], result.actuator_limits()["n_rpm"]
    assert rpm == limit  # by design: Fossen's default run asks for the propeller's maximum
    use = result.actuators()
    assert use["time_saturated_s"]["n_rpm"] == 0.0 and use["time_saturated_s"]["any"] == 0.0
    assert use["time_at_limit_s"]["n_rpm"] == pytest.approx(result.t[-1] - result.t[0])
    line = dict(limit_lines(result.summary()))["actuators"]
    assert "not saturated" in line and "(any one" not in line
    fig = actuators_figure(result)
    propeller = [ax for ax in fig.axes if ax.get_ylabel().startswith("propeller")][0]
    assert not propeller.collections  # nothing shaded


def test_a_command_clipped_at_its_limit_is_saturation(run_scenario):
    """The same columns with the allocation's flag: where it says a limit kept the force asked for, and the command
    sits at that limit, the actuator is saturated."""
    base = run_scenario("remus100-helix", t_final=5.0)
    limit = base.actuator_limits()["delta_r"]
    data = dict(base.data)
    held = base.t < 2.0
    data["delta_r_cmd"] = np.where(held, limit, base["delta_r_cmd"])
    data["saturated"] = held.astype(float)
    result = Result(base.scenario, data, base.controlled, settings=base.settings)
    seconds = result.actuators()["time_saturated_s"]
    expected = float(np.diff(base.t)[held[:-1]].sum())
    assert seconds["delta_r"] == pytest.approx(expected) and seconds["any"] == pytest.approx(expected)
    assert seconds["n_rpm"] == 0.0


def test_limit_lines_never_say_never_beside_a_saturated_time():
    """actuator_lead = 1e9: the allocation was short of the force while no command reached its limit."""
    summary = {"t_end": 20.0, "actuators": {"peak_fraction_of_limit": {"delta_r": 0.3, "delta_s": 0.1, "n_rpm": 0.5},
                                            "time_saturated_s": {"delta_r": 0.0, "delta_s": 0.0, "n_rpm": 0.0,
                                                                 "any": 10.0},
                                            "time_at_limit_s": {"delta_r": 0.0, "delta_s": 0.0, "n_rpm": 0.0}}}
    line = dict(limit_lines(summary))["actuators"]
    assert "never" not in line and "10 s of 20 s" in line and "no command at a limit" in line


# ------------------------------------------------------------------ errors.png for what the run is
def _slow_loop() -> Result:
    doc = _document("exercise3-dynamic", controller={"gain": 10.0, "velocity_gain": 0.1},
                    initial={"position": [-0.5, -1.0, -3.0]}, simulation={"t_final": 100.0})
    return auvtrack.simulate(from_document(doc, "slow-loop"))


def test_a_run_started_on_its_reference_shows_no_convergence(run_scenario):
    result = run_scenario("exercise3-dynamic", t_final=20.0)
    e = np.linalg.norm(np.column_stack([result[f"err_{n}"] for n in "xyz"]), axis=1)
    sim = result.settings["simulation"]
    scale = max(np.abs(result[c]).max() for c in ("xe", "ye", "ze"))
    assert e[0] < 1e-9 and e.max() < sim["atol"] + sim["rtol"] * scale  # on the reference, within the tolerance
    story = error_story(result)
    assert story.kind == "tolerance" and "starts on its reference" in story.caption()
    titles = [p.title for p in error_panels(result)]
    assert not any("converg" in t for t in titles) and any("whole run" in t for t in titles)


def test_a_periodic_error_is_drawn_over_the_whole_run_with_its_cross_track_part(run_scenario):
    result = run_scenario("remus100-helix")
    story = error_story(result)
    assert story.kind == "steady" and "does not decay" in story.caption()
    panels = {p.key: p for p in error_panels(result)}
    assert "convergence" not in panels and "cross-track" in panels
    assert all(s.t[-1] == result.t[-1] and s.t[0] == result.t[0] for p in panels.values() for s in p.series)


def test_windows_come_from_the_slowest_loop_and_from_when_the_error_settles():
    result = _slow_loop()
    story = error_story(result)
    assert story.kind == "converging" and "velocity loop" in story.slowest
    assert story.transient_end > 8 / 10.0  # not the kinematic gain's 0.8 s
    e = np.linalg.norm(np.column_stack([result[f"err_{n}"] for n in "xyz"]), axis=1)
    settled = result.t[np.nonzero(e > 0.05 * e[0])[0][-1]]  # the error last above 5 % of its start
    assert story.convergence_end > settled
    convergence = [p for p in error_panels(result) if p.key == "convergence"][0]
    assert convergence.series[0].t[-1] == pytest.approx(story.convergence_end)


def test_the_figure_says_what_the_error_is_made_of(run_scenario):
    result = run_scenario("remus100-helix")
    fig = errors_figure(result)
    assert "steady error" in fig.get_suptitle() and "periodic" in fig.get_suptitle()


# ------------------------------------------------------------------ lines that matter are not hidden
@pytest.mark.parametrize("figure, name", [(velocity_tracking_figure, "exercise3-dynamic"),
                                          (actuators_figure, "remus100-helix")])
def test_the_command_is_drawn_over_the_actual_line(run_scenario, figure, name):
    result = run_scenario(name, t_final=5.0)
    for ax in figure(result).axes:
        lines = ax.get_lines()
        actual = next(i for i, line in enumerate(lines) if "largest |actual" in line.get_label())
        command = next(i for i, line in enumerate(lines) if line.get_label().endswith(("commanded", "(V_adr)")))
        assert command > actual  # drawn later: on top
        assert lines[command].get_linestyle() == "--" and lines[actual].get_linewidth() > lines[command].get_linewidth()
        gap = float(lines[actual].get_label().split("commanded| ")[1].split()[0])
        truth = np.nanmax(np.abs(lines[actual].get_ydata() - lines[command].get_ydata()))
        assert gap == pytest.approx(truth, rel=0.06, abs=1e-300)  # the gap too small to see is said


def test_a_zero_command_is_drawn_flat_on_the_scale_of_the_others_not_magnified(run_scenario):
    """exercise2-dynamic commands w = q = 0: its velocity loop leaves about 1e-7 of integrator noise there.
    Before, those panels spanned the noise (+-4e-7 m/s), drawn as large as the real commands; now they span
    a thousandth of the largest command of their unit, and the noise is flat at zero."""
    result = run_scenario("exercise2-dynamic", t_final=20.0)
    axes = {ax.get_ylabel().split()[0]: ax for ax in velocity_tracking_figure(result).axes}
    linear = max(np.nanmax(np.abs(result[f"{n}_cmd"])) for n in "uvw")
    angular = max(np.nanmax(np.abs(result[f"{n}_cmd"])) for n in "pqr")
    for name, scale in (("w", linear), ("q", angular)):
        assert np.nanmax(np.abs(result[f"{name}_cmd"])) < 1e-5 * scale  # zero but for noise
        lo, hi = axes[name].get_ylim()
        assert lo == pytest.approx(-1e-3 * scale) and hi == pytest.approx(1e-3 * scale)
    for name in ("u", "v", "p", "r"):  # a real command keeps a range around its own value
        lo, hi = axes[name].get_ylim()
        values = result[f"{name}_cmd"][np.isfinite(result[f"{name}_cmd"])]
        assert lo <= values.min() and values.max() <= hi and hi - lo < 0.2 * np.abs(values).max()


def test_a_component_equal_to_the_norm_is_drawn_over_it(run_scenario):
    result = run_scenario("lecture-program", t_final=2.0)
    angle = [p for p in error_panels(result) if p.key == "transient-angle"][0]
    labels = [s.label for s in angle.series]
    assert labels.index("norm") < labels.index("φ")
    norm = [s for s in angle.series if s.label == "norm"][0]
    phi = [s for s in angle.series if s.label == "φ"][0]
    assert norm.width > phi.width


# ------------------------------------------------------------------ numbers the README states
def test_peak_thrust_in_newtons_and_cross_track_are_printed(tmp_path):
    out = cli("run", "exercise3-dynamic", "--no-video", "--t-final", "20", "--out", tmp_path / "r")
    result = Result.load(tmp_path / "r")
    peak = max(np.abs(result[f"thrust_{k}"]).max() for k in range(1, 5))
    assert f"largest |thrust| {peak:.3g} N" in out.stdout
    scenario = auvtrack.load("exercise3-dynamic").with_simulation(t_final=20.0)
    error = np.column_stack([result[f"err_{n}"] for n in "xyz"])
    truth = path_cross_track(scenario.reference.path, result.t, error)
    np.testing.assert_allclose(result.cross_track(), truth, rtol=1e-3, atol=1e-12)
    table = json.loads((tmp_path / "r" / "summary.json").read_text())
    tail = result.t >= 0.1 * result.t[-1]
    assert table["cross_track"]["max_last_90pct_m"] == pytest.approx(truth[tail].max(), rel=1e-3)
    roll = table["free"]["phi"]
    assert roll["max_abs_rad"] == pytest.approx(np.abs(result["phi"]).max())
    assert "free roll φ" in out.stdout


# ------------------------------------------------------------------ 3-D pictures of flat motion
def test_flat_motion_gets_a_vertical_axis_fitted_and_said_exaggerated():
    t = np.linspace(0.0, 1.0, 50)
    flat = np.column_stack([200 * t, 80 * np.sin(3 * t), 10.0 + 0.01 * t])
    centre, half, stretch = flat_box(flat)
    assert stretch > 1.0 and half[2] < 0.05 * half[0] and centre[2] == pytest.approx(10.005)
    spiral = np.column_stack([np.cos(6 * t), np.sin(6 * t), 3 * t])
    assert flat_box(spiral)[2] == 1.0


def test_a_survey_at_one_depth_is_drawn_with_its_depth_exaggerated(run_scenario):
    result = run_scenario("remus100-survey", t_final=60.0)
    ax = trajectory_figure(result).axes[0]
    assert "exaggerated" in ax.get_title() and "vertical" in ax.get_zlabel()
    spans = np.array([abs(b - a) for a, b in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())])
    scale = ax.get_box_aspect() / spans  # drawn length per metre on each axis
    assert scale[2] > 2 * scale[0]  # the vertical stretched, as the title says
    ax3 = trajectory_figure(run_scenario("exercise1", t_final=20.0)).axes[0]
    spans = np.array([abs(b - a) for a, b in (ax3.get_xlim(), ax3.get_ylim(), ax3.get_zlim())])
    np.testing.assert_allclose(ax3.get_box_aspect() / spans, ax3.get_box_aspect()[0] / spans[0])  # one scale


# ------------------------------------------------------------------ small things
class _ClosedPipe(io.StringIO):
    def write(self, text):
        raise BrokenPipeError(32, "Broken pipe")

    def fileno(self):
        raise io.UnsupportedOperation("no file")


def test_a_closed_pipe_is_a_normal_end():
    from auvtrack.cli.main import main

    err = io.StringIO()
    with contextlib.redirect_stdout(_ClosedPipe()), contextlib.redirect_stderr(err):
        code = main(["list"])
    assert code == 0 and err.getvalue() == ""


def test_a_result_has_a_short_repr(run_scenario):
    result = run_scenario("exercise3", t_final=20.0)
    text = repr(result)
    assert len(text) < 200 and "exercise3" in text and f"{result.t.size} samples" in text


def test_help_names_more_than_the_kinematic_model():
    out = cli("--help")
    assert "(kinematic model)" not in out.stdout and "dynamics" in out.stdout.lower()


def test_a_long_message_is_cut_at_a_word():
    words = " ".join(f"word{i}" for i in range(200))
    cut = one_line(words)
    assert len(cut) <= MAX_MESSAGE and cut.endswith("...")
    kept = cut[:-3]
    assert words.startswith(kept) and words[len(kept)] == " "
    assert one_line("short message") == "short message"
