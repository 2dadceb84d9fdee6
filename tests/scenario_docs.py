"""Documents of built-in scenarios with some tables changed, for tests that build scenarios from dicts."""

from __future__ import annotations

import tomllib

from auvtrack.scenario.reader import builtin_text


def document(name: str, **changes) -> dict:
    """The document of a built-in scenario with some tables changed: ``changes = {"vehicle.dynamics": {...}}``."""
    doc = tomllib.loads(builtin_text(name))
    for table, values in changes.items():
        target = doc
        for part in table.split("."):
            target = target.setdefault(part, {})
        target.update(values)
    return doc
