"""Plots, video and report: files written and valid, artists placed where the trajectory says."""

from __future__ import annotations

import io
import os
import shutil
import sys

import imageio_ffmpeg
import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image, ImageSequence

import auvtrack
from auvtrack.animation import Animation, animation_for
from auvtrack.kinematics import j1
from auvtrack.plotting import FIGURES, errors_figure, trajectory_figure, velocities_figure
from auvtrack.report import report_html
from clitools import cli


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
    assert labels == ["centre of gravity", "head E", "reference of E"]
    xs, ys, zs = ax.get_lines()[1].get_data_3d()
    np.testing.assert_array_equal(xs, short_run["xe"])
    np.testing.assert_array_equal(zs, short_run["ze"])
    lo, hi = ax.get_zlim()
    assert lo > hi  # z down drawn down
    spans = [abs(b - a) for a, b in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    np.testing.assert_allclose(spans, spans[0])  # equal scale
    assert ax.get_lines()[2].get_linestyle() == "--"


def test_velocities_figure_shows_v_adr_and_the_free_roll(short_run):
    fig = velocities_figure(short_run)
    titles = [ax.get_title(loc="left") for ax in fig.axes]
    assert any("uncontrolled" in t and "phi" in t for t in titles)
    lin = fig.axes[0].get_lines()[0]
    np.testing.assert_array_equal(lin.get_ydata(), short_run["u"])


def test_errors_figure_log_panel_shows_the_exponential(short_run):
    fig = errors_figure(short_run)
    conv = [ax for ax in fig.axes if "convergence" in ax.get_title(loc="left")][0]
    assert conv.get_yscale() == "log"
    t, norm = conv.get_lines()[0].get_data()
    ok = (t > 0.05) & (norm > 1e-8)
    assert -np.polyfit(t[ok], np.log(norm[ok]), 1)[0] == pytest.approx(10.0, rel=0.01)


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
        # Hull from the CG to E.
        hx, _, _ = anim.hull_line.get_data_3d()
        assert hx[0] == pytest.approx(np.interp(t, short_run.t, short_run["x"]), abs=1e-9)
        assert anim.time_text.get_text() == f"t = {t:7.2f} s"
    assert anim.times[0] == 0.0 and anim.times[-1] == short_run.t[-1]
    frame = anim.frame(0)
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8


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
        assert sum(1 for _ in ImageSequence.Iterator(gif)) == 600


def test_plot_and_report_remade_from_a_saved_run(saved, short_run):
    # Spoil the files first: remaking must write them anew, not leave them as they were.
    names = list(FIGURES) + ["report.html"]
    for name in names:
        (saved / name).write_bytes(b"spoilt")
        os.utime(saved / name, ns=(0, 0))
    for command in ("plot", "report"):
        out = cli(command, str(saved))
        assert out.returncode == 0, out.stderr
    for name in FIGURES:
        fig = FIGURES[name](short_run)
        with Image.open(saved / name) as img:
            assert img.size == tuple(int(round(v)) for v in fig.get_size_inches() * fig.dpi), name
    page = (saved / "report.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "exercise3" in page
    assert all((saved / n).stat().st_mtime_ns > 0 for n in names)
    assert not [p for p in saved.iterdir() if ".tmp-" in p.name]  # no temporary file left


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
        browser.find_elements("css selector", ".js-plotly-plot")[0].screenshot(str(shot))
        with Image.open(shot) as img:
            pixels = np.asarray(img.convert("L"), dtype=float)
        assert pixels.std() > 10, "the 3D plot is blank"
    finally:
        browser.quit()


def test_progress_bar_only_on_a_terminal(monkeypatch):
    from auvtrack import progress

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
