"""A scenario document (the dict ``tomllib`` reads) written back as TOML text.

Enough of TOML for scenario files: tables, arrays of tables, strings,
numbers, booleans and (nested) lists. ``tomllib.loads(dumps(doc)) == doc``
for every such document; comments of the original file are not kept.
"""

from __future__ import annotations

import json
import math
import re

__all__ = ["dumps"]

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(name: str) -> str:
    return name if _BARE_KEY.match(name) else json.dumps(name, ensure_ascii=False)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # a JSON string is a TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _is_table_array(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _table(doc: dict, path: list[str], out: list[str]) -> None:
    plain = [(k, v) for k, v in doc.items() if not isinstance(v, dict) and not _is_table_array(v)]
    for k, v in plain:
        out.append(f"{_key(k)} = {_value(v)}")
    for k, v in doc.items():
        name = ".".join(_key(p) for p in [*path, k])
        if isinstance(v, dict):
            out.extend(["", f"[{name}]"])
            _table(v, [*path, k], out)
        elif _is_table_array(v):
            for item in v:
                out.extend(["", f"[[{name}]]"])
                _table(item, [*path, k], out)


def dumps(document: dict) -> str:
    """TOML text of ``document`` (keys in their order, sub-tables after the plain keys of each table)."""
    out: list[str] = []
    _table(document, [], out)
    return "\n".join(out).lstrip("\n") + "\n"
