"""``auvtrack export DIR --format mcap [--out FILE]``: a saved run as a ROS 2 bag (MCAP), for Foxglove and ros2 bag."""

from __future__ import annotations

import os
from pathlib import Path

from auvtrack.cli.options import path_option

__all__ = ["add_parser", "export"]

FORMATS = ("mcap",)


def add_parser(sub) -> None:
    """Add the ``export`` command to the sub-parsers ``sub`` of ``auvtrack``."""
    cmd = sub.add_parser("export", help="write a saved run as a ROS 2 bag (MCAP: Foxglove, PlotJuggler, ros2 bag)")
    cmd.add_argument("folder", metavar="DIR", help="folder of a run (trajectory.csv, summary.json)")
    cmd.add_argument("--format", choices=FORMATS, default="mcap", help="file format (default mcap: a ROS 2 bag)")
    cmd.add_argument("--out", type=path_option, metavar="FILE",
                     help="the file to write (default DIR/run.mcap, listed among the run folder's own files): a "
                          "new file, or a .mcap bag replaced whole; nothing else is replaced")


def export(args) -> int:
    """Run ``auvtrack export``; returns the exit status (bad input raises ConfigError: exit 2, one line)."""
    from auvtrack.export.mcap_writer import FILE, export_mcap
    from auvtrack.results.folder import RunFolder

    folder = Path(args.folder)
    inside = args.out is None or os.path.abspath(args.out) == os.path.abspath(folder / FILE)
    if inside:  # the run folder's own file: its marker lists it, so a later run there replaces or removes it
        with RunFolder(folder, create=False) as run_folder, run_folder.file(FILE) as tmp:
            done = export_mcap(folder, folder / FILE, target=tmp)
    else:
        done = export_mcap(folder, args.out)
    print(f"wrote {done.path}: {len(done.counts)} topics, {sum(done.counts.values()):,} messages "
          f"({done.samples:,} samples)")
    return 0
