"""``auvtrack check``, ``list`` and ``show``: what a scenario is, before anything runs."""

from __future__ import annotations

import sys
from pathlib import Path

from auvtrack.cli.messages import EXIT_BAD_INPUT, error_line
from auvtrack.errors import ConfigError, NotRealizableError

__all__ = ["check", "list_scenarios", "show"]


def check(args) -> int:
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
        from auvtrack.vehicles import fin_kit

        fin_lines, fin_warnings = fin_kit(scenario.dynamics.model).fin_report(scenario)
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
    _print_analysis(scenario.actuation, scenario.thrusters, fins, _ideal_dynamics(scenario))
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
    navigation = getattr(scenario, "navigation", None)
    if navigation is not None and navigation.estimated:  # solve_navigated: RK4 per IMU interval, nothing adaptive
        how = (f"classical RK4 on each IMU interval ({navigation.sensors.imu.rate:g} Hz: the filter's samples; "
               "simulation.method, rtol and atol are not used)")
    elif not scenario.sample_rate:
        how = f"{sim.method} rtol {sim.rtol:g} atol {sim.atol:g}"
    elif hasattr(scenario, "substeps"):  # an autopilot under a zero-order hold: RK4 steps (simulation/held.py)
        m = scenario.substeps()
        how = f"{m} RK4 step{'s' * (m > 1)} per controller sample ({scenario.sample_rate:g} Hz)"
    else:  # the dynamic cascade under a hold: an adaptive solver per interval (simulation.sampled.solve_sampled)
        how = (f"{sim.method} rtol {sim.rtol:g} atol {sim.atol:g} on each controller interval, the command held "
               f"({scenario.sample_rate:g} Hz)")
    attitude = ", attitude as a unit quaternion (no gimbal lock)" if sim.attitude == "quaternion" else ""
    print(f"simulation: t = 0 .. {sim.t_final:g} s, {how}, samples every {sim.sample:g} s{attitude}")
    if navigation is not None:
        print(navigation.describe_line())


def _ideal_dynamics(scenario) -> str:
    """What a dynamic scenario without thrusters or fins is: an ideal vehicle (empty for any other)."""
    dyn = scenario.dynamics
    if dyn is None or dyn.fins or dyn.thrusters:
        return ""
    from auvtrack.vehicles import get

    names = scenario.actuation.actuated_names
    try:
        own = len(get(dyn.vehicle).thrusters)
    except ConfigError:  # a model given in the file, not a built-in: no thrusters of its own
        own = 0
    unused = (f"; the {dyn.vehicle}'s {own} built-in thrusters are NOT used (remove [vehicle] actuated to use "
              "them, or list [[vehicle.thruster]])") if own else ""
    return (f"dynamics: the {dyn.vehicle}'s mass, damping and restoring forces, as an ideal vehicle: the velocity "
            f"loop makes tau on {names} directly ([vehicle] actuated), with no thrusters and no thrust limits{unused}")


def _print_analysis(actuation, thrust, fins: str = "", ideal: str = "") -> None:
    if thrust is not None:
        print(thrust.describe())
    elif fins:
        print(f"thrust configuration matrix B: none ({fins})")
    elif ideal:
        print(f"thrust configuration matrix B: none (an ideal vehicle)\n{ideal}")
    else:
        print("thrust configuration matrix B: none (the vehicle names its actuated velocities; no thrusters given)")
    print(actuation.describe())
    print(f"verdict: {actuation.verdict()}")


def list_scenarios() -> int:
    from auvtrack.scenario.bundled import builtin_description, builtin_names

    names = builtin_names()
    width = max(map(len, names))
    for name in names:
        print(f"{name:<{width}}  {builtin_description(name)}")
    return 0


def show(name: str) -> int:
    from auvtrack.scenario.bundled import builtin_names, builtin_text

    if name not in builtin_names() and (name.endswith(".toml") or Path(name).exists()):
        raise ConfigError("", f"'show' prints a built-in scenario, not a file; to see a file, use: cat {name} "
                          f"(built-ins: {', '.join(builtin_names())})")
    sys.stdout.write(builtin_text(name))
    return 0
