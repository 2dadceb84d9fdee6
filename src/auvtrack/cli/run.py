"""``auvtrack run`` and the commands that redraw a saved run (``plot``, ``animate``, ``report``)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

from auvtrack.cli.messages import EXIT_FAILED
from auvtrack.errors import ConfigError
from auvtrack.simulation import interrupts

__all__ = ["run", "remake"]


def run(args) -> int:
    from auvtrack.cli.progress import progress_bar
    from auvtrack.results.folder import RunFolder
    from auvtrack.results.tables import FINE_FILE
    from auvtrack.scenario.fin_base import FinScenario
    from auvtrack.scenario.reader import Scenario, load
    from auvtrack.simulation.budget import check_work
    from auvtrack.simulation.simulate import simulate
    from auvtrack.views.panels import picture_times

    scenario: Scenario | FinScenario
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
        _note_builtin_thrusters(result)
        # The data first, so that nothing after it (pictures, Ctrl-C) can lose the integration; both files are
        # written beside their names and renamed in only when both are complete, so a Ctrl-C while they are
        # written (acted on within a block of rows) leaves neither half-written nor one without the other.
        with folder.file("trajectory.csv") as table, folder.file("summary.json") as summary:
            result.to_csv(table)
            result.to_json(summary)
            interrupts.checkpoint()
        if getattr(args, "mcap", False) and result.t.size:  # the bag, read back from the files just written
            from auvtrack.export.mcap_writer import FILE, export_mcap

            with folder.file(FILE) as tmp:
                export_mcap(folder.path, folder.path / FILE, target=tmp)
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


def _note_builtin_thrusters(result) -> None:
    """Record in a dynamic run's settings how many thrusters its built-in vehicle has (``builtin_thrusters``).

    A run without thrusters is an ideal vehicle; its summary then says whether it left a built-in's thrusters
    unused (``[vehicle] actuated`` given beside ``[vehicle.dynamics] model``).
    """
    dyn = result.settings.get("dynamics") if isinstance(result.settings, dict) else None
    if not isinstance(dyn, dict) or not isinstance(dyn.get("vehicle"), str):
        return
    from auvtrack.vehicles import get

    try:
        dyn["builtin_thrusters"] = len(get(dyn["vehicle"]).thrusters)
    except ConfigError:  # a model of the file's own
        return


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

    targets: list[tuple[str, Callable[[Path], object]]] = [(name, _figure_writer(make, result))
                                                           for name, make in figures_for(result).items()]
    targets.append(("report.html", lambda p: write_report(result, p)))
    if result.t.size == 0:  # not even the first row could be computed: nothing to draw
        targets = []
    if video and result.t.size > 1 and result.status != "interrupted":
        targets.append((f"animation.{video}", lambda p: _animate(result, p, f"animation.{video}")))
    writing: list[str] = []
    try:
        _write_targets(folder, targets, writing)
    except KeyboardInterrupt as exc:
        interrupts.consume()
        return f"interrupted ({exc.args[0] if exc.args else 'SIGINT'}) while writing {writing[-1] if writing else '?'}"
    return None


def _animate(result, path: Path, name: str) -> Path:
    """Write the video of ``result`` to ``path`` (a temporary file renamed to ``name`` when whole), with progress."""
    from auvtrack.cli.progress import progress_bar
    from auvtrack.views.animation import animation_for

    animation = animation_for(result, path.suffix.lstrip("."))
    with progress_bar(len(animation), f"rendering {name}", unit="frames") as update:
        return animation.write(path, progress=_checked(update))


def remake(args) -> int:
    from auvtrack.results.folder import RunFolder, holds_sweep
    from auvtrack.results.result import Result
    from auvtrack.views.plotting import figures_for
    from auvtrack.views.report import write_report

    folder_path = Path(args.folder)
    if holds_sweep(folder_path):  # a sweep's folder: its own pictures, from its checked chunks
        if args.command == "animate":
            raise ConfigError("", f"{folder_path}: a sweep's folder has no trajectory; make one run in full with "
                              "auvtrack run FILE.toml --sweep-run K")
        from auvtrack.sweeps.remake import remake as remake_sweep

        written = remake_sweep(folder_path, args.command)
        print(f"wrote {folder_path}/: {', '.join(written)}")
        return 0
    result = Result.load(folder_path)
    targets: list[tuple[str, Callable[[Path], object]]]
    if args.command == "plot":
        targets = [(name, _figure_writer(make, result)) for name, make in figures_for(result).items()]
    elif args.command == "report":
        targets = [("report.html", lambda p: write_report(result, p))]
    else:
        if result.t.size < 2:
            raise ConfigError("", f"{folder_path}/trajectory.csv: one row only, nothing to animate")
        targets = [(f"animation.{args.video}", lambda p: _animate(result, p, f"animation.{args.video}"))]
    with RunFolder(folder_path, create=False) as folder:
        _write_targets(folder, targets)
        if args.command == "plot":  # a picture this run has no data for: one an earlier auvtrack left goes
            from auvtrack.results.folder import OWN_FILES

            for name in OWN_FILES:
                if name.endswith(".png") and name not in folder.written:
                    folder.discard(name)
    print(f"wrote {folder_path}/: {', '.join(folder.written) or 'nothing (no picture has data)'}")
    return 0


class _Empty(Exception):
    """A figure without data: not written."""


def _figure_writer(make, result) -> Callable[[Path], object]:
    """``path -> None`` that draws one figure of ``result`` and saves it; :class:`_Empty` when it has no data."""
    from auvtrack.views.plotting import has_data

    def write(path: Path) -> None:
        fig = make(result)
        if not has_data(fig):
            raise _Empty
        fig.savefig(path)

    return write


def _write_targets(folder, targets, writing: list[str] | None = None) -> None:
    """Write each ``(name, writer)`` whole into ``folder``; a figure without data is left out, never written empty.

    ``writing`` (optional) gets the name of each file as it is begun, for a message on Ctrl-C.
    """
    for name, make in targets:
        if writing is not None:
            writing.append(name)
        interrupts.checkpoint()
        try:
            with folder.file(name) as tmp, interrupts.abandonable():  # a picture is dropped whole on a signal
                make(tmp)
        except _Empty:  # never written; one an earlier auvtrack left here goes (it would be stale or empty)
            folder.discard(name)
            continue
    interrupts.checkpoint()


def _print_summary(result, out: Path, written: list[str]) -> None:
    from auvtrack.autopilots.manoeuvre import limit_lines, manoeuvre_lines
    from auvtrack.guidance.outcomes import outcome_lines
    from auvtrack.navigation.outcomes import navigation_lines
    from auvtrack.results.usage import summary_lines
    from auvtrack.signals import format_metric

    s = result.summary()
    print(
        f"{result.scenario}: {result.status} ({result.message}); t = 0 .. {s['t_end']:g} s, "
        f"{result.nfev} evaluations in {result.wall_time * 1e3:.1f} ms"
    )
    for key, m in s["metrics"].items():
        print(f"  {format_metric(key, m)}")
    lines = summary_lines(s) + manoeuvre_lines(s.get("manoeuvre", {})) + outcome_lines(s) + limit_lines(s)
    for label, text in lines + navigation_lines(s):
        print(f"  {label}: {text}")
    print(f"wrote {out}/: {', '.join(written)}")
