"""A scenario's text and its TOML document: a built-in name or a file, read with bounded work."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path as FsPath

from auvtrack.errors import ConfigError
from auvtrack.rules import plain_values
from auvtrack.scenario.bundled import builtin_names, builtin_text, unknown_scenario
from auvtrack.scenario.inputs import read_text

__all__ = ["read_document", "source_text", "parse_toml", "MAX_KEY_PARTS"]


def read_document(name_or_path: str) -> tuple[dict, str]:
    """The parsed TOML document of a built-in scenario or a file, and its name (not validated).

    Raises
    ------
    ConfigError
        Unknown name, unreadable or malformed file.
    """
    text, name = source_text(name_or_path)
    return parse_toml(text), name


def source_text(name_or_path: str) -> tuple[str, str]:
    """``(text, name)`` of a built-in scenario or of a scenario file (regular, at most 256 kB)."""
    if name_or_path in builtin_names():
        return builtin_text(name_or_path), name_or_path
    path = FsPath(name_or_path)
    if path.suffix != ".toml" and not path.exists():
        raise unknown_scenario(name_or_path)
    return read_text(path).removeprefix("\ufeff"), path.stem  # a UTF-8 byte-order mark (some editors write one)


MAX_KEY_PARTS = 64  #: dotted parts of one key or table header (Python's TOML parser is quadratic in them)
_KEY_DOT = re.compile(r"""(?<=[A-Za-z_\-"'\]])\s*\.\s*(?=[A-Za-z_\-"'\[])""")


def parse_toml(text: str) -> dict:
    """The document of a TOML text; malformed or absurdly nested text is a ConfigError."""
    for lineno, row in enumerate(text.splitlines(), start=1):
        if len(_KEY_DOT.findall(row)) >= MAX_KEY_PARTS:  # a dot between key characters, not in a number
            raise ConfigError("", f"malformed TOML: line {lineno}: a key of more than {MAX_KEY_PARTS} dotted parts")
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"malformed TOML: {exc}") from None
    except ValueError as exc:  # Python's own limit on converting digits: an integer of over 4300 was an internal error
        raise ConfigError("", f"malformed TOML: {str(exc).split(';')[0]}") from None
    except RecursionError:
        raise ConfigError("", "malformed TOML: nested too deeply") from None
    return plain_values(document)
