"""Plots, video and report: files written and valid, artists placed where the trajectory says."""

from __future__ import annotations

import dataclasses
import io
import os
import shutil
import sys
import tomllib
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

import auvtrack
from auvtrack.kinematics.rotations import j1
from auvtrack.views.animation import Animation, animation_for
from auvtrack.views.plotting import FIGURES, errors_figure, trajectory_figure, velocities_figure, view_box
from auvtrack.views.report import report_html
from clitools import cli

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "scenarios"


@pytest.fixture(scope="module")
def short_run():
    return auvtrack.simulate(auvtrack.load("exercise3").with_simulation(t_final=20.0))


@pytest.fixture(scope="module")
def saved(saved_run):
    """The session's run saved by the command line with its MP4 (see conftest)."""
    return saved_run[1]


def test_library_functions_return_figures(short_run):
    for make in (trajectory_figure, errors_figure, velocities_figure):
        assert isinstance(make(short_run), Figure)


def test_pngs_open_with_the_figure_size(saved, short_run):
    for name, make in FIGURES.items():
        fig = make(short_run)
        expected = tuple(int(round(v)) for v in fig.get_size_inches() * fig.dpi)
        with Image.open(saved / name) as img:
            assert img.format == "PNG" and img.size == expected, name
            assert np.asarray(img.convert("L")).std() > 10  # something drawn, not blank


def test_trajectory_figure_draws_the_three_paths_in_ned(short_run):
    ax = trajectory_figure(short_run).axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == ["centre of gravity (CG)", "head E", "reference of E"]
    xs, ys, zs = ax.get_lines()[1].get_data_3d()
    np.testing.assert_array_equal(xs, short_run["xe"])
    np.testing.assert_array_equal(zs, short_run["ze"])
    lo, hi = ax.get_zlim()
    assert lo > hi  # z down drawn down
    spans = np.array([abs(b - a) for a, b in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())])
    np.testing.assert_allclose(spans / ax.get_box_aspect(), spans[0] / ax.get_box_aspect()[0])  # one scale
    assert ax.get_lines()[2].get_linestyle() == "--"
    r, g, b = to_rgb(ax.get_lines()[0].get_color())
    assert max(r, g, b) - min(r, g, b) > 0.5  # the CG path has a colour: not a grey like the grid
    assert "centre of gravity (CG)" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_trajectory_box_fits_a_flat_motion():
    flat = np.array([[-6.0, -2.0, 5.0], [6.0, 2.0, 5.2]])
    centre, half = view_box(flat)
    np.testing.assert_allclose(centre, [0.0, 0.0, 5.1])
    assert half[0] == pytest.approx(6.3) and half[2] == pytest.approx(0.4 * 6.3)  # not a 12-m cube


def test_waypoints_are_marked(run_scenario):
    result = run_scenario(str(EXAMPLES / "survey-waypoints.toml"), t_final=5.0)
    ax = trajectory_figure(result).axes[0]
    marks = [c for c in ax.collections if c.get_label() == "waypoints"]
    assert len(marks) == 1
    points = tomllib.loads((EXAMPLES / "survey-waypoints.toml").read_text())["reference"]["points"]
    np.testing.assert_allclose(np.column_stack(marks[0]._offsets3d), points)


def test_velocities_figure_scales_to_the_steady_motion_and_marks_the_peak(short_run):
    fig = velocities_figure(short_run)
    titles = [ax.get_title(loc="left") for ax in fig.axes]
    assert any("uncontrolled" in t and "φ" in t for t in titles)
    lin = fig.axes[0].get_lines()[0]
    np.testing.assert_array_equal(lin.get_ydata(), short_run["u"])
    # The range holds the steady motion (after 8 time constants, 0.8 s) and leaves off the start-up peak.
    lo, hi = fig.axes[0].get_ylim()
    steady = short_run["u"][short_run.t >= 0.8]
    assert lo <= steady.min() and steady.max() <= hi <= 2 * steady.max()
    fine = short_run.at(np.linspace(0.0, 0.8, 20001))
    peak = fine["u"].max()  # about 26 m/s at t = 0.024 s, between two 0.1-s samples
    assert peak > 50 * hi
    text = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "off scale" in text
    shown = float(text.split("u reaches ")[1].split()[0])
    assert shown == pytest.approx(peak, rel=0.01)
    assert any(line.get_marker() == "^" and line.get_ydata()[0] == hi for line in fig.axes[0].get_lines())
    assert "no velocity or thrust limits" in fig.texts[0].get_text()


@pytest.mark.parametrize("name", ["exercise2", "exercise3"])
def test_the_off_scale_box_is_drawn_where_it_hides_no_curve(run_scenario, name):
    """Its box, as rendered (not as its placement estimates it), holds at most 1 % of any curve's samples
    (none where a free place exists: exercise2). Before, it held a quarter of exercise2's v line, 7 to 10 %
    of exercise3's r and u (their first 20 s)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = velocities_figure(run_scenario(name))
    FigureCanvasAgg(fig).draw()
    renderer = fig.canvas.get_renderer()
    boxes = 0
    for ax in fig.axes:
        for text in ax.texts:
            if "off scale" not in text.get_text():
                continue
            boxes += 1
            box = text.get_bbox_patch().get_window_extent(renderer)
            for line in ax.get_lines():
                if line.get_marker() not in ("None", "", None):  # the peaks' triangles on the edge
                    continue
                xy = ax.transData.transform(np.column_stack([line.get_xdata(), line.get_ydata()]))
                inside = ((xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1))
                limit = 0 if name == "exercise2" else 0.01 * len(xy)
                assert inside.sum() <= limit, f"{name}: the box over {line.get_label()!r}: {line.get_xdata()[inside]}"
    assert boxes >= 2


def test_free_angles_are_continuous_degrees(short_run):
    fig = velocities_figure(short_run)
    ax = [a for a in fig.axes if "uncontrolled angles" in a.get_title(loc="left")][0]
    assert [line.get_label() for line in ax.get_lines()[:3]] == ["φ", "θ", "ψ"]
    psi = ax.get_lines()[2].get_ydata()
    np.testing.assert_allclose(psi, np.degrees(short_run["psi"]))  # the state itself: never wrapped
    assert np.abs(np.diff(psi[short_run.t > 1.0])).max() < 30  # after the start-up turn: no +-360 jumps
    assert ax.get_ylabel() == "angle (deg)"
    # A heading that turns twice, saved wrapped to +-180 deg, is drawn as the one continuous curve.
    turning = np.linspace(0.0, 4 * np.pi, short_run.t.size)
    data = dict(short_run.data, psi=np.angle(np.exp(1j * turning)))
    fig = velocities_figure(dataclasses.replace(short_run, data=data, dense=None))
    drawn = {line.get_label(): line for a in fig.axes if "uncontrolled angle" in a.get_title(loc="left")
             for line in a.get_lines()}
    np.testing.assert_allclose(drawn["ψ"].get_ydata(), np.degrees(turning), atol=1e-9)


def test_a_free_angle_of_another_scale_gets_its_own_panel(short_run):
    """A heading turning through 720 deg would squash a roll of a few degrees flat: they are drawn apart."""
    roll = np.radians(3.0) * np.sin(short_run.t)
    data = dict(short_run.data, phi=roll, theta=0.5 * roll, psi=np.linspace(0.0, 4 * np.pi, short_run.t.size))
    fig = velocities_figure(dataclasses.replace(short_run, data=data, dense=None))
    panels = {tuple(line.get_label() for line in a.get_lines() if not line.get_label().startswith("_")): a
              for a in fig.axes if "uncontrolled angle" in a.get_title(loc="left")}
    assert set(panels) == {("φ", "θ"), ("ψ",)}
    lo, hi = panels[("φ", "θ")].get_ylim()
    assert hi - lo < 10.0  # the roll's own scale (+-3 deg), not the heading's 720 deg


def test_errors_figure_labels_and_the_tolerance_floor(short_run):
    fig = errors_figure(short_run)
    assert all(ax.get_xlabel() == "t (s)" for ax in fig.axes)
    assert all(ax.get_ylabel() for ax in fig.axes)
    whole = [ax for ax in fig.axes if "whole run" in ax.get_title(loc="left")][0]
    note = " ".join(t.get_text() for t in whole.get_legend().get_texts()).replace("\n", " ")
    assert "integrator's tolerance" in note and "rtol 1e-10" in note
    # The level is explained in the legend, which finds room inside the axes: never over the panel's title.
    assert not whole.texts
    # The transient panel draws fine samples (600 over 0.8 s), not the nine 0.1-s rows.
    assert len(fig.axes[0].get_lines()[0].get_xdata()) == 600


def test_animation_places_e_and_its_axes_where_the_trajectory_says(short_run):
    anim = Animation(short_run, duration=2.0, fps=10, size=(320, 240))
    assert len(anim) == 20
    for i in (0, len(anim) - 1):
        anim.update(i)
        t = anim.times[i]
        expected = [np.interp(t, short_run.t, short_run[c]) for c in ("xe", "ye", "ze")]
        xs, ys, zs = anim.head_marker.get_data_3d()
        np.testing.assert_allclose([xs[0], ys[0], zs[0]], expected, atol=1e-9)
        # Body x axis of the triad along J1's first column, from E.
        tx, ty, tz = anim.triad[0].get_data_3d()
        rot = j1([np.interp(t, short_run.t, short_run[c]) for c in ("phi", "theta", "psi")])
        np.testing.assert_allclose(np.array([tx[1], ty[1], tz[1]]) - expected, anim.axis_length * rot[:, 0],
                                   atol=1e-7)
        # The current (0.1, 0.05, 0) m/s, inertial, as an arrow along it.
        cx, cy, cz = anim.current_lines[0].get_data_3d()
        shaft = np.array([cx[1] - cx[0], cy[1] - cy[0], cz[1] - cz[0]])
        np.testing.assert_allclose(shaft / np.linalg.norm(shaft), np.array([0.1, 0.05, 0.0]) / np.hypot(0.1, 0.05),
                                   atol=1e-6)
        # Hull from the CG to E.
        hx, _, _ = anim.hull_line.get_data_3d()
        assert hx[0] == pytest.approx(np.interp(t, short_run.t, short_run["x"]), abs=1e-9)
        assert anim.time_text.get_text() == f"{t:7.2f}"  # the number drawn each frame; its words are static:
    # "t = " and " s  (x10)" (20 s simulated in 2 s), in that order along the line, the number between them
    words = {x.get_text(): x for x in anim.figure.texts if x.get_text() in ("t = ", " s  (x10)")}
    assert len(words) == 2 and words["t = "].get_position()[0] < anim.time_text.get_position()[0] \
        < words[" s  (x10)"].get_position()[0]
    assert anim.times[0] == 0.0 and anim.times[-1] == short_run.t[-1]
    frame = anim.frame(0)
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    # The heading axis is the longest and is drawn after the hull and the other axes.
    assert anim.axis_lengths[0] > max(anim.axis_lengths[1:])
    assert anim._moving.index(anim.triad[0]) > max(anim._moving.index(a) for a in (anim.hull_line, *anim.triad[1:]))


@pytest.mark.parametrize("size", [(640, 480), (960, 720)])
def test_video_frame_keeps_every_label_inside(short_run, size):
    anim = Animation(short_run, duration=0.2, fps=10, size=size)
    anim.frame(1)
    renderer = anim.canvas.get_renderer()
    box = anim.figure.bbox
    texts = [anim.axes.xaxis.label, anim.axes.yaxis.label, anim.axes.zaxis.label, anim.time_text,
             *anim.figure.texts, *anim.figure.legends[0].get_texts()]
    extents = [t.get_window_extent(renderer) for t in texts if t.get_text()]
    for e in extents:
        assert box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1
    title, clock = anim.figure.texts[0].get_window_extent(renderer), anim.time_text.get_window_extent(renderer)
    assert not title.overlaps(clock)


def test_gif_palette_keeps_the_blues_and_the_heading_apart(short_run):
    from PIL import Image

    from auvtrack.views.animation import TRIAD_COLORS
    from auvtrack.views.panels import PATH_COLORS

    anim = Animation(short_run, duration=0.5, fps=10, size=(320, 240))
    colours = [PATH_COLORS["head"], TRIAD_COLORS[0], anim.current_lines[0].get_color()]
    rgb = np.array([[np.round(np.array(to_rgb(c)) * 255) for c in colours]], dtype=np.uint8)
    mapped = np.asarray(Image.fromarray(rgb).quantize(palette=anim.gif_palette(), dither=Image.Dither.NONE)
                        .convert("RGB"), dtype=float)[0]
    assert len({tuple(c) for c in mapped}) == 3
    assert np.abs(mapped - rgb[0]).max() < 40


def test_default_video_is_600_frames_at_30_fps(short_run):
    anim = animation_for(short_run, "mp4")
    assert len(anim) == 600 and anim.fps == 30 and anim.size == (960, 720)


def test_mp4_has_the_expected_frames_and_reads_back(saved):
    path = saved / "animation.mp4"
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    assert meta["size"] == (960, 720) and meta["fps"] == pytest.approx(30)
    assert "h264" in meta["codec"]
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(720, 960, 3) for f in reader]
    assert len(frames) == 600
    assert frames[-1].std() > 10


def test_gif_from_the_saved_files(saved):
    out = cli("animate", str(saved), "--video", "gif")
    assert out.returncode == 0, out.stderr
    with Image.open(saved / "animation.gif") as gif:
        assert gif.size == (640, 480)
        durations = [frame.info["duration"] for frame in ImageSequence.Iterator(gif)]
    # 600 frames in 20 s, as the MP4: a GIF holds centiseconds, so 30 and 40 ms that add up to 30 fps (all at
    # 30 ms, before, it played 18 s: 11 % fast against the speed its frames state)
    assert len(durations) == 600 and sum(durations) == 20_000 and set(durations) == {30, 40}
    assert all(abs(sum(durations[:k]) - k * 100 / 3) < 10 for k in range(601))


def test_plot_and_report_remade_from_a_saved_run(saved):
    # The run's own pictures, then the files spoilt: remaking must write them anew, and the same.
    before = {name: np.asarray(Image.open(saved / name)) for name in FIGURES}
    names = list(FIGURES) + ["report.html"]
    for name in names:
        (saved / name).write_bytes(b"spoilt")
        os.utime(saved / name, ns=(0, 0))
    for command in ("plot", "report"):
        out = cli(command, str(saved))
        assert out.returncode == 0, out.stderr
    for name, pixels in before.items():  # the same pictures as the run's, fine transients included
        np.testing.assert_array_equal(np.asarray(Image.open(saved / name)), pixels, err_msg=name)
    page = (saved / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "exercise3" in page
    assert all((saved / n).stat().st_mtime_ns > 0 for n in names)
    assert not [p for p in saved.iterdir() if ".tmp-" in p.name]  # no temporary file left


def test_saved_fine_samples_read_back_exactly(saved, short_run):
    from auvtrack.results.result import Result, read_csv
    from auvtrack.views.panels import picture_times

    loaded = Result.load(saved)
    fine = read_csv(saved / "transient.csv")
    np.testing.assert_array_equal(fine["t"], picture_times(loaded))
    at = loaded.at(fine["t"])
    for name in ("err_x", "u", "psi"):
        np.testing.assert_array_equal(at[name], fine[name])
    # and they are the run's dense output, not an interpolation of the 0.1-s rows
    np.testing.assert_allclose(fine["err_y"], short_run.at(fine["t"])["err_y"], atol=1e-8)
    coarse = np.interp(fine["t"], loaded.t, loaded["err_y"])
    assert np.abs(coarse - fine["err_y"]).max() > 1e-2


def test_report_is_self_contained(short_run):
    page = report_html(short_run)
    assert page.count("<script") >= 3
    import re

    assert not re.search(r"<(script|link|img)[^>]*\b(src|href)=", page)  # nothing loaded from elsewhere
    assert "exercise3" in page and "u, q, r" in page


def _browser():
    chromium, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if not (chromium and driver):
        if os.environ.get("AUVTRACK_REQUIRE_BROWSER"):
            pytest.fail("AUVTRACK_REQUIRE_BROWSER is set but chromium or chromedriver is missing")
        pytest.skip("no headless browser: install Debian's chromium and chromium-driver (.ci/run does)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-quic",
                "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1200,1600"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=opts)


def test_report_in_a_real_browser_offline(saved, tmp_path):
    import json
    import time

    browser = _browser()
    try:
        browser.execute_cdp_cmd("Network.enable", {})
        browser.execute_cdp_cmd("Network.emulateNetworkConditions",
                                {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1})
        browser.get((saved / "report.html").as_uri())
        deadline = time.time() + 30
        while time.time() < deadline:
            n = browser.execute_script("return document.querySelectorAll('.js-plotly-plot .gl-container canvas')"
                                       ".length")
            if n:
                break
            time.sleep(0.2)
        assert n >= 1, "the 3D plot drew no canvas"
        assert browser.execute_script("return document.querySelectorAll('.js-plotly-plot').length") == 3
        errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert not errors, errors
        requests = {json.loads(e["message"])["message"]["params"].get("request", {}).get("url", "")
                    for e in browser.get_log("performance")}
        assert {u for u in requests if u and not u.startswith(("file:", "data:", "blob:"))} == set()
        time.sleep(1.0)
        shot = tmp_path / "plot3d.png"
        plots = browser.find_elements("css selector", ".js-plotly-plot")
        plots[0].screenshot(str(shot))
        with Image.open(shot) as img:
            pixels = np.asarray(img.convert("L"), dtype=float)
        assert pixels.std() > 10, "the 3D plot is blank"
        _check_velocity_plot_shows_the_steady_motion(browser, plots[2], saved, tmp_path / "velocities.png")
    finally:
        browser.quit()


def _check_velocity_plot_shows_the_steady_motion(browser, element, saved, shot):
    """The rendered u panel: its default range is the steady motion, and the curve fills it on screen."""
    from auvtrack.results.result import read_csv

    data = read_csv(saved / "trajectory.csv")
    steady = data["u"][data["t"] >= 0.8]  # after 8 time constants of the gain 10 1/s
    geometry = browser.execute_script(
        "const l = arguments[0]._fullLayout;"
        "return [l.yaxis.range, l.yaxis._offset, l.yaxis._length, l.xaxis.range, l.xaxis._offset, l.xaxis._length,"
        " window.devicePixelRatio];", element)
    (lo, hi), y_off, y_len, (x0, x1), x_off, x_len, ratio = geometry
    assert lo <= steady.min() and steady.max() <= hi <= 2 * steady.max()  # not 0 .. 26 m/s
    element.screenshot(str(shot))
    with Image.open(shot) as img:
        rgb = np.asarray(img.convert("RGB"), dtype=float)
    u_colour = np.array([0x1F, 0x77, 0xB4])
    rows = slice(int(y_off * ratio), int((y_off + y_len) * ratio))
    first = int((x_off + (0.8 - x0) / (x1 - x0) * x_len) * ratio)
    cols = slice(first, int((x_off + x_len) * ratio))
    hits = np.abs(rgb[rows, cols] - u_colour).max(axis=2) < 40
    assert hits.any(), "no u curve drawn in the first panel"
    ys = np.nonzero(hits.any(axis=1))[0]
    # u swings between 0.06 and 0.31 m/s: on the steady range it spans most of the panel's height; on
    # the range of the start-up peak (26 m/s) it would be a flat line a few pixels high.
    assert ys.max() - ys.min() > 0.5 * y_len * ratio


def test_progress_bar_only_on_a_terminal(monkeypatch):
    from auvtrack.cli import progress

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr(sys, "stderr", io.StringIO())
    with progress.progress_bar(10, "frames") as update:
        update(5)
    assert sys.stderr.getvalue() == ""
    term = Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    with progress.progress_bar(10, "rendering", unit="frames") as update:
        for i in range(11):
            update(i)
    assert "rendering" in term.getvalue() and "frames" in term.getvalue()


def test_the_waypoints_marked_are_the_references_or_the_guidances():
    """trajectory.png and the report mark a waypoint reference's points and a path-following run's waypoints (the
    guided runs had none marked: their waypoints are the guidance's, not the reference's)."""
    from types import SimpleNamespace

    from auvtrack.views.panels import waypoints

    points = [[0.0, 0.0, 0.0], [-20.0, 200.0, 10.0], [-100.0, 600.0, 100.0]]
    guided = SimpleNamespace(settings={"controller": {"type": "path-following", "waypoints": points}})
    reference = SimpleNamespace(settings={"document": {"reference": {"path": "waypoints", "points": points}}})
    for result in (guided, reference):
        assert waypoints(result).tolist() == points
    for settings in ({}, {"controller": {"type": "setpoint", "waypoints": points}},
                     {"controller": {"type": "path-following", "waypoints": "broken"}}):
        assert waypoints(SimpleNamespace(settings=settings)).shape == (0, 3)
