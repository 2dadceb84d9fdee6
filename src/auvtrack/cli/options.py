"""Value types of the command line's options: argparse names the option when one refuses a value."""

from __future__ import annotations

import argparse
import math

__all__ = ["positive", "path_option"]


def positive(text: str) -> float:
    """An option value that must be a finite number > 0 (argparse names the option)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def path_option(text: str) -> str:
    """An option value that names a file or folder: not empty (``--out ''`` once fell back to the default)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty name: give a folder or file")
    return text
