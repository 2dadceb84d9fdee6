"""The ``auvtrack`` command.

Exit status: 0 success; 1 internal error (a bug: one line naming a log file
with the traceback); 2 bad input (one line ``error: ...`` on stderr, no
traceback); 3 the run failed part-way (what was computed is written, status
"failed"); 130 interrupted with Ctrl-C, 143 with SIGTERM (what was computed is
written, status "interrupted").
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import traceback

from auvtrack import __version__
from auvtrack.cli import check as check_command
from auvtrack.cli import export as export_command
from auvtrack.cli import run as run_command
from auvtrack.cli.messages import EXIT_BAD_INPUT, EXIT_INTERNAL, error_line, one_line
from auvtrack.cli.options import path_option, positive
from auvtrack.errors import ConfigError
from auvtrack.simulation import interrupts

DEFAULT_SCENARIO = "exercise3"


class _Parser(argparse.ArgumentParser):
    #: The parser of each command (set on the top-level parser only).
    commands: dict[str, argparse.ArgumentParser] = {}

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # A negative number in exponent form (--rtol -1e-6) is a value, so that its own check says what is wrong
        # with it; argparse's own pattern knows only -1 and -0.5, and took -1e-6 for an option
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message: str):  # one line, exit status 2
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="auvtrack", description="Trajectory-tracking control of underwater vehicles: the lecture's "
                     "kinematic law, Fossen dynamics with thrusters, the REMUS 100 with fins and depth/heading "
                     "autopilots, and sweeps.")
    parser.add_argument("--version", action="version", version=f"auvtrack {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    sub.add_parser("list", help="list the built-in scenarios")

    run = sub.add_parser("run", help="simulate a scenario and write its results")
    run.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, metavar="SCENARIO",
                     help=f"a built-in name (see 'auvtrack list') or a scenario file FILE.toml "
                          f"(default {DEFAULT_SCENARIO})")
    run.add_argument("--out", type=path_option, metavar="DIR",
                     help="output folder (default out/SCENARIO): a new or empty folder, or one auvtrack made; "
                          "other folders are refused unless --force is given")
    run.add_argument("--force", action="store_true",
                     help="write into an existing folder that auvtrack did not make: only auvtrack's own files "
                     "(trajectory.csv, transient.csv, summary.json, *.png, report.html, animation.*, run.mcap) are "
                     "replaced there, nothing else is touched")
    run.add_argument("--t-final", type=positive, metavar="S", help="end time, s")
    run.add_argument("--rtol", type=positive, metavar="R", help="relative tolerance")
    run.add_argument("--atol", type=positive, metavar="A", help="absolute tolerance")
    run.add_argument("--sample", type=positive, metavar="DT", help="output interval, s (default 0.1)")
    run.add_argument("--method", metavar="NAME", help="solve_ivp method (RK45, DOP853, Radau, ...)")
    run.add_argument("--sweep-run", type=int, metavar="K", help="make run K of the file's [sweep] in full")
    run.add_argument("--max-wall-time", type=positive, metavar="S",
                     help="wall-clock budget of the integration and sampling, s (default 30; the run fails when "
                     "it is spent)")
    run.add_argument("--mcap", action="store_true",
                     help="also write run.mcap, a ROS 2 bag of the run (see 'auvtrack export --help')")
    _video_options(run)

    for name, text in (("plot", "re-make the PNG figures of a saved run"),
                       ("animate", "re-make the animation of a saved run"),
                       ("report", "re-make report.html of a saved run")):
        cmd = sub.add_parser(name, help=text)
        cmd.add_argument("folder", metavar="DIR", help="folder of a run (trajectory.csv, summary.json)")
        if name == "animate":
            cmd.add_argument("--video", choices=("mp4", "gif"), default="mp4", help="format (default mp4)")

    show = sub.add_parser("show", help="print a built-in scenario's TOML (a starting point to copy)")
    show.add_argument("scenario", metavar="NAME", help="a built-in name (see 'auvtrack list')")

    from auvtrack.sweeps.command import add_parser as add_sweep

    add_sweep(sub)

    export_command.add_parser(sub)

    check = sub.add_parser("check", help="validate a scenario and print its actuation analysis, without simulating")
    check.add_argument("scenario", help="built-in name or FILE.toml")
    parser.commands = dict(sub._name_parser_map)  # for messages about a command's own options
    return parser


def _video_options(cmd) -> None:
    group = cmd.add_mutually_exclusive_group()
    group.add_argument("--video", choices=("mp4", "gif"), default="mp4",
                       help="animation format: mp4 (H.264, default) or gif")
    group.add_argument("--no-video", action="store_true", help="skip the animation")


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``auvtrack`` command; returns the exit status.

    Ctrl-C and SIGTERM are acted on at safe points (:mod:`auvtrack.simulation.interrupts`);
    any exception that is not a user's error ends in one line naming a log file
    that holds the traceback (:func:`internal_error`).
    """
    backend = os.environ.get("MPLBACKEND")
    os.environ["MPLBACKEND"] = "agg"  # files only: never a window, whatever the environment says
    try:
        with interrupts.deferred_signals():
            try:
                code = _main(argv)
                interrupts.checkpoint()  # a signal that came when no loop was there to see it
                try:
                    sys.stdout.flush()  # here, not at exit: a reader that went away is a normal end
                except BrokenPipeError:
                    _silence_stdout()
                return code
            except KeyboardInterrupt:
                received = interrupts.received()
                signum = received if received is not None else int(getattr(sys.exc_info()[1], "signum", 2))
                print("interrupted", file=sys.stderr)
                return interrupts.exit_status(signum)
    finally:
        if backend is None:
            os.environ.pop("MPLBACKEND", None)
        else:
            os.environ["MPLBACKEND"] = backend


def _main(argv: list[str] | None) -> int:
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        _unrecognized(parser, args.command, extra)
    interrupts.checkpoint()
    try:
        if args.command == "list":
            return check_command.list_scenarios()
        if args.command == "show":
            return check_command.show(args.scenario)
        if args.command == "run":
            return run_command.run(args)
        if args.command in ("plot", "animate", "report"):
            return run_command.remake(args)
        if args.command == "check":
            return check_command.check(args)
        if args.command == "export":
            return export_command.export(args)
        if args.command == "sweep":
            from auvtrack.sweeps.command import main as sweep_main

            return sweep_main(args)
        parser.print_help()
        return EXIT_BAD_INPUT
    except ConfigError as exc:
        print(error_line(getattr(args, "scenario", None), exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader went away (`auvtrack list | head -2`): a normal end, said nowhere
        _silence_stdout()
        return 0
    except OSError as exc:  # e.g. a disk full while writing
        where = f"{exc.filename}: " if exc.filename else ""
        print(one_line(f"error: {where}{exc.strerror or exc}"), file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print("error: out of memory", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # the last resort: a bug, told in one line, the traceback in a file
        return internal_error(exc)


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that flushing it at exit finds no closed pipe to complain about."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # stdout is not a file (a test's StringIO): nothing to flush into a pipe
        pass


def internal_error(exc: BaseException) -> int:
    """Print ``error: internal error: ...`` with the path of a log of the full traceback; return 1.

    With the environment variable ``AUVTRACK_RAISE_INTERNAL_ERRORS`` set (the test
    suite sets it), the exception propagates instead, traceback and all.
    """
    if os.environ.get("AUVTRACK_RAISE_INTERNAL_ERRORS"):
        raise exc
    text = "".join(traceback.format_exception(exc))
    try:
        fd, log = tempfile.mkstemp(prefix="auvtrack-crash-", suffix=".log")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(f"auvtrack {__version__}, argv {sys.argv!r}\n{text}")
        where = f"the traceback is in {log}"
    except OSError:
        where = "no log could be written"
    print(one_line(f"error: internal error: {type(exc).__name__}: {exc}", f" ({where}; please report it)"),
          file=sys.stderr)
    return EXIT_INTERNAL




def _unrecognized(parser: argparse.ArgumentParser, command: str | None, extra: list[str]) -> None:
    """Exit 2 naming the first unknown argument, a close option of the command, and its help."""
    import difflib

    commands: dict[str, argparse.ArgumentParser] = getattr(parser, "commands", {})
    target = commands.get(command or "", parser)
    word = extra[0]
    options = [o for action in target._actions for o in action.option_strings]
    close = difflib.get_close_matches(word.split("=")[0], options, n=1, cutoff=0.6)
    hint = f" (did you mean {close[0]}?)" if close else ""
    target.exit(EXIT_BAD_INPUT, f"error: unrecognized argument {word}{hint}; see '{target.prog} --help'\n")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
