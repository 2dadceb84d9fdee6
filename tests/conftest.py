"""Shared fixtures: simulations are run once per session and reused; one saved run serves every reader."""

from __future__ import annotations

import functools

import pytest
from hypothesis import settings

import auvtrack
from clitools import cli_process

# No timing assertions in unit tests: Hypothesis' per-example deadline fails on a loaded machine.
settings.register_profile("auvtrack", deadline=None)
settings.load_profile("auvtrack")


def pytest_collection_modifyitems(items):
    """Tests that read the shared saved run go to one xdist worker, so the run is made once."""
    for item in items:
        if "saved_run" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("saved_run"))


@functools.cache
def _run(name: str, **overrides):
    return auvtrack.simulate(auvtrack.load(name).with_simulation(**overrides))


@pytest.fixture(scope="session")
def run_scenario():
    """``run_scenario(name, **simulation_overrides) -> Result``, cached."""
    return _run


@pytest.fixture(scope="session")
def saved_run(tmp_path_factory):
    """``(completed, folder)``: ``auvtrack run --t-final 30`` typed in an empty folder, as a real process.

    The end-to-end run of the default scenario with every output (MP4 included), made once; the
    tests that only read a saved run (pictures, remaking plots, the report in a browser) share it.
    """
    cwd = tmp_path_factory.mktemp("e2e")
    out = cli_process("run", "--t-final", "30", cwd=cwd)
    assert out.returncode == 0, out.stderr
    return out, cwd / "out" / "exercise3"


@pytest.fixture(autouse=True)
def no_internal_error(request, monkeypatch):
    """Fail any test whose input reaches the command line's last-resort handler (a bug, not a user's error).

    In-process calls are recorded here; commands run as subprocesses inherit
    AUVTRACK_RAISE_INTERNAL_ERRORS and print the traceback that tests look for.
    """
    import auvtrack.cli.main as cli

    if request.node.get_closest_marker("internal_error_expected") is None:
        monkeypatch.setenv("AUVTRACK_RAISE_INTERNAL_ERRORS", "1")

    calls = []
    original = cli.internal_error

    def record(exc):
        calls.append(exc)
        return original(exc)

    monkeypatch.setattr(cli, "internal_error", record)
    yield
    if request.node.get_closest_marker("internal_error_expected") is None:
        assert not calls, f"an input reached the last-resort handler: {calls[0]!r}"


@pytest.fixture(scope="module", autouse=True)
def quick_pictures(request):
    """In a module marked ``quick_pictures``: every picture is built and drawn, but not laid out nor rendered.

    For the modules whose subject is a run's data, its files and its refusals, not how its pictures look:
    the figures are made from the run as always and drawn without rendering (every artist's draw code runs,
    so a picture that cannot be drawn still fails), and each is saved as a small placeholder PNG. Laying out
    and rendering the text of a panel figure is 0.8-1 s of Matplotlib; the modules that test the pictures
    themselves (test_pictures, each kind's own run test) render them in full.
    """
    if request.node.get_closest_marker("quick_pictures") is None:
        yield
        return
    import io

    from matplotlib.figure import Figure
    from PIL import Image

    placeholder = io.BytesIO()
    Image.new("RGB", (8, 8), "white").save(placeholder, format="PNG")

    def savefig(self, fname, *args, **kwargs):
        self.draw_without_rendering()
        if hasattr(fname, "write"):
            fname.write(placeholder.getvalue())
        else:
            with open(fname, "wb") as f:
                f.write(placeholder.getvalue())

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Figure, "savefig", savefig)
        patch.setattr(Figure, "tight_layout", lambda self, *args, **kwargs: None)
        yield
