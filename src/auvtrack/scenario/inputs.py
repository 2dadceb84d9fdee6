"""Reading a user's file with bounded work: regular files only, with a size cap.

A FIFO, a device (``/dev/zero``, also behind a symbolic link) or a folder is
refused at once, before it is opened (opening a FIFO blocks, reading a device
never ends); a file larger than the cap is refused before it is read.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from auvtrack.errors import ConfigError

__all__ = ["read_text", "MAX_SCENARIO_BYTES"]

MAX_SCENARIO_BYTES = 256_000  #: a scenario is a few kB; Python's TOML parser reads about 0.5 MB/s


def read_text(path: str | Path, limit: int = MAX_SCENARIO_BYTES, what: str = "file") -> str:
    """The UTF-8 text of a regular file of at most ``limit`` bytes.

    Parameters
    ----------
    path : path
    limit : int
        Largest size accepted, bytes.
    what : str
        What the file is, for messages.

    Raises
    ------
    ConfigError
        Naming what is wrong (the caller adds the path).
    """
    try:
        info = os.stat(path)  # follows links: a link to /dev/zero is a device
    except OSError as exc:
        raise ConfigError("", f"cannot read {what}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = "a folder" if stat.S_ISDIR(info.st_mode) else "not a regular file (a FIFO, socket or device)"
        raise ConfigError("", f"cannot read {what}: it is {kind}")
    if info.st_size > limit:
        raise ConfigError("", f"cannot read {what}: {info.st_size} bytes, more than the {limit}-byte limit")
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)  # never blocks, even if replaced by a FIFO meanwhile
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                raise ConfigError("", f"cannot read {what}: not a regular file")
            data = fh.read(limit + 1)
    except OSError as exc:
        raise ConfigError("", f"cannot read {what}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise ConfigError("", f"cannot read {what}: more than the {limit}-byte limit")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError("", f"cannot read {what}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
