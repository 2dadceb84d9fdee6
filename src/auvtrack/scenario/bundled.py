"""The scenarios shipped with the package: names and TOML text, without reading or checking them.

Light on purpose (standard library only): ``auvtrack list`` and ``auvtrack
show`` answer from here without importing NumPy, SciPy or SymPy.
"""

from __future__ import annotations

import tomllib
from importlib import resources

from auvtrack.errors import ConfigError

__all__ = ["builtin_names", "builtin_text", "builtin_description", "unknown_scenario"]


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the package."""
    folder = resources.files("auvtrack.scenario") / "builtin"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_text(name: str) -> str:
    """The TOML text of a built-in scenario."""
    if name not in builtin_names():
        raise unknown_scenario(name)
    return (resources.files("auvtrack.scenario") / "builtin" / f"{name}.toml").read_text(encoding="utf-8")


def builtin_description(name: str) -> str:
    """The ``description`` of a built-in scenario, as written in its file."""
    return str(tomllib.loads(builtin_text(name)).get("description", ""))


def unknown_scenario(name: str) -> ConfigError:
    """The error for a name that is neither a built-in nor a file, with the built-in it most likely means."""
    import difflib

    names = builtin_names()
    close = difflib.get_close_matches(name.lower(), names, n=1, cutoff=0.6)
    hint = f"did you mean {close[0]!r}? " if close else ""
    # the names themselves are not listed: all 20 made the line too long to be read (and it was cut)
    return ConfigError("", f"unknown scenario {name!r}: neither a file nor one of the {len(names)} built-ins "
                           f"({hint}auvtrack list shows them)")
