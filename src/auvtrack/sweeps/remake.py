"""``plot`` and ``report`` on a sweep's folder: its picture and page made again from its files.

A sweep's folder holds ``sweep.json`` (the sweep and its fingerprint) and the
chunk files; :func:`remake` reads them exactly as a resumed sweep does (every
chunk checked to be this sweep's) and writes ``sweep.png`` (``plot``) or
``sweep.png`` and ``report.html`` (``report``) again. Nothing else is touched:
a sweep's folder never receives a run's files.
"""

from __future__ import annotations

import json
from pathlib import Path

from auvtrack.errors import ConfigError
from auvtrack.results.folder import OutputRefused, holds_sweep
from auvtrack.rules import plain_values

__all__ = ["is_sweep_folder", "remake"]

is_sweep_folder = holds_sweep  # the one rule, where run folders are kept (results/folder.py)


def remake(folder: str | Path, command: str = "report") -> list[str]:
    """Write ``sweep.png`` (``plot``), or it and ``report.html`` (``report``), from a sweep folder's files.

    Parameters
    ----------
    folder : path
        A folder ``auvtrack sweep`` wrote.
    command : {"plot", "report"}

    Returns
    -------
    list of str
        The files written.

    Raises
    ------
    ConfigError
        Not a sweep folder, an unreadable ``sweep.json``, or a chunk that is not this sweep's.
    """
    from auvtrack.sweeps.engine import ok_metrics_only, spec_from_identity
    from auvtrack.sweeps.outputs import sweep_summary, write_outputs
    from auvtrack.sweeps.store import OWN_FILES, ChunkStore, sweep_folder

    folder = Path(folder)
    marker = folder / "sweep.json"
    if not marker.is_file() or marker.is_symlink():
        raise OutputRefused(folder, "not a sweep's folder (no sweep.json)")
    try:
        held = plain_values(json.loads(marker.read_text(encoding="utf-8")))
    except (OSError, ValueError) as exc:  # a ConfigError of plain_values too
        raise OutputRefused(marker, f"unreadable ({exc})") from None
    name = str(held["scenario"]) if isinstance(held, dict) and isinstance(held.get("scenario"), str) else "sweep"
    try:
        spec = spec_from_identity(held, name)
    except ConfigError as exc:  # name the file
        raise OutputRefused(marker, str(exc).removeprefix("sweep.json: ")) from None
    with sweep_folder(folder) as target:
        store = ChunkStore(folder, held, admitted=True, columns=spec.columns())
        frame = ok_metrics_only(store.read(), spec)
        summary = sweep_summary(frame, spec, wall_time=0.0, made=0, skipped=len(frame), workers=0,
                                interrupted=False)
        previous = folder / "summary.json"
        try:
            summary = {**summary, **{k: v for k, v in json.loads(previous.read_text(encoding="utf-8")).items()
                                     if k in ("made_now", "skipped_already_done", "workers", "wall_time_s",
                                              "runs_per_second", "kernel_ready_s", "start_up_s")}}
        except (OSError, ValueError, AttributeError):
            pass
        only = ("sweep.png",) if command == "plot" else ("sweep.png", "report.html")
        written = write_outputs(folder, frame, spec, summary, only=only)
        for name in OWN_FILES:  # the marker keeps listing every file of the sweep (none is removed)
            if name != "chunks" and (folder / name).is_file():
                target.record(name)
    return written
