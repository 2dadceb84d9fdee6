"""Reading one TOML table with checks: types, lengths, finiteness, unknown keys.

Every problem becomes a :class:`~auvtrack.errors.ConfigError` naming the
dotted key, so that the command line can print ``error: FILE: key: what``.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.rules import check_magnitude, is_number
from auvtrack.rules import number as _number

__all__ = ["Table", "suggest"]

_MISSING = object()


_is_number = is_number


class Table:
    """A view of one TOML table that records which keys were read.

    Parameters
    ----------
    data : mapping
        The table's content.
    prefix : str
        Its dotted name (``"reference"``) for messages.
    """

    def __init__(self, data: Any, prefix: str):
        if not isinstance(data, Mapping):
            raise ConfigError(prefix, f"expected a table, got {type(data).__name__}")
        self.data = data
        self.prefix = prefix
        self.used: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default=_MISSING):
        self.used.add(name)
        if name not in self.data:
            if default is _MISSING:
                self.refuse_misspelt(name)
                raise ConfigError(self.key(name), "missing")
            return default
        return self.data[name]

    def refuse_misspelt(self, *names: str) -> None:
        """Before "missing": refuse a key of the table that was probably meant to be one of ``names``."""
        unread = [k for k in self.data if k not in self.used and isinstance(k, str)]
        for key in unread:
            close = difflib.get_close_matches(key, names, n=1, cutoff=0.6)
            if close:
                raise ConfigError(self.key(key), f"unknown key (did you mean {close[0]!r}?)")

    def table(self, name: str, required: bool = False) -> Table:
        value = self.raw(name, _MISSING if required else {})
        return Table(value, self.key(name))

    def number(self, name: str, default=_MISSING, *, positive: bool = False, minimum: float | None = None) -> float:
        return _number(self.raw(name, default), self.key(name), positive=positive, minimum=minimum)

    def vector(self, name: str, n: int, default=_MISSING) -> tuple[float, ...]:
        v = self.raw(name, default)
        if not isinstance(v, (list, tuple)) or len(v) != n:
            raise ConfigError(self.key(name), f"expected a list of {n} numbers, got {v!r}")
        out = []
        for i, item in enumerate(v):
            if not _is_number(item) or not math.isfinite(float(item)):
                raise ConfigError(f"{self.key(name)}[{i}]", f"expected a finite number, got {item!r}")
            out.append(check_magnitude(f"{self.key(name)}[{i}]", float(item)))
        return tuple(out)

    def string(self, name: str, default=_MISSING, *, choices: Iterable[str] | None = None) -> str:
        v = self.raw(name, default)
        if not isinstance(v, str):
            raise ConfigError(self.key(name), f"expected a string, got {v!r}")
        if choices is not None:
            choices = list(choices)
            if v not in choices:
                valid = ", ".join(choices)
                raise ConfigError(self.key(name), f"unknown value {v!r}{suggest(v, choices)} (valid: {valid})")
        return v

    def boolean(self, name: str, default=_MISSING) -> bool:
        v = self.raw(name, default)
        if not isinstance(v, bool):
            raise ConfigError(self.key(name), f"expected true or false, got {v!r}")
        return v

    def finish(self, elsewhere: Mapping[str, str] | None = None, expected: Iterable[str] = ()) -> None:
        """Refuse keys that were never read, with a "did you mean" among the table's keys.

        Parameters
        ----------
        elsewhere : mapping of str to str, optional
            Keys valid in other variants of this table, with the reason they
            do not apply here (``"not used with path = 'circle'"``).
        expected : iterable of str, optional
            Keys the table takes that were not read (optional ones left out): suggested too.
        """
        elsewhere = elsewhere or {}
        self.used.update(k for k in expected if k in self.data)
        known = sorted(self.used | set(elsewhere) | set(expected))
        for name in self.data:
            if name in self.used:
                continue
            if name in elsewhere:
                raise ConfigError(self.key(name), elsewhere[name])
            raise ConfigError(self.key(name), f"unknown key{suggest(name, known)}")


def suggest(word: str, options: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the option closest to ``word``, or ``""``."""
    close = difflib.get_close_matches(str(word), list(options), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
