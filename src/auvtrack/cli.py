"""The ``auvtrack`` command.

Exit status: 0 success; 2 bad input (one line ``error: ...`` on stderr, no
traceback); 3 the run failed part-way (what was computed is written, status
"failed"); 130 interrupted with Ctrl-C (what was computed is written).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path

from . import __version__
from .errors import ConfigError, NotRealizableError

EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
EXIT_INTERRUPTED = 130
DEFAULT_SCENARIO = "exercise3"


class _Parser(argparse.ArgumentParser):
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
    run.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, help=f"scenario (default {DEFAULT_SCENARIO})")
    run.add_argument("--out", metavar="DIR", help="output folder (default out/SCENARIO)")
    run.add_argument("--t-final", type=_positive, metavar="S", help="end time, s")
    run.add_argument("--rtol", type=_positive, metavar="R", help="relative tolerance")
    run.add_argument("--atol", type=_positive, metavar="A", help="absolute tolerance")
    run.add_argument("--sample", type=_positive, metavar="DT", help="output interval, s (default 0.1)")
    run.add_argument("--method", metavar="NAME", help="solve_ivp method (RK45, DOP853, Radau, ...)")
    run.add_argument("--sweep-run", type=int, metavar="K", help="make run K of the file's [sweep] in full")
    _video_options(run)

    for name, text in (("plot", "re-make the PNG figures of a saved run"),
                       ("animate", "re-make the animation of a saved run"),
                       ("report", "re-make report.html of a saved run")):
        cmd = sub.add_parser(name, help=text)
        cmd.add_argument("folder", metavar="DIR", help="folder of a run (trajectory.csv, summary.json)")
        if name == "animate":
            cmd.add_argument("--video", choices=("mp4", "gif"), default="mp4", help="format (default mp4)")

    show = sub.add_parser("show", help="print a built-in scenario's TOML (a starting point to copy)")
    show.add_argument("scenario")

    from .sweeps.command import add_parser as add_sweep

    add_sweep(sub)

    check = sub.add_parser("check", help="validate a scenario and print its actuation analysis, without simulating")
    check.add_argument("scenario", help="built-in name or FILE.toml")
    return parser


def _video_options(cmd) -> None:
    group = cmd.add_mutually_exclusive_group()
    group.add_argument("--video", choices=("mp4", "gif"), default="mp4",
                       help="animation format: mp4 (H.264, default) or gif")
    group.add_argument("--no-video", action="store_true", help="skip the animation")


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``auvtrack`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "list":
            return _list()
        if args.command == "show":
            from .bundled import builtin_text

            sys.stdout.write(builtin_text(args.scenario))
            return 0
        if args.command == "run":
            return _run(args)
        if args.command in ("plot", "animate", "report"):
            return _remake(args)
        if args.command == "check":
            return _check(args)
        if args.command == "sweep":
            from .sweeps.command import main as sweep_main

            return sweep_main(args)
        parser.print_help()
        return EXIT_BAD_INPUT
    except ConfigError as exc:
        print(error_line(getattr(args, "scenario", None), exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:  # e.g. --out in a folder one cannot write to
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


def error_line(source: str | None, exc: ConfigError) -> str:
    """``error: FILE: key: what is wrong`` on one line (FILE when the scenario is a file)."""
    text = " ".join(str(exc).split())
    if source and (source.endswith(".toml") or Path(source).exists()):
        return f"error: {source}: {text}"
    return f"error: {text}"


def _check(args) -> int:
    import tomllib

    from .scenario import builtin_names, builtin_text, load, vehicle_analysis

    try:
        scenario = load(args.scenario)
    except NotRealizableError as exc:
        text = builtin_text(args.scenario) if args.scenario in builtin_names() else Path(args.scenario).read_text()
        actuation, thrust = vehicle_analysis(tomllib.loads(text))
        _print_analysis(actuation, thrust)
        print(error_line(args.scenario, exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"{args.scenario}: valid scenario: {scenario.description or scenario.name}")
    _print_analysis(scenario.actuation, scenario.thrusters)
    sim = scenario.simulation
    print(f"simulation: t = 0 .. {sim.t_final:g} s, {sim.method} rtol {sim.rtol:g} atol {sim.atol:g}, "
          f"samples every {sim.sample:g} s")
    if "sweep" in scenario.document:
        from .sweeps import parse_sweep

        print(parse_sweep(scenario.document, scenario.name).describe())
    if scenario.dynamics is not None:
        from .thrust_check import thrust_report

        print("\n".join(thrust_report(scenario)))
    return 0


def _print_analysis(actuation, thrust) -> None:
    if thrust is not None:
        print(thrust.describe())
    print(actuation.describe())
    print(f"verdict: {actuation.verdict()}")


def _list() -> int:
    from .bundled import builtin_description, builtin_names

    names = builtin_names()
    width = max(map(len, names))
    for name in names:
        print(f"{name:<{width}}  {builtin_description(name)}")
    return 0


def _run(args) -> int:
    from .outputs import staged_folder
    from .plotting import save_all
    from .progress import progress_bar
    from .report import write_report
    from .scenario import load
    from .simulate import simulate

    if args.sweep_run is not None:
        from .sweeps import load_sweep

        scenario, default_out = load_sweep(args.scenario).scenario(args.sweep_run), f"-run{args.sweep_run}"
    else:
        scenario, default_out = load(args.scenario), ""
    scenario = scenario.with_simulation(
        t_final=args.t_final, rtol=args.rtol, atol=args.atol, sample=args.sample, method=args.method
    )
    out = Path(args.out) if args.out else Path("out") / (scenario.name + default_out)
    with progress_bar(scenario.simulation.t_final, "simulating", unit="s") as update:
        result = simulate(scenario, progress=update)
    with staged_folder(out) as stage:
        result.to_csv(stage / "trajectory.csv")
        result.to_json(stage / "summary.json")
        written = ["trajectory.csv", "summary.json"] + [p.name for p in save_all(result, stage)]
        written.append(write_report(result, stage / "report.html").name)
        video_interrupted = False
        if not args.no_video and result.t.size > 1 and result.status != "interrupted":
            video = stage / f"animation.{args.video}"
            try:
                written.append(_animate(result, video).name)
            except KeyboardInterrupt:  # keep the complete files, drop the partial video
                video.unlink(missing_ok=True)
                video_interrupted = True
    _print_summary(result, out, written)
    if video_interrupted:
        print("the animation was interrupted; the other files are complete", file=sys.stderr)
    if result.status == "interrupted" or video_interrupted:
        return EXIT_INTERRUPTED
    return 0 if result.ok else EXIT_FAILED


def _animate(result, path: Path) -> Path:
    from .animation import animation_for
    from .progress import progress_bar

    animation = animation_for(result, path.suffix.lstrip("."))
    with progress_bar(len(animation), f"rendering {path.name}", unit="frames") as update:
        return animation.write(path, progress=update)


def _remake(args) -> int:
    from .outputs import replaced_file
    from .plotting import FIGURES
    from .report import write_report
    from .result import COLUMNS, Result

    folder = Path(args.folder)
    missing = [n for n in ("trajectory.csv", "summary.json") if not (folder / n).is_file()]
    if missing:
        raise ConfigError("", f"{folder}: not a saved run ({', '.join(missing)} missing)")
    try:
        result = Result.load(folder)
    except (ValueError, KeyError, OSError) as exc:
        raise ConfigError("", f"{folder}: cannot read the saved run: {exc}") from None
    absent = [c for c in COLUMNS if c not in result.data]
    if absent or result.t.size == 0:
        what = f"columns {', '.join(absent[:4])} missing" if absent else "no rows"
        raise ConfigError("", f"{folder}/trajectory.csv: not a saved run of auvtrack ({what})")
    targets: list[tuple[str, Callable[[Path], object]]]
    if args.command == "plot":
        targets = [(name, _figure_writer(make, result)) for name, make in FIGURES.items()]
    elif args.command == "report":
        targets = [("report.html", lambda p: write_report(result, p))]
    else:
        targets = [(f"animation.{args.video}", lambda p: _animate(result, p))]
    for name, make in targets:
        with replaced_file(folder / name) as tmp:
            make(tmp)
    print(f"wrote {folder}/: {', '.join(name for name, _ in targets)}")
    return 0


def _figure_writer(make, result) -> Callable[[Path], object]:
    """``path -> None`` that draws one figure of ``result`` and saves it."""
    return lambda path: make(result).savefig(path)


def _print_summary(result, out: Path, written: list[str]) -> None:
    from .signals import format_metric

    s = result.summary()
    print(
        f"{result.scenario}: {result.status} ({result.message}); t = 0 .. {s['t_end']:g} s, "
        f"{result.nfev} evaluations in {result.wall_time * 1e3:.1f} ms"
    )
    for key, m in s["metrics"].items():
        print(f"  {format_metric(key, m)}")
    print(f"wrote {out}/: {', '.join(written)}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
