"""The package's shape: few top-level modules, small modules, no import cycles, docs that name what exists.

These read the source (``ast``), not the running program: an import inside a function counts as
much as one at the top of a module, because either makes the two modules depend on each other.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "auvtrack"
DOCS = Path(__file__).resolve().parents[1] / "docs"
MAX_TOP_LEVEL = 8
MAX_LINES = 400


def _modules() -> dict[str, Path]:
    found = {}
    for path in SRC.rglob("*.py"):
        parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """The auvtrack modules ``name`` imports anywhere in its file (resolved to modules, not names)."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            targets = [f"{base}.{a.name}" for a in node.names] + [base]
        else:
            continue
        for target in targets:
            while target and target not in MODULES:
                target = target.rpartition(".")[0]
            if target and target != name and target != "auvtrack":
                out.add(target)
    return out


def _graph() -> dict[str, set[str]]:
    graph = {name: _imports(name, path) for name, path in MODULES.items()}
    # a package's __init__ importing its own children is how a package says what it offers, not a cycle
    return {n: {d for d in deps if not d.startswith(n + ".")} for n, deps in graph.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_top_of_the_package_holds_at_most_eight_modules():
    top = sorted(p.name for p in SRC.glob("*.py"))
    assert len(top) <= MAX_TOP_LEVEL, top


def test_no_module_is_longer_than_four_hundred_lines():
    long = {n: len(p.read_text().splitlines()) for n, p in MODULES.items()}
    assert {n: k for n, k in long.items() if k > MAX_LINES} == {}


def test_no_import_cycles_at_module_level_or_in_functions():
    assert _cycles(_graph()) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_generic_modules_never_name_a_particular_vehicle():
    """Outside ``vehicles/`` (and the scenario reader's registry lookups), no module imports a vehicle's own code."""
    particular = ("auvtrack.vehicles.remus", "auvtrack.vehicles.bluerov2")
    allowed = ("auvtrack.vehicles",)
    offenders = {
        name: sorted(d for d in deps if d.startswith(particular))
        for name, deps in _graph().items()
        if not name.startswith(allowed)
    }
    assert {n: d for n, d in offenders.items() if d} == {}


def _named_in_architecture() -> list[str]:
    text = (DOCS / "architecture.md").read_text()
    return sorted(set(re.findall(r"`(auvtrack(?:\.[A-Za-z_][A-Za-z0-9_]*)+)`", text)))


@pytest.mark.parametrize("dotted", _named_in_architecture())
def test_every_module_and_symbol_the_architecture_page_names_exists(dotted):
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        module_name = ".".join(parts[:cut])
        if module_name in MODULES or module_name == "auvtrack":
            obj = importlib.import_module(module_name)
            for attr in parts[cut:]:
                assert hasattr(obj, attr), f"{dotted}: {module_name} has no {attr}"
                obj = getattr(obj, attr)
            return
    pytest.fail(f"{dotted}: no such module")


def test_the_architecture_page_names_things():
    assert len(_named_in_architecture()) >= 30
