"""The results folder of a sweep: one Parquet file per finished chunk, then the tables.

``DIR/chunks/part-FIRST-COUNT.parquet`` is written (atomically) as soon as its
chunk finishes, so a crash loses at most the chunks in flight; a re-run of the
same sweep reads which runs are there and makes only the others.

A chunk belongs to a sweep by the sweep's fingerprint (:func:`fingerprint` of
its document, varied keys, runs and seed), kept in the chunk's Parquet metadata
(key :data:`FINGERPRINT_KEY`) and in ``DIR/sweep.json``. On resuming, every
chunk file is checked: a regular file, a readable Parquet table of this
sweep's fingerprint and columns, whole-number run ids within ``0 .. N-1``.
Anything else is refused, naming the file and what is wrong; nothing is
adopted, replaced or removed.

A folder holds one kind of thing: a sweep never writes into a run's folder
(one holding ``trajectory.csv`` or a run's marker), even with ``--force``.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import tempfile
from pathlib import Path
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.results.folder import MARKER, OutputRefused
from auvtrack.simulation import interrupts

__all__ = ["ChunkStore", "fingerprint", "OWN_FILES", "sweep_folder", "FINGERPRINT_KEY", "REQUIRED_COLUMNS", "numeric"]

#: Files of a sweep folder that auvtrack writes (and may replace).
OWN_FILES = ("sweep.json", "chunks", "runs.parquet", "runs.csv", "sweep.png", "summary.json", "report.html")
#: Key of the sweep's fingerprint in the metadata of each chunk's Parquet schema.
FINGERPRINT_KEY = b"auvtrack.sweep.fingerprint"
#: Columns every chunk of every sweep has (besides the varied values).
REQUIRED_COLUMNS = ("run", "grid", "sample", "status", "message")
_MAX_MARKER_BYTES = 10_000_000  # sweep.json holds the whole scenario document: at most a few hundred kB
_REMAKE = "remove it, and the same command makes its runs again"


def _run_folder_files(folder: Path) -> str | None:
    """What shows that ``folder`` holds a run of auvtrack (not a sweep), or None."""
    try:
        if (folder / "trajectory.csv").exists() or (folder / "trajectory.csv").is_symlink():
            return "trajectory.csv"
        marker = folder / MARKER
        if marker.is_file() and marker.stat().st_size < 100_000:
            data = json.loads(marker.read_text(encoding="utf-8"))
            if isinstance(data, dict) and data.get("written_by") == "auvtrack" and data.get("kind", "run") == "run":
                return f"{MARKER} of a run"
    except (OSError, ValueError):
        return None
    return None


def sweep_folder(folder: str | Path, force: bool = False):
    """The sweep's output folder with the protection of a run's (:class:`~auvtrack.results.folder.RunFolder`).

    A new, empty or sweep folder of auvtrack is used; a foreign non-empty one
    is refused unless ``force``; a run's folder is refused even with ``force``
    (a folder holds one kind of thing); the folder is locked while the sweep
    writes (a second sweep into it is refused). A folder holding ``sweep.json``
    (a sweep, whose fingerprint :class:`ChunkStore` then checks) is accepted.

    Raises
    ------
    OutputRefused
        On entering (or here, for a run's folder).
    """
    from auvtrack.results.folder import RunFolder

    path = Path(folder)
    if path.is_dir():
        run = _run_folder_files(path)
        if run is not None:
            raise OutputRefused(path, f"holds a run of auvtrack ({run}): a sweep never writes into a run's folder, "
                                "even with --force; give another --out")
        if os.path.lexists(path / "sweep.json"):
            _regular(path / "sweep.json", "sweep.json")
    files = tuple(f for f in OWN_FILES if f != "chunks")
    return RunFolder(folder, force=force or (path / "sweep.json").is_file(), own=files,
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


def _regular(path: Path, what: str) -> int:
    """The size of ``path``, a regular file that is not a link; else an :class:`OutputRefused` naming it."""
    try:
        st = os.lstat(path)
    except OSError as exc:
        raise OutputRefused(path, f"cannot read it: {exc.strerror or exc}") from None
    then = _REMAKE if what == "chunk file" else "remove it, and the same command writes it again"
    if stat.S_ISLNK(st.st_mode):
        raise OutputRefused(path, f"is a symbolic link, not a {what} auvtrack wrote; {then}")
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise OutputRefused(path, f"is {kind}, not a {what} auvtrack wrote; {then}")
    return st.st_size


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
    columns : sequence of str
        The varied-value columns every chunk of this sweep has.

    Raises
    ------
    ConfigError
        ``DIR`` holds another sweep, or files that are not a sweep's.
    """

    def __init__(self, folder: str | Path, identity: dict[str, Any], admitted: bool = False,
                 columns: tuple[str, ...] | list[str] = ()):
        self.folder = Path(folder)
        self.chunks = self.folder / "chunks"
        self.identity = identity
        self.columns = tuple(columns)
        marker = self.folder / "sweep.json"
        if os.path.lexists(marker):
            size = _regular(marker, "sweep.json")
            if size > _MAX_MARKER_BYTES:
                raise OutputRefused(marker, f"{size:,} bytes: not a sweep.json auvtrack wrote")
            try:
                held = json.loads(marker.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise OutputRefused(marker, f"unreadable ({exc})") from None
            if not isinstance(held, dict) or held.get("fingerprint") != identity["fingerprint"]:
                shown = held.get("scenario") if isinstance(held, dict) else None
                raise ConfigError("--out", f"{self.folder} holds the results of a different sweep (scenario "
                                  f"{shown!r}); give another --out or remove that folder")
        elif self.folder.exists() and not admitted:
            if not self.folder.is_dir():
                raise ConfigError("--out", f"{self.folder} is not a folder")
            if any(self.folder.iterdir()):
                raise ConfigError("--out", f"{self.folder} is not empty and not a sweep folder of auvtrack: "
                                  "give a new or empty folder")
        if os.path.lexists(self.chunks) and (self.chunks.is_symlink() or not self.chunks.is_dir()):
            raise OutputRefused(self.chunks, "is not a folder; remove it, and the same command makes the sweep")
        self._checked: dict[Path, list[int]] = {}
        self.done()  # every chunk already there is this sweep's, before anything is written
        self.chunks.mkdir(parents=True, exist_ok=True)
        if not marker.is_file():
            atomic_write(marker, lambda p: p.write_text(json.dumps(identity, indent=2) + "\n", encoding="utf-8"))

    def files(self) -> list[Path]:
        """The chunk files (``part-*.parquet``), in order."""
        if not self.chunks.is_dir():
            return []
        return sorted(self.chunks.glob("part-*.parquet"))

    def _check(self, path: Path) -> list[int]:
        """The run ids of one chunk file, after checking that it is this sweep's."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        _regular(path, "chunk file")
        try:
            schema = pq.read_schema(path)
        except (OSError, pa.ArrowException) as exc:
            reason = " ".join(str(exc).split())[:160]
            raise OutputRefused(path, f"not a readable Parquet file (truncated or damaged: {reason}); "
                                f"{_REMAKE}") from None
        held = (schema.metadata or {}).get(FINGERPRINT_KEY)
        if held is None:
            raise OutputRefused(path, "has no sweep fingerprint: not a chunk of this sweep; give another --out")
        if held.decode("ascii", "replace") != self.identity["fingerprint"]:
            raise OutputRefused(path, "is a chunk of a different sweep (its fingerprint differs); give another "
                                "--out or remove that folder")
        missing = [c for c in (*REQUIRED_COLUMNS, *self.columns) if c not in schema.names]
        if missing:
            raise OutputRefused(path, f"lacks the column(s) {', '.join(missing)} of this sweep; {_REMAKE}")
        kind = schema.field("run").type
        if not pa.types.is_integer(kind):
            raise OutputRefused(path, f"its run column holds {kind}, not whole numbers; {_REMAKE}")
        try:
            runs = pq.read_table(path, columns=["run"]).column("run").to_pylist()
        except (OSError, pa.ArrowException) as exc:
            reason = " ".join(str(exc).split())[:160]
            raise OutputRefused(path, f"not a readable Parquet file (truncated or damaged: {reason}); "
                                f"{_REMAKE}") from None
        total = int(self.identity["runs_total"])
        bad = next((r for r in runs if r is None or not 0 <= r < total), -1)
        if bad != -1:
            raise OutputRefused(path, f"holds run {bad}, outside 0 .. {total - 1} of this sweep; {_REMAKE}")
        if len(set(runs)) != len(runs):
            raise OutputRefused(path, f"holds a run twice; {_REMAKE}")
        return runs

    def done(self) -> set[int]:
        """Indices of the runs already in the folder (each chunk checked: see the module's notes).

        Raises
        ------
        OutputRefused
            A chunk file that is not this sweep's, naming it and what is wrong.
        """
        out: dict[int, Path] = {}
        for f in self.files():
            interrupts.checkpoint()
            if f not in self._checked:
                self._checked[f] = self._check(f)
            twice = next((r for r in self._checked[f] if r in out), None)
            if twice is not None:
                raise OutputRefused(f, f"holds run {twice}, which {out[twice].name} holds too (a copied chunk?); "
                                    "remove one of them")
            out.update(dict.fromkeys(self._checked[f], f))
        return set(out)

    def write(self, rows: list[dict[str, Any]]) -> Path:
        """Write one finished chunk's rows, with the sweep's fingerprint in its metadata; return the file."""
        import pandas as pd
        import pyarrow as pa
        import pyarrow.parquet as pq

        first = min(r["run"] for r in rows)
        path = self.chunks / f"part-{first:09d}-{len(rows)}.parquet"
        table = pa.Table.from_pandas(pd.DataFrame(rows), preserve_index=False)
        meta = {**(table.schema.metadata or {}), FINGERPRINT_KEY: self.identity["fingerprint"].encode("ascii")}
        table = table.replace_schema_metadata(meta)
        atomic_write(path, lambda p: pq.write_table(table, p))
        self._checked[path] = [int(r["run"]) for r in rows]
        return path

    def read(self):
        """Every row in the folder as one DataFrame, ordered by run."""
        import pandas as pd

        frames = []
        for f in self.files():
            interrupts.checkpoint()
            frames.append(pd.read_parquet(f))
        if not frames:
            return pd.DataFrame({"run": pd.Series([], dtype="int64")})
        frame = pd.concat(frames, ignore_index=True)
        return frame.drop_duplicates("run", keep="last").sort_values("run", ignore_index=True)


def numeric(column) -> bool:
    """Whether a frame's column holds numbers (not text, not booleans): one that metrics and axes may use.

    pandas' string dtype is no NumPy dtype, so ``np.issubdtype`` cannot be asked of it (a varied string key,
    ``controller.water``, failed there).
    """
    from pandas.api.types import is_bool_dtype, is_numeric_dtype

    return bool(is_numeric_dtype(column.dtype) and not is_bool_dtype(column.dtype))
