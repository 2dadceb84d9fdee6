"""The output folder of a run: auvtrack writes its own files there and touches nothing else.

Rules (see ``auvtrack run --help``):

* ``--out DIR`` may name a new folder, an empty one, or a folder auvtrack made
  (recognised by its marker file :data:`MARKER`, which lists the files it wrote).
  Anything else is refused, unless ``force`` is given; the current folder, its
  parents and ``/`` are always refused.
* Only the files of :data:`OWN_FILES` are written, each one first to a
  temporary file beside it and then renamed over the old one (atomic), so that a
  failure or Ctrl-C leaves every file either old or new, never half written, and
  leaves no temporary file behind.
* Files of an earlier run of auvtrack (listed in its marker) that the new run did
  not write are removed, so that the folder never mixes two runs; nothing else is.
* One process at a time: the folder is locked (``flock`` on the folder itself, so
  no lock file is left behind and a killed process releases it); a second process
  is refused with a clear message.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from auvtrack.errors import ConfigError

__all__ = ["RunFolder", "OutputRefused", "OWN_FILES", "MARKER", "replaced_file"]

#: The files a run may write; nothing else is ever written, replaced or removed.
OWN_FILES = ("trajectory.csv", "summary.json", "transient.csv", "trajectory.png", "errors.png", "velocities.png",
             "thrusters.png", "velocity_tracking.png", "actuators.png", "depth_heading.png", "path_following.png",
             "manoeuvre.png", "ocean.png", "navigation.png", "report.html",
             "animation.mp4", "run.mcap",
             "animation.gif")
#: The marker of a folder auvtrack made: JSON ``{"written_by": "auvtrack", "files": [...]}``.
MARKER = ".auvtrack-run.json"


class OutputRefused(ConfigError):
    """The output folder cannot be used; the message names the user's path."""

    def __init__(self, path: str | Path, message: str):
        super().__init__("", f"{path}: {message}")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def replaced_file(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; on success it replaces ``target`` at once.

    On any exception (Ctrl-C included) the temporary file is removed and
    ``target`` is left as it was.
    """
    target = Path(target)
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.tmp-", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        yield tmp
        os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def _marker_files(folder: Path, own: tuple[str, ...] = OWN_FILES, kind: str = "run") -> list[str] | None:
    """Files listed by the marker of ``folder`` (those of ``own``), or None when it has no valid marker of ``kind``."""
    path = folder / MARKER
    try:
        if not path.is_file() or path.stat().st_size > 100_000:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != "auvtrack" or not isinstance(data.get("files"), list):
        return None
    if data.get("kind", "run") != kind:
        return None
    return [f for f in data["files"] if f in own]


def _forbidden(resolved: Path) -> str | None:
    cwd = Path.cwd().resolve()
    if resolved == Path(resolved.anchor):
        return "refusing to write into the root folder; give a new folder, e.g. --out out/run1"
    if resolved == cwd:
        return "refusing to write into the current folder; give a new folder, e.g. --out out/run1"
    if resolved in cwd.parents:
        return "refusing to write into a parent of the current folder; give a new folder, e.g. --out out/run1"
    return None


class RunFolder:
    """The output folder of one command, used as a context manager.

    Parameters
    ----------
    path : path
        The folder as the user gave it (messages name it as given).
    force : bool
        Also accept an existing folder that auvtrack did not make (only its own
        files are replaced there).
    create : bool
        Create the folder (with its parents) if it does not exist; when False it
        must exist and hold a saved run (``plot``, ``animate``, ``report``).
    own : tuple of str
        The files this command may write (default :data:`OWN_FILES`, a run's).
    folders : tuple of str
        Sub-folders it may write into (their content is the command's own).
    kind : str
        What the folder holds, written in the marker (``"run"``, ``"sweep"``): a
        folder of another kind is not one this command made.

    Raises
    ------
    OutputRefused
        On entering, when the folder may not be used (exit status 2 at the command line).
    """

    def __init__(self, path: str | Path, *, force: bool = False, create: bool = True,
                 own: tuple[str, ...] = OWN_FILES, folders: tuple[str, ...] = (), kind: str = "run"):
        self.given = Path(path)
        self.kind = kind
        self.own = tuple(own)
        self.folders = tuple(folders)
        self.path = Path(os.path.abspath(path))
        self.force = force
        self.create = create
        self.written: list[str] = []
        self._discarded: list[str] = []
        self._created: list[Path] = []
        self._previous: list[str] | None = None
        self._lock: int | None = None

    # ------------------------------------------------------------ entering
    def __enter__(self) -> RunFolder:
        why = _forbidden(self.path.resolve())
        if why:
            raise OutputRefused(self.given, why)
        if os.path.lexists(self.path) and not self.path.is_dir():
            raise OutputRefused(self.given, "exists and is not a folder; give a new folder")
        if not self.path.exists():
            if not self.create:
                raise OutputRefused(self.given, "no such folder")
            self._make_folders()
        try:
            self._lock_folder()
            self._admit()
        except BaseException:
            self._release()
            raise
        return self

    def _make_folders(self) -> None:
        missing = []
        p = self.path
        while not p.exists():
            missing.append(p)
            p = p.parent
        for folder in reversed(missing):
            try:
                folder.mkdir()
            except FileExistsError:  # made meanwhile by another process: the lock decides
                continue
            except OSError as exc:
                self._remove_created()
                raise OutputRefused(self.given, f"cannot create folder {folder}: {exc.strerror or exc}") from None
            self._created.append(folder)

    def _lock_folder(self) -> None:
        try:
            fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY)
        except OSError as exc:
            raise OutputRefused(self.given, f"cannot open the folder: {exc.strerror or exc}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise OutputRefused(self.given, "another auvtrack command is writing into this folder right now; "
                                "wait for it to end or choose another folder") from None
        self._lock = fd

    def _admit(self) -> None:
        for name in self.own:
            p = self.path / name
            if os.path.lexists(p) and not (p.is_file() or p.is_symlink()):
                raise OutputRefused(self.given, f"{name} exists there and is not a regular file")
        for name in self.folders:
            p = self.path / name
            if os.path.lexists(p) and (p.is_symlink() or not p.is_dir()):
                raise OutputRefused(self.given, f"{name} exists there and is not a folder")
        if self.kind == "run" and holds_sweep(self.path):  # a folder holds one kind of thing, even with --force
            raise OutputRefused(self.given, "holds a sweep of auvtrack (sweep.json): a run never writes into a "
                                "sweep's folder, even with --force; give another --out")
        self._previous = _marker_files(self.path, self.own, self.kind)
        if self._previous is not None or self.force:
            return
        if not self.create:  # plot, animate, report: a saved run of auvtrack, marked or not
            return
        entries = sorted(os.listdir(self.path))
        if entries:
            shown = ", ".join(repr(e) for e in entries[:3]) + (", ..." if len(entries) > 3 else "")
            made = "auvtrack" if self.kind == "run" else f"auvtrack {self.kind}"
            raise OutputRefused(self.given, f"folder exists and was not made by {made} (it holds {shown}); "
                                "choose a new folder, or pass --force to let auvtrack replace only its own files "
                                "there")

    # ------------------------------------------------------------- writing
    @contextlib.contextmanager
    def file(self, name: str) -> Iterator[Path]:
        """Yield a temporary path for the file ``name`` of :attr:`own`; it replaces the old one on success."""
        if name not in self.own:
            raise ValueError(f"not a file auvtrack writes: {name!r}")
        with replaced_file(self.path / name) as tmp:
            yield tmp
        self.record(name)

    def discard(self, name: str) -> None:
        """Remove the file ``name`` if an earlier command of auvtrack wrote it here (its marker lists it).

        For a picture that has no data now (an empty picture is never left behind); a file the marker does not
        list is not auvtrack's and is left alone.
        """
        if name in (self._previous or []) and name not in self.written:
            (self.path / name).unlink(missing_ok=True)
            self._discarded.append(name)

    def record(self, name: str) -> None:
        """Note that the file ``name`` of :attr:`own` was written (by a writer of its own), for the marker."""
        if name not in self.own:
            raise ValueError(f"not a file auvtrack writes: {name!r}")
        if name not in self.written:
            self.written.append(name)

    # ------------------------------------------------------------- leaving
    def __exit__(self, *exc) -> None:
        try:
            if self.written or self._discarded:
                self._finish()
            else:
                self._remove_created()
        finally:
            self._release()

    def _finish(self) -> None:
        previous = self._previous or []
        if self.create:  # a new run: files of the earlier run that this one did not rewrite go
            for name in previous:
                if name not in self.written:
                    (self.path / name).unlink(missing_ok=True)
            files = list(self.written)
        else:  # pictures re-made in a saved run: the others stay
            files = [n for n in self.own if n not in self._discarded
                     and (n in previous or n in self.written or (self.path / n).exists())]
        with replaced_file(self.path / MARKER) as tmp:
            marker = {"written_by": "auvtrack", "files": files} | ({} if self.kind == "run" else {"kind": self.kind})
            tmp.write_text(json.dumps(marker, indent=1) + "\n",
                           encoding="utf-8")

    def _remove_created(self) -> None:
        for folder in reversed(self._created):
            try:
                folder.rmdir()  # only if still empty
            except OSError:
                break
        self._created = []

    def _release(self) -> None:
        if self._lock is not None:
            os.close(self._lock)  # closing the descriptor releases the flock
            self._lock = None


def holds_sweep(folder: str | Path) -> bool:
    """True when ``folder`` holds a sweep of auvtrack (its ``sweep.json``, or a marker of kind ``sweep``)."""
    folder = Path(folder)
    if os.path.lexists(folder / "sweep.json"):
        return True
    try:
        marker = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(marker, dict) and marker.get("kind") == "sweep"
