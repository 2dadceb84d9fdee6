"""The one registry of paths and attitudes a scenario file can name.

A path or an attitude is registered where it is defined (``references.py``),
with the keys of ``[reference]`` it reads; the scenario reader, ``check``,
the "not used with path = ..." messages and the documentation test all read
this registry. Adding a path is its class (or factory) and one
:func:`register` line, plus its entry in ``docs/scenarios.md``.

A key's default is the default of the builder's argument (one source); a
key without one is required.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["Key", "Kind", "PATHS", "ATTITUDES", "register", "REQUIRED"]

#: The marker of a key without a default.
REQUIRED: Any = inspect.Parameter.empty


@dataclass(frozen=True)
class Key:
    """One key of ``[reference]``.

    Attributes
    ----------
    name : str
        The key as written in the file.
    kind : str
        How the reader takes it: ``"number"``, ``"vector"`` (3 numbers),
        ``"expression"`` (a number or an expression of t) or ``"raw"`` (as
        TOML gives it; the builder checks it).
    argument : str
        The builder's argument it goes to (default: ``name``).
    """

    name: str
    kind: str = "number"
    argument: str = ""

    @property
    def arg(self) -> str:
        return self.argument or self.name


@dataclass(frozen=True)
class Kind:
    """A registered path or attitude: its name in files, its builder and its keys."""

    name: str
    build: Callable[..., Any]
    keys: tuple[Key, ...]
    wants_keys: bool = False

    def default(self, key: Key) -> Any:
        """The builder's default for ``key`` (:data:`REQUIRED` when it has none)."""
        return inspect.signature(self.build).parameters[key.arg].default


PATHS: dict[str, Kind] = {}
ATTITUDES: dict[str, Kind] = {}


def register(table: dict[str, Kind], name: str, *keys: Key | str, wants_keys: bool = False):
    """Decorator: register a class or factory in ``table`` (:data:`PATHS` or :data:`ATTITUDES`).

    Parameters
    ----------
    table : dict
    name : str
        The value of ``path = ...`` or ``attitude = ...``.
    *keys : Key or str
        The keys it reads (a str is a number key of that name).
    wants_keys : bool
        Pass ``keys=(dotted names)`` to the builder (expressions name their keys in messages).
    """
    spec = tuple(Key(k) if isinstance(k, str) else k for k in keys)

    def decorate(build):
        table[name] = Kind(name, build, spec, wants_keys)
        return build

    return decorate
