"""The code shown in the README and the package docstring runs as shown."""

from __future__ import annotations

import re
from pathlib import Path

import auvtrack

ROOT = Path(__file__).resolve().parent.parent


def test_readme_python_blocks_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), flags=re.S)
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})  # the project's own documentation, not user input
    assert "det Sh = 0.25" in capsys.readouterr().out


def test_package_docstring_example_runs():
    code = auvtrack.__doc__.split("Typical use::")[1]
    namespace: dict = {}
    exec(compile("\n".join(line[4:] for line in code.splitlines()), "auvtrack", "exec"), namespace)
    assert "position_error_m" in namespace["result"].summary()["metrics"]


def test_readme_names_every_builtin_scenario():
    text = (ROOT / "README.md").read_text()
    for name in auvtrack.builtin_names():
        assert f"auvtrack run {name}" in text


def test_docs_scenarios_lists_every_path_and_attitude():
    from auvtrack.scenario.reader import ATTITUDES, PATHS

    text = (ROOT / "docs" / "scenarios.md").read_text()
    for name in PATHS + ATTITUDES:
        assert f"`{name}`" in text
