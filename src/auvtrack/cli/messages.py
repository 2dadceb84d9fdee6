"""What the command says when it stops: exit statuses and the one line of an error."""

from __future__ import annotations

from pathlib import Path

from auvtrack.errors import ConfigError
from auvtrack.results.folder import OutputRefused

__all__ = ["EXIT_INTERNAL", "EXIT_BAD_INPUT", "EXIT_FAILED", "EXIT_INTERRUPTED", "MAX_MESSAGE", "one_line",
           "error_line"]

EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_INTERRUPTED = 130
MAX_MESSAGE = 400  #: characters of an error line


def one_line(text: str, tail: str = "") -> str:
    """``text`` on one line, cut at a word boundary to at most :data:`MAX_MESSAGE` characters, then ``tail``."""
    text = " ".join(text.split())
    if len(text) > MAX_MESSAGE:  # cut at a word boundary, never mid-word
        cut = text[: MAX_MESSAGE - 3]
        space = cut.rfind(" ")
        text = (cut[:space] if space > MAX_MESSAGE // 2 else cut).rstrip(" ,;:(") + "..."
    return text + tail


def error_line(source: str | None, exc: ConfigError) -> str:
    """``error: FILE: key: what is wrong`` on one line (FILE when the scenario is a file, or the built-in scenario's
    name when the error is one of its keys: ``error: remus100-zigzag: controller.execute_s: ...``)."""
    text = str(exc)
    if source and not isinstance(exc, OutputRefused) and (source.endswith(".toml") or Path(source).exists()):
        return one_line(f"error: {source}: {text}")
    if source and exc.key and not isinstance(exc, OutputRefused):
        from auvtrack.scenario.bundled import builtin_names

        if source in builtin_names():
            return one_line(f"error: {source}: {text}")
    return one_line(f"error: {text}")
