"""The results folder of a sweep: one Parquet file per finished chunk, then the tables.

``DIR/chunks/part-FIRST-COUNT.parquet`` is written (atomically) as soon as its
chunk finishes, so a crash loses at most the chunks in flight; a re-run of the
same sweep reads which runs are there and makes only the others.
``DIR/sweep.json`` holds the fingerprint of the sweep (its whole document), so
that the rows of a different sweep are never mixed in.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from auvtrack.errors import ConfigError

__all__ = ["ChunkStore", "fingerprint", "OWN_FILES", "sweep_folder"]

#: Files of a sweep folder that auvtrack writes (and may replace).
OWN_FILES = ("sweep.json", "chunks", "runs.parquet", "runs.csv", "sweep.png", "summary.json", "report.html")


def sweep_folder(folder: str | Path, force: bool = False):
    """The sweep's output folder with the protection of a run's (:class:`~auvtrack.results.folder.RunFolder`).

    A new, empty or sweep folder of auvtrack is used; a foreign non-empty one
    is refused unless ``force``; the folder is locked while the sweep writes
    (a second sweep into it is refused). A folder holding ``sweep.json`` (a
    sweep, whose fingerprint :class:`ChunkStore` then checks) is accepted.
    """
    from auvtrack.results.folder import RunFolder

    files = tuple(f for f in OWN_FILES if f != "chunks")
    return RunFolder(folder, force=force or (Path(folder) / "sweep.json").is_file(), own=files,
                     folders=("chunks",), kind="sweep")


def fingerprint(document: dict) -> str:
    """SHA-256 of a document's canonical JSON: equal for equal sweeps."""
    text = json.dumps(document, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def atomic_write(path: Path, write) -> None:
    """Call ``write(tmp)`` on a temporary path beside ``path``, then move it into place."""
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.tmp-", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


class ChunkStore:
    """Chunk files of one sweep in a folder.

    Parameters
    ----------
    folder : path
        ``DIR``; created if absent.
    identity : dict
        ``{"fingerprint": ..., "scenario": ..., "runs_total": ...}`` of the sweep.
    admitted : bool
        A :func:`sweep_folder` already accepted the folder (its contents are not checked again here).

    Raises
    ------
    ConfigError
        ``DIR`` holds another sweep, or files that are not a sweep's.
    """

    def __init__(self, folder: str | Path, identity: dict[str, Any], admitted: bool = False):
        self.folder = Path(folder)
        self.chunks = self.folder / "chunks"
        marker = self.folder / "sweep.json"
        if marker.is_file():
            try:
                held = json.loads(marker.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise ConfigError("--out", f"{marker}: unreadable ({exc})") from None
            if held.get("fingerprint") != identity["fingerprint"]:
                raise ConfigError("--out", f"{self.folder} holds the results of a different sweep (scenario "
                                  f"{held.get('scenario')!r}); give another --out or remove that folder")
        elif self.folder.exists() and not admitted:
            if not self.folder.is_dir():
                raise ConfigError("--out", f"{self.folder} is not a folder")
            if any(self.folder.iterdir()):
                raise ConfigError("--out", f"{self.folder} is not empty and not a sweep folder of auvtrack: "
                                  "give a new or empty folder")
        self.chunks.mkdir(parents=True, exist_ok=True)
        if not marker.is_file():
            atomic_write(marker, lambda p: p.write_text(json.dumps(identity, indent=2) + "\n", encoding="utf-8"))

    def files(self) -> list[Path]:
        return sorted(self.chunks.glob("part-*.parquet"))

    def done(self) -> set[int]:
        """Indices of the runs already in the folder."""
        import pyarrow.parquet as pq

        out: set[int] = set()
        for f in self.files():
            out.update(pq.read_table(f, columns=["run"]).column("run").to_pylist())
        return out

    def write(self, rows: list[dict[str, Any]]) -> Path:
        """Write one finished chunk's rows; return the file."""
        import pandas as pd

        first = min(r["run"] for r in rows)
        path = self.chunks / f"part-{first:09d}-{len(rows)}.parquet"
        frame = pd.DataFrame(rows)
        atomic_write(path, lambda p: frame.to_parquet(p, index=False))
        return path

    def read(self):
        """Every row in the folder as one DataFrame, ordered by run."""
        import pandas as pd

        frames = [pd.read_parquet(f) for f in self.files()]
        if not frames:
            return pd.DataFrame({"run": pd.Series([], dtype="int64")})
        frame = pd.concat(frames, ignore_index=True)
        return frame.drop_duplicates("run", keep="last").sort_values("run", ignore_index=True)
