"""The ``auvtrack`` command.

Exit status: 0 success; 1 internal error (a bug: one line naming a log file
with the traceback); 2 bad input (one line ``error: ...`` on stderr, no
traceback); 3 the run failed part-way (what was computed is written, status
"failed"); 130 interrupted with Ctrl-C, 143 with SIGTERM (what was computed is
written, status "interrupted").
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import traceback
from collections.abc import Callable
from pathlib import Path

from auvtrack import __version__
from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.results.folder import OutputRefused
from auvtrack.simulation import interrupts

EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_INTERRUPTED = 130
DEFAULT_SCENARIO = "exercise3"
MAX_MESSAGE = 400  #: characters of an error line


class _Parser(argparse.ArgumentParser):
    #: The parser of each command (set on the top-level parser only).
    commands: dict[str, argparse.ArgumentParser] = {}

    def error(self, message: str):  # one line, exit status 2
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see '{self.prog} --help')\n")


def _positive(text: str) -> float:
    """An option value that must be a finite number > 0 (argparse names the option)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="auvtrack", description="Trajectory-tracking control of AUVs (kinematic model).")
    parser.add_argument("--version", action="version", version=f"auvtrack {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    sub.add_parser("list", help="list the built-in scenarios")

    run = sub.add_parser("run", help="simulate a scenario and write its results")
    run.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, metavar="SCENARIO",
                     help=f"a built-in name (see 'auvtrack list') or a scenario file FILE.toml "
                          f"(default {DEFAULT_SCENARIO})")
    run.add_argument("--out", metavar="DIR", help="output folder (default out/SCENARIO): a new or empty folder, or "
                     "one auvtrack made; other folders are refused unless --force is given")
    run.add_argument("--force", action="store_true",
                     help="write into an existing folder that auvtrack did not make: only auvtrack's own files "
                     "(trajectory.csv, transient.csv, summary.json, *.png, report.html, animation.*) are replaced "
                     "there, nothing else is touched")
    run.add_argument("--t-final", type=_positive, metavar="S", help="end time, s")
    run.add_argument("--rtol", type=_positive, metavar="R", help="relative tolerance")
    run.add_argument("--atol", type=_positive, metavar="A", help="absolute tolerance")
    run.add_argument("--sample", type=_positive, metavar="DT", help="output interval, s (default 0.1)")
    run.add_argument("--method", metavar="NAME", help="solve_ivp method (RK45, DOP853, Radau, ...)")
    run.add_argument("--sweep-run", type=int, metavar="K", help="make run K of the file's [sweep] in full")
    run.add_argument("--max-wall-time", type=_positive, metavar="S",
                     help="wall-clock budget of the integration and sampling, s (default 30; the run fails when "
                     "it is spent)")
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
            return _list()
        if args.command == "show":
            return _show(args.scenario)
        if args.command == "run":
            return _run(args)
        if args.command in ("plot", "animate", "report"):
            return _remake(args)
        if args.command == "check":
            return _check(args)
        if args.command == "sweep":
            from auvtrack.sweeps.command import main as sweep_main

            return sweep_main(args)
        parser.print_help()
        return EXIT_BAD_INPUT
    except ConfigError as exc:
        print(error_line(getattr(args, "scenario", None), exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # e.g. a disk full while writing
        where = f"{exc.filename}: " if exc.filename else ""
        print(_one_line(f"error: {where}{exc.strerror or exc}"), file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print("error: out of memory", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # the last resort: a bug, told in one line, the traceback in a file
        return internal_error(exc)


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
    print(_one_line(f"error: internal error: {type(exc).__name__}: {exc}", f" ({where}; please report it)"),
          file=sys.stderr)
    return EXIT_INTERNAL


def _one_line(text: str, tail: str = "") -> str:
    text = " ".join(text.split())
    if len(text) > MAX_MESSAGE:
        text = text[: MAX_MESSAGE - 3] + "..."
    return text + tail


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


def _show(name: str) -> int:
    from auvtrack.scenario.bundled import builtin_names, builtin_text

    if name not in builtin_names() and (name.endswith(".toml") or Path(name).exists()):
        raise ConfigError("", f"'show' prints a built-in scenario ({', '.join(builtin_names())}); "
                          f"to see a file, use: cat {name}")
    sys.stdout.write(builtin_text(name))
    return 0


def error_line(source: str | None, exc: ConfigError) -> str:
    """``error: FILE: key: what is wrong`` on one line (FILE when the scenario is a file)."""
    text = str(exc)
    if source and not isinstance(exc, OutputRefused) and (source.endswith(".toml") or Path(source).exists()):
        return _one_line(f"error: {source}: {text}")
    return _one_line(f"error: {text}")


def _check(args) -> int:
    from auvtrack.checks.follow import follow_warnings
    from auvtrack.scenario.reader import Scenario, load, parse_toml, source_text, vehicle_analysis
    from auvtrack.simulation.budget import check_work

    try:
        scenario = load(args.scenario)
    except NotRealizableError as exc:
        actuation, thrust = vehicle_analysis(parse_toml(source_text(args.scenario)[0]))
        _print_analysis(actuation, thrust)
        print(error_line(args.scenario, exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    check_work(scenario)  # what run would refuse, check refuses
    if not isinstance(scenario, Scenario):  # a setpoint controller: no E, no reference, no thrusters to analyse
        print(f"{args.scenario}: valid scenario: {scenario.description or scenario.name}")
        print("\n".join(scenario.describe_lines()))
        _print_simulation(scenario)
        return 0
    warnings = follow_warnings(scenario)
    fin_lines: list[str] = []
    if scenario.dynamics is not None and scenario.dynamics.fins:
        from auvtrack.vehicles.remus.fin_check import fin_report

        fin_lines, fin_warnings = fin_report(scenario)
        warnings += fin_warnings
    verdict = f"valid scenario, with {len(warnings)} warning{'s' * (len(warnings) > 1)}" if warnings else \
        "valid scenario"
    print(f"{args.scenario}: {verdict}: {scenario.description or scenario.name}")
    fins = ""
    if scenario.dynamics is not None and scenario.dynamics.fins:
        from auvtrack.vehicles import get

        axes = "J1(eta)^T v_c" if scenario.dynamics.model.current_axes == "full" else "the heading only"
        fins = (f"the {scenario.dynamics.vehicle} is steered by fins: {get(scenario.dynamics.vehicle).description}; "
                f"current turned into body axes by {axes}")
    _print_analysis(scenario.actuation, scenario.thrusters, fins)
    _print_simulation(scenario)
    if "sweep" in scenario.document:
        from auvtrack.sweeps import parse_sweep

        print(parse_sweep(scenario.document, scenario.name).describe())
    if scenario.dynamics is not None:
        from auvtrack.checks.thrust import thrust_report

        print("\n".join(thrust_report(scenario) + fin_lines))
    for line in warnings:
        print(f"warning: {line}")
    return 0


def _print_simulation(scenario) -> None:
    sim = scenario.simulation
    how = (f"{sim.method} rtol {sim.rtol:g} atol {sim.atol:g}" if not scenario.sample_rate
           else f"one RK4 step per controller sample ({scenario.sample_rate:g} Hz)")
    print(f"simulation: t = 0 .. {sim.t_final:g} s, {how}, samples every {sim.sample:g} s")


def _print_analysis(actuation, thrust, fins: str = "") -> None:
    if thrust is not None:
        print(thrust.describe())
    elif fins:
        print(f"thrust configuration matrix B: none ({fins})")
    else:
        print("thrust configuration matrix B: none (the vehicle names its actuated velocities; no thrusters given)")
    print(actuation.describe())
    print(f"verdict: {actuation.verdict()}")


def _list() -> int:
    from auvtrack.scenario.bundled import builtin_description, builtin_names

    names = builtin_names()
    width = max(map(len, names))
    for name in names:
        print(f"{name:<{width}}  {builtin_description(name)}")
    return 0


def _run(args) -> int:
    from auvtrack.cli.progress import progress_bar
    from auvtrack.results.folder import RunFolder
    from auvtrack.results.tables import FINE_FILE
    from auvtrack.scenario.reader import Scenario, load
    from auvtrack.scenario.setpoint import SetpointScenario
    from auvtrack.simulation.budget import check_work
    from auvtrack.simulation.simulate import simulate
    from auvtrack.views.panels import picture_times

    scenario: Scenario | SetpointScenario
    if args.sweep_run is not None:
        from auvtrack.sweeps import load_sweep

        scenario, default_out = load_sweep(args.scenario).scenario(args.sweep_run), f"-run{args.sweep_run}"
    else:
        scenario, default_out = load(args.scenario), ""
    scenario = scenario.with_simulation(
        t_final=args.t_final, rtol=args.rtol, atol=args.atol, sample=args.sample, method=args.method,
        max_wall_time=args.max_wall_time,
    )
    check_work(scenario)
    out = Path(args.out) if args.out else Path("out") / (scenario.name + default_out)
    interrupts.checkpoint()
    with RunFolder(out, force=args.force) as folder:
        with progress_bar(scenario.simulation.t_final, "simulating", unit="s") as update:
            result = simulate(scenario, progress=_checked(update))
        # The data first, so that nothing after it (pictures, Ctrl-C) can lose the integration.
        with folder.file("trajectory.csv") as tmp:
            result.to_csv(tmp)
        with folder.file("summary.json") as tmp:
            result.to_json(tmp)
        with folder.file(FINE_FILE) as tmp:  # what the pictures draw beyond the samples, for `plot` later
            result.save_fine(tmp, picture_times(result))
        late = _write_views(result, folder, None if args.no_video else args.video)
    _print_summary(result, out, folder.written)
    signum = interrupts.received()
    if late is not None:
        print(f"{late}; trajectory.csv and summary.json are complete", file=sys.stderr)
    if result.status == "interrupted" or late is not None:
        return interrupts.exit_status(signum or 2)
    return 0 if result.ok else EXIT_FAILED


def _checked(update):
    """A progress callback that is also a safe point for Ctrl-C and SIGTERM."""
    def progress(position: float) -> None:
        interrupts.checkpoint()
        update(position)

    return progress


def _write_views(result, folder, video: str | None) -> str | None:
    """Pictures, report and video of a run, each written whole or not at all.

    Returns None, or the reason the rest was given up (Ctrl-C or SIGTERM).
    """
    from auvtrack.views.plotting import figures_for
    from auvtrack.views.report import write_report

    def figure(make: Callable) -> Callable[[Path], object]:
        return lambda p: make(result).savefig(p)

    targets: list[tuple[str, Callable[[Path], object]]] = [(name, figure(make))
                                                           for name, make in figures_for(result).items()]
    targets.append(("report.html", lambda p: write_report(result, p)))
    if result.t.size == 0:  # not even the first row could be computed: nothing to draw
        targets = []
    if video and result.t.size > 1 and result.status != "interrupted":
        targets.append((f"animation.{video}", lambda p: _animate(result, p)))
    try:
        for name, make in targets:
            interrupts.checkpoint()
            with folder.file(name) as tmp:
                make(tmp)
        interrupts.checkpoint()
    except KeyboardInterrupt as exc:
        interrupts.consume()
        return f"interrupted ({exc.args[0] if exc.args else 'SIGINT'}) while writing {name}"
    return None


def _animate(result, path: Path) -> Path:
    from auvtrack.cli.progress import progress_bar
    from auvtrack.views.animation import animation_for

    animation = animation_for(result, path.suffix.lstrip("."))
    with progress_bar(len(animation), f"rendering {path.name}", unit="frames") as update:
        return animation.write(path, progress=_checked(update))


def _remake(args) -> int:
    from auvtrack.results.folder import RunFolder
    from auvtrack.results.result import Result
    from auvtrack.views.plotting import figures_for
    from auvtrack.views.report import write_report

    folder_path = Path(args.folder)
    result = Result.load(folder_path)
    targets: list[tuple[str, Callable[[Path], object]]]
    if args.command == "plot":
        targets = [(name, _figure_writer(make, result)) for name, make in figures_for(result).items()]
    elif args.command == "report":
        targets = [("report.html", lambda p: write_report(result, p))]
    else:
        if result.t.size < 2:
            raise ConfigError("", f"{folder_path}/trajectory.csv: one row only, nothing to animate")
        targets = [(f"animation.{args.video}", lambda p: _animate(result, p))]
    with RunFolder(folder_path, create=False) as folder:
        for name, make in targets:
            interrupts.checkpoint()
            with folder.file(name) as tmp:
                make(tmp)
        interrupts.checkpoint()
    print(f"wrote {folder_path}/: {', '.join(name for name, _ in targets)}")
    return 0


def _figure_writer(make, result) -> Callable[[Path], object]:
    """``path -> None`` that draws one figure of ``result`` and saves it."""
    return lambda path: make(result).savefig(path)


def _print_summary(result, out: Path, written: list[str]) -> None:
    from auvtrack.autopilots.manoeuvre import limit_lines, manoeuvre_lines
    from auvtrack.signals import format_metric

    s = result.summary()
    print(
        f"{result.scenario}: {result.status} ({result.message}); t = 0 .. {s['t_end']:g} s, "
        f"{result.nfev} evaluations in {result.wall_time * 1e3:.1f} ms"
    )
    for key, m in s["metrics"].items():
        print(f"  {format_metric(key, m)}")
    for label, text in manoeuvre_lines(s.get("manoeuvre", {})) + limit_lines(s):
        print(f"  {label}: {text}")
    print(f"wrote {out}/: {', '.join(written)}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
