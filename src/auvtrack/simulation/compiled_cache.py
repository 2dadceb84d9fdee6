"""Keep Numba's disk cache of the compiled statements and kernels honest across edits and upgrades.

Numba checks a cached function against the content of its own source file only (a SHA-256 of the
file, in Numba 0.68), but the kernels hold the code of other files: the integrator inlines the
right-hand sides, which inline the library's statements (:mod:`auvtrack.simulation.compiled`).
Edit one statement, or install a release whose statements changed beside an unchanged kernel
file, and Numba would load the old code without a word. (Touching the files, as this module once
did, no longer invalidates anything since Numba hashes the content.)

:func:`freshen` keeps one digest of every file in :data:`SOURCES` beside each cache folder they use;
when the digest differs, it removes the cache files of all of them there, so everything compiled
from them is compiled again (about a minute for all four sweep kernels). It runs once per process, before
the first statement is made.
"""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["SOURCES", "freshen", "digest", "cache_folders", "mark_new", "compiling"]

#: Every module whose functions Numba compiles with cache=True, relative to the package: if any of
#: them changes, the compiled code of all of them may hold a stale copy of it.
SOURCES = (
    "kinematics/products.py", "kinematics/rotations.py", "kinematics/velocities.py", "vehicles/forces.py",
    "vehicles/torpedo.py", "vehicles/hull.py", "vehicles/fins.py", "vehicles/propeller.py",
    "references/paths.py", "references/attitudes.py", "references/waypoints.py", "dynamics/plant.py",
    "dynamics/velocity_law.py", "simulation/compiled.py", "simulation/compiled_cache.py",
    "sweeps/_trig_numba.py", "sweeps/_kernel_numba.py", "sweeps/_dynamic_numba.py", "sweeps/_fin_numba.py",
    "sweeps/_run_numba.py", "sweeps/_steps_numba.py", "sweeps/_stops_numba.py",
    "sweeps/_exact_numba.py", "sweeps/_start_numba.py", "sweeps/_blas_numba.py",
    "sweeps/_integrator_numba.py", "sweeps/_kinds_numba.py",
    "ocean/_ppoly.py", "ocean/changes.py", "ocean/waves.py", "ocean/packed.py",
    "ocean/at_vehicle.py", "sweeps/_water_numba.py", "autopilots/depth_heading.py", "sweeps/_autopilot_numba.py",
    "simulation/sampling.py",
)
DIGEST_FILE = "auvtrack-compiled.sha256"
_done = False


def digest(package: Path) -> str:
    """SHA-256 over the contents of every file of :data:`SOURCES` (a missing one counts as empty)."""
    h = hashlib.sha256()
    for name in SOURCES:
        h.update(name.encode())
        try:
            h.update((package / name).read_bytes())
        except OSError:
            pass
    return h.hexdigest()


def cache_folders(source: Path, existing: bool = True) -> list[Path]:
    """Where Numba may keep the cache of functions defined in ``source``, in the order its locators try them.

    ``NUMBA_CACHE_DIR`` (with Numba's sub-folder for the source's folder), the ``__pycache__`` beside
    the source, and the user-wide cache; only those that exist, unless ``existing`` is False.
    """
    folder = source.resolve().parent
    sub = f"{folder.name}_{hashlib.sha1(str(folder).encode()).hexdigest()}"  # Numba's get_suitable_cache_subpath
    candidates = []
    if os.environ.get("NUMBA_CACHE_DIR"):
        candidates.append(Path(os.environ["NUMBA_CACHE_DIR"]) / sub)
    candidates.append(folder / "__pycache__")
    candidates.append(Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "numba" / sub)
    return [c for c in candidates if c.is_dir() or not existing]


PACKAGE = Path(__file__).resolve().parents[1]


def freshen(package: Path = PACKAGE, force: bool = False) -> int:
    """Remove the cache files of :data:`SOURCES` wherever their digest is not today's; returns how many.

    Once per process unless ``force``. A folder that cannot be written is left as it is. A folder that does
    not exist yet holds only what is compiled from today's sources, so it is marked with today's digest: the
    one Numba writes to first is made and marked now, so that a process started while this one runs (a
    test's subprocess, another worker) loads what this one compiled instead of clearing it; the others when
    the process ends, if Numba made them meanwhile (without the mark, the next process would clear them
    and compile again).
    """
    global _done
    if _done and not force:
        return 0
    _done = True
    today = digest(package)
    removed = 0
    folders: dict[Path, list[str]] = {}
    first = set()
    for name in SOURCES:
        candidates = cache_folders(package / name, existing=False)
        first.add(candidates[0])
        for folder in candidates:
            folders.setdefault(folder, []).append(Path(name).stem)
    new = [folder for folder in folders if not folder.is_dir()]
    later = [folder for folder in new if folder not in first or not _made_marked(folder, today)]
    if later:
        atexit.register(mark_new, later, today)
    for folder, stems in folders.items():
        if folder in new:
            continue
        mark = folder / DIGEST_FILE
        try:
            if mark.is_file() and mark.read_text().strip() == today:
                continue
            for stem in stems:
                for pattern in (f"{stem}.*.nbi", f"{stem}.*.nbc"):
                    for path in folder.glob(pattern):
                        path.unlink()
                        removed += 1
            mark.write_text(today + "\n")
        except OSError:
            continue
    return removed


def _made_marked(folder: Path, today: str) -> bool:
    """Make ``folder`` with the digest ``today`` in it; False where it cannot be made or written."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / DIGEST_FILE).write_text(today + "\n")
    except OSError:
        return False
    return True


def mark_new(folders: list[Path], today: str) -> None:
    """Write the digest ``today`` into each of ``folders`` that exists now and has none (made by this process)."""
    for folder in folders:
        mark = folder / DIGEST_FILE
        try:
            if folder.is_dir() and not mark.exists():
                mark.write_text(today + "\n")
        except OSError:
            continue


@contextlib.contextmanager
def compiling(name: str, package: Path = PACKAGE) -> Iterator[None]:
    """Hold a lock, across processes, while compiling ``name``: one process compiles, the others then load it.

    Two processes that need the same kernel at once (the workers of a Dask cluster, pytest's, two
    ``auvtrack sweep`` commands) would each compile it, about half a minute of CPU each, since Numba
    writes the cache only at the end. With the lock the second waits, then finds the cache written. The
    lock file is in the temporary folder, one per checkout and source digest; where ``fcntl`` is missing
    (Windows) there is no lock.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - Windows
        yield
        return
    key = hashlib.sha1(f"{package}:{digest(package)}:{name}".encode()).hexdigest()[:16]
    path = Path(tempfile.gettempdir()) / f"auvtrack-compile-{key}.lock"
    try:
        handle = path.open("a")
    except OSError:  # pragma: no cover - a temporary folder that cannot be written: compile unlocked
        yield
        return
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
