"""Writing a saved run as a ROS 2 bag in MCAP, the default storage of rosbag2, without ROS.

The run is read back with :func:`auvtrack.results.saved.read_saved` (so a truncated, edited or
foreign folder ends in one line naming the file), its topics built by
:func:`auvtrack.export.topics.topics`, and written by ``mcap_ros2``'s writer: CDR serialisation,
chunks compressed with zstd, message and chunk indexes and the summary section (so readers seek,
and ``ros2 bag info`` counts without reading the messages) are all that library's work.
The file is written beside its name and renamed in when complete: a failure or Ctrl-C leaves the
old file or none, never half of one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import CompressionType
from mcap_ros2.writer import Writer

from auvtrack.errors import ConfigError
from auvtrack.export.msgdefs import definition, schema_name
from auvtrack.export.topics import Topic, topics
from auvtrack.results.folder import MARKER, replaced_file
from auvtrack.results.saved import MAX_SUMMARY_BYTES, read_saved
from auvtrack.scenario.inputs import read_text
from auvtrack.simulation.interrupts import checkpoint

__all__ = ["FILE", "Exported", "export_mcap", "write_mcap", "check_target"]

#: The bag of a run folder (``auvtrack run --mcap``; ``auvtrack export DIR`` without ``--out``).
FILE = "run.mcap"
#: Samples written between two checks for Ctrl-C.
_BLOCK = 200


@dataclass(frozen=True)
class Exported:
    """What :func:`export_mcap` wrote.

    Attributes
    ----------
    path : Path
        The bag.
    samples : int
        Rows of ``trajectory.csv``: the message count of each per-sample topic.
    counts : dict of str to int
        Messages per topic.
    """

    path: Path
    samples: int
    counts: dict[str, int]


def write_mcap(path: str | Path, run: list[Topic]) -> dict[str, int]:
    """Write the topics ``run`` into the MCAP file ``path`` (``ros2`` profile, zstd chunks, all indexes).

    Messages go in time order: each sample's messages on every topic, the once-only topics at their
    first sample. Returns the message count of each topic.
    """
    with open(path, "wb") as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD)
        schemas = {kind: writer.register_msgdef(schema_name(kind), definition(kind))
                   for kind in dict.fromkeys(topic.type for topic in run)}
        longest = max(len(topic.messages) for topic in run)
        for start in range(0, longest, _BLOCK):
            checkpoint()
            for i in range(start, min(start + _BLOCK, longest)):
                for topic in run:
                    if i < len(topic.messages):
                        writer.write_message(topic.name, schemas[topic.type], topic.messages[i],
                                             log_time=topic.stamps[i], publish_time=topic.stamps[i], sequence=i)
        writer.finish()
    return {topic.name: len(topic.messages) for topic in run}


def check_target(path: str | Path) -> Path:
    """``path`` if a bag can be written there: its folder exists and is writable, and what is there, if
    anything, is a bag (``.mcap``) that may be replaced whole.

    Nothing else is replaced: not a folder, a device, a FIFO or a link (``/dev/null`` was replaced by a
    file), not a file of another kind (a scenario, a CSV), and nothing in a run folder (its files are
    the run's: ``--out RUN/trajectory.csv`` replaced the run's data with the bag).

    Raises
    ------
    ConfigError
        Naming ``path`` and what is wrong with it.
    """
    path = Path(path)
    parent = path.parent
    if path.is_dir():
        raise ConfigError("", f"{path}: is a folder; give a file name, e.g. {path / FILE}")
    if path.is_symlink() or (path.exists() and not path.is_file()):
        kind = "a symbolic link" if path.is_symlink() else "not a regular file (a device, a FIFO or a socket)"
        raise ConfigError("", f"{path}: is {kind}; not replaced: give the name of a new file or of a .mcap bag")
    if (parent / MARKER).is_file():
        raise ConfigError("", f"{path}: is in the run folder {parent}, whose files are the run's; give a file "
                              f"outside it (without --out, the bag goes to {parent / FILE})")
    if path.exists() and path.suffix.lower() != ".mcap":
        raise ConfigError("", f"{path}: exists and is not a bag (.mcap); not replaced: give another name")
    if not parent.is_dir():
        what = f"{parent} is not a folder" if parent.exists() else f"folder {parent} does not exist"
        raise ConfigError("", f"{path}: cannot write: {what}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ConfigError("", f"{path}: cannot write: folder {parent} is not writable")
    return path


def export_mcap(folder: str | Path, out: str | Path, *, target: Path | None = None) -> Exported:
    """Export the saved run in ``folder`` as the ROS 2 bag ``out``.

    Parameters
    ----------
    folder : path
        A folder written by ``auvtrack run`` (``trajectory.csv``, ``summary.json``).
    out : path
        The bag to write (``.mcap``); replaced whole if it exists.
    target : Path, optional
        Where to write the bytes instead of beside ``out`` (a temporary file the caller renames, as a
        run folder's :meth:`~auvtrack.results.folder.RunFolder.file` gives).

    Returns
    -------
    Exported

    Raises
    ------
    ConfigError
        ``folder`` is not a complete saved run of auvtrack, or ``out`` cannot be written (one line naming
        the file and what is wrong).
    """
    folder = Path(folder)
    saved = read_saved(folder)  # checks every column and summary.json first
    summary = read_text(folder / "summary.json", MAX_SUMMARY_BYTES, what="the file")
    run = topics(saved["data"], saved["settings"], summary)
    if target is not None:
        counts = write_mcap(target, run)
    else:
        with replaced_file(check_target(out)) as tmp:
            counts = write_mcap(tmp, run)
    return Exported(Path(out), int(saved["data"]["t"].size), counts)
