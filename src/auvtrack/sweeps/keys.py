"""Dotted scenario keys (``"controller.gain"``, ``"vehicle.thruster[0].max_thrust"``) in a TOML document.

A sweep names what it varies by these keys; a run's values are written into a
copy of the parsed document at them, and the run's scenario is built from it by
the same loader as a file.
"""

from __future__ import annotations

import copy
import re
from typing import Any

from auvtrack.errors import ConfigError

__all__ = ["MISSING", "segments", "get_key", "set_key", "with_values"]

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_-]*)((?:\[\d+\])*)$")
#: What :func:`get_key` returns for a key the document does not hold.
MISSING = object()


def segments(key: str, where: str) -> list[str | int]:
    """The parts of a dotted key: table names and list indices.

    Raises
    ------
    ConfigError
        At ``where``: not a dotted key, or a key of the ``[sweep]`` table itself.
    """
    if not isinstance(key, str) or not key:
        raise ConfigError(where, "expected a dotted scenario key such as \"controller.gain\"")
    out: list[str | int] = []
    for part in key.split("."):
        m = _SEGMENT.match(part)
        if not m:
            raise ConfigError(where, f"not a dotted scenario key: {part!r} (expected e.g. \"controller.gain\" or "
                              "\"vehicle.thruster[0].max_thrust\")")
        out.append(m.group(1))
        out.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    if out[0] == "sweep":
        raise ConfigError(where, "the [sweep] table itself cannot be varied")
    return out


def get_key(document: dict, key: str, where: str = "sweep.vary"):
    """The value at a dotted key of a document, or :data:`MISSING` when absent."""
    node: Any = document
    for seg in segments(key, where):
        if isinstance(seg, int):
            if not isinstance(node, list) or seg >= len(node):
                return MISSING
            node = node[seg]
        elif isinstance(node, dict) and seg in node:
            node = node[seg]
        else:
            return MISSING
    return node


def set_key(document: dict, key: str, value, where: str = "sweep.vary") -> None:
    """Set ``value`` at a dotted key of ``document`` in place, creating missing tables.

    Raises
    ------
    ConfigError
        A part of the key names something that is not a table (or a list, for ``[i]``).
    """
    segs = segments(key, where)
    node: Any = document
    for i, seg in enumerate(segs):
        last = i == len(segs) - 1
        shown = key if last else ".".join(str(s) for s in segs[: i + 1])
        if isinstance(seg, int):
            if not isinstance(node, list) or seg >= len(node):
                raise ConfigError(where, f"{shown}: no entry [{seg}] in the scenario")
        elif not isinstance(node, dict):
            raise ConfigError(where, f"{shown}: its parent is not a table in the scenario")
        if last:
            node[seg] = list(value) if isinstance(value, tuple) else value
        else:
            if isinstance(seg, str) and seg not in node:
                node[seg] = {}
            node = node[seg]


def with_values(base: dict, values: dict[str, Any]) -> dict:
    """A copy of ``base`` with each dotted key set to its value.

    The tables and lists on the path to each key are copied; the rest is
    shared with ``base``, which is never changed (the loader only reads).
    """
    document = dict(base)
    for key, value in values.items():
        node: Any = document
        for seg in segments(key, f'sweep.vary."{key}"')[:-1]:
            try:
                child = node[seg]
            except (KeyError, IndexError, TypeError):
                break  # set_key names what is missing
            if not isinstance(child, (dict, list)):
                break
            node[seg] = child = copy.copy(child)
            node = child
        set_key(document, key, value, f'sweep.vary."{key}"')
    return document
