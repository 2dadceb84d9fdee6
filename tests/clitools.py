"""Run the ``auvtrack`` command in this process (fast) or as a real process (end-to-end tests)."""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from auvtrack.cli.main import main


@dataclass
class Completed:
    """What a run of the command gave: the fields of :class:`subprocess.CompletedProcess` the tests read."""

    returncode: int
    stdout: str
    stderr: str


def cli(*args: str, cwd: str | Path | None = None) -> Completed:
    """``auvtrack ARGS`` through :func:`auvtrack.cli.main.main` in this process, output captured."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(contextlib.chdir(cwd))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:  # argparse: --help, --version, usage errors
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    return Completed(code, out.getvalue(), err.getvalue())


def cli_process(*args: str, cwd: str | Path | None = None, timeout: float = 300) -> Completed:
    """``python -m auvtrack ARGS`` as a separate process: for the few end-to-end tests."""
    out = subprocess.run([sys.executable, "-m", "auvtrack", *map(str, args)], capture_output=True, text=True,
                         cwd=cwd, timeout=timeout)
    return Completed(out.returncode, out.stdout, out.stderr)
