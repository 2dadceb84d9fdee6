"""Scenarios: everything one run needs, read and validated from a TOML document.

The built-in scenarios are TOML files shipped in ``auvtrack/scenario/builtin/``;
:func:`load` takes a built-in name or a path to a file of the same schema.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any

import numpy as np

from auvtrack.checks.follow import vertical_tangent
from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation, parse_mask
from auvtrack.kinematics.law import KinematicController, _gains
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.kinematics.thrusters import PRESETS, ThrustAnalysis, Thruster, analyse
from auvtrack.ocean.currents import ConstantCurrent, ExpressionCurrent
from auvtrack.references.catalog import ATTITUDES as ATTITUDE_KINDS
from auvtrack.references.catalog import PATHS as PATH_KINDS
from auvtrack.references.catalog import REQUIRED, Kind
from auvtrack.references.expressions import CONSTANTS, FUNCTIONS, parse
from auvtrack.references.paths import LectureProgramSpiral, Reference
from auvtrack.rules import check_magnitude, is_number, number, vector
from auvtrack.scenario.autopilot import controller_type
from auvtrack.scenario.bundled import builtin_names, builtin_text, unknown_scenario
from auvtrack.scenario.dynamics import Dynamics, read_dynamics
from auvtrack.scenario.inputs import read_text
from auvtrack.scenario.schema import Table
from auvtrack.simulation.blocks import Current
from auvtrack.simulation.integrate import METHODS
from auvtrack.simulation.loop import ClosedLoop

if TYPE_CHECKING:
    from auvtrack.scenario.setpoint import SetpointScenario

__all__ = ["Scenario", "SimulationSettings", "load", "read_document", "builtin_names", "builtin_text", "from_document"]


@dataclass(frozen=True)
class SimulationSettings:
    """Integration settings.

    Attributes
    ----------
    t_final : float
        End time, s (start is 0).
    rtol, atol : float
        Solver tolerances.
    sample : float
        Output interval DT, s: rows at 0, DT, 2 DT, ... up to t_final.
    method : str
        A ``solve_ivp`` method name.
    max_steps : int
        Step limit (a guard against stiff problems taking for ever); ``t_final /
        max_step`` above it is refused before the run.
    max_wall_time : float
        Wall-clock budget of the integration and the sampling, s: the run ends
        as failed when it is spent (a fast-varying reference or a stiff loop needs far more steps
        than ``t_final / max_step``). The default keeps any run within about a
        minute (docs/scenarios.md).
    max_step : float or None
        Largest step, s. None (the default) means 1 / max(Lambda): the error
        dynamics de/dt = -Lambda e then stay inside the stability region of
        the explicit methods, so that the tracking error decays to the
        tolerance instead of being amplified by steps too long for it. ``inf``
        lets the solver choose freely, as MATLAB's ode45 does (lecture-program).

    The defaults are accurate (DOP853, 1e-9): the kinematic model is cheap. The
    lecture's own settings (RK45, 1e-3, 1e-6) are those of ``lecture-program``.
    """

    t_final: float = 200.0
    rtol: float = 1e-9
    atol: float = 1e-9
    sample: float = 0.1
    method: str = "DOP853"
    max_steps: int = 500_000
    max_step: float | None = None
    max_wall_time: float = 30.0

    def __post_init__(self):
        for name in ("t_final", "rtol", "atol", "sample", "max_wall_time"):
            object.__setattr__(self, name, number(getattr(self, name), f"simulation.{name}", positive=True))
        if self.sample > self.t_final:
            raise ConfigError("simulation.sample", f"must not exceed t_final = {self.t_final:g}, got {self.sample:g}")
        if not isinstance(self.method, str) or self.method not in METHODS:
            raise ConfigError("simulation.method", f"unknown method {self.method!r} (valid: {', '.join(METHODS)})")
        steps = self.max_steps
        if not isinstance(steps, int) or isinstance(steps, bool) or steps < 1:
            raise ConfigError("simulation.max_steps", f"expected a whole number >= 1, got {steps!r}")
        step = self.max_step
        if step is not None and not (is_number(step) and step > 0):  # NaN fails "> 0"
            raise ConfigError("simulation.max_step", f"must be a number > 0 (inf: no limit), got {step!r}")
        if step is not None:
            object.__setattr__(self, "max_step", float(step))


@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    Attributes
    ----------
    name : str
        Built-in name or file stem.
    description : str
    actuation : Actuation
        Masks ha, he and the control point E.
    gain : tuple of float
        Lambda per controlled output, 1/s.
    reference : Reference
    current : Current
        Inertial sea current (:class:`ConstantCurrent`, :class:`ExpressionCurrent`).
    initial_pose : tuple of 6 float
        CG pose at t = 0: (x, y, z) m, (phi, theta, psi) rad.
    simulation : SimulationSettings
    as_printed : bool
        Reproduce the lecture program's bugs (``lecture-program`` only).
    document : dict
        The TOML document it was read from (for the summary).

    Raises
    ------
    ConfigError
        However it is built (read from a file, constructed, or copied with
        :func:`dataclasses.replace`), it is validated the same way: types,
        gain count, realizability, initial pitch, the lecture program's
        preconditions, and the reference and current finite over the run.
    """

    name: str
    description: str
    actuation: Actuation
    gain: tuple[float, ...]
    reference: Reference
    current: Current
    initial_pose: tuple[float, ...]
    simulation: SimulationSettings = SimulationSettings()
    as_printed: bool = False
    document: dict = field(default_factory=dict, compare=False, repr=False)
    thrusters: ThrustAnalysis | None = field(default=None, compare=False, repr=False)
    dynamics: Dynamics | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        for name, kind, what in (("actuation", Actuation, "an Actuation"), ("reference", Reference, "a Reference "
                                 "(a path and an attitude)"), ("current", Current, "a current (ConstantCurrent, "
                                 "ExpressionCurrent)"), ("simulation", SimulationSettings, "SimulationSettings")):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise ConfigError(name, f"expected {what}, got {type(value).__name__}")
        self.actuation.check()
        object.__setattr__(self, "gain", _gains(self.gain, len(self.actuation.controlled)))
        pose = vector(self.initial_pose, 6, "initial_pose") if _sized(self.initial_pose, 6) else None
        if pose is None:
            raise ConfigError("initial_pose", f"expected 6 finite numbers (x, y, z m; phi, theta, psi rad), got "
                              f"{self.initial_pose!r}")
        if abs(pose[4]) >= math.radians(89.9):
            raise ConfigError("initial_pose[4]", f"theta must be within +-89.9 deg (J2 is singular at +-90 deg), "
                              f"got {math.degrees(pose[4]):.4g} deg")
        object.__setattr__(self, "initial_pose", pose)
        if not isinstance(self.as_printed, bool):
            raise ConfigError("controller.as_printed", f"expected true or false, got {self.as_printed!r}")
        if self.as_printed and not isinstance(self.reference, LectureProgramSpiral):
            raise ConfigError("controller.as_printed", "the lecture program's ref_traj is path = 'spiral' with "
                              "attitude = 'look-at' (a LectureProgramSpiral)")
        self.controller()  # the law's own preconditions
        self.check_signals()

    def controller(self) -> KinematicController:
        """The kinematic law of this scenario."""
        return KinematicController(
            self.actuation, self.gain, self.reference, self.current, as_printed=self.as_printed
        )

    def plant(self):
        """The vehicle model of this scenario in its current: kinematic (eq. 8-10), or Fossen's with dynamics."""
        if self.dynamics is not None:
            return self.dynamics.plant(self.current, self.initial_pose)
        return KinematicPlant(self.actuation, self.current)

    def closed_loop(self) -> ClosedLoop:
        """Plant, law and (with dynamics) the velocity and allocation stages: the ``f(t, x)`` the integrator sees."""
        law = self.controller()
        if self.dynamics is not None:
            return self.dynamics.loop(law, self.current, self.initial_pose)
        return ClosedLoop(law, self.plant())

    def check_signals(self, n: int = 11) -> None:
        """Refuse a reference or current that is undefined or infinite somewhere on [0, t_final].

        Evaluated at ``n`` evenly spaced times, values and the derivatives the
        law uses, so that a bad expression is caught before the integration.
        """
        times = np.linspace(0.0, self.simulation.t_final, n)
        vertical_tangent(self.reference, times)
        parts: list[Any] = [self.reference.path, self.reference.attitude, self.current]
        for part in parts:
            if hasattr(part, "check"):
                part.check(times.tolist())  # expressions: the message names the key
        for t in times.tolist():
            try:
                eta, deta = self.reference(t)
                current = self.current(t)
            except ConfigError:
                raise
            except (ArithmeticError, ValueError) as exc:
                raise ConfigError("reference", f"cannot be evaluated at t = {t:g} s: {exc}") from None
            for i, v in enumerate(eta + deta):
                if not math.isfinite(v):
                    what = ("value of " if i < 6 else "rate of ") + OUTPUT_NAMES[i % 6]
                    raise ConfigError("reference", f"{what} is not finite at t = {t:g} s")
            if not all(math.isfinite(c) for c in current):
                raise ConfigError("current.velocity", f"not finite at t = {t:g} s")

    @property
    def controlled(self) -> tuple[str, ...]:
        """Names of the controlled outputs of E."""
        return tuple(n for n, c in zip(OUTPUT_NAMES, self.actuation.he) if c)

    @property
    def sample_rate(self) -> float | None:
        """Rate of a sampled controller, Hz (``controller.rate`` of a dynamic scenario); None: continuous."""
        return self.dynamics.rate if self.dynamics is not None else None

    def default_max_step(self) -> float:
        """The largest step when ``simulation.max_step`` is unset: ``1 / max(gain, velocity_gain)``, s."""
        dynamics = self.dynamics
        return 1.0 / max(tuple(self.gain) + (tuple(dynamics.velocity_gain) if dynamics is not None else ()))

    def summary_settings(self, max_step: float) -> dict:
        """The settings ``summary.json`` records (``max_step``: the one the integrator was allowed, s)."""
        sim, act = self.simulation, self.actuation
        settings: dict[str, Any] = {
            "description": self.description,
            "actuated": [n for n, a in zip(VELOCITY_NAMES, act.ha) if a],
            "controlled": list(self.controlled),
            "control_point": list(act.control_point),
            "gain": list(self.gain),
            "current_inertial": self.current.describe(),
            "initial_pose": list(self.initial_pose),
            "document": self.document,
            "simulation": {
                "t_final": sim.t_final,
                "rtol": sim.rtol,
                "atol": sim.atol,
                "sample": sim.sample,
                "method": sim.method,
                "max_steps": sim.max_steps,
                "max_step": max_step,
                "max_wall_time": sim.max_wall_time,
            },
        }
        if self.dynamics is not None:
            from auvtrack.kinematics.thrusters import thrust_limits

            settings["dynamics"] = self.dynamics.describe()
            lower, upper = thrust_limits(self.dynamics.thrusters)
            settings["dynamics"]["thrust_limits"] = [[float(lo), float(hi)] for lo, hi in zip(lower, upper)]
        return settings

    def with_simulation(self, **overrides: Any) -> Scenario:
        """A copy with some simulation settings replaced (None values are ignored)."""
        changes = {k: v for k, v in overrides.items() if v is not None}
        return replace(self, simulation=replace(self.simulation, **changes))


def load(name_or_path: str) -> Scenario | SetpointScenario:
    """Load a built-in scenario by name, or a TOML file by path.

    Raises
    ------
    ConfigError
        Unknown name, unreadable or malformed file, invalid settings.
    """
    return from_document(*read_document(name_or_path))


def read_document(name_or_path: str) -> tuple[dict, str]:
    """The parsed TOML document of a built-in scenario or a file, and its name (not validated).

    Raises
    ------
    ConfigError
        Unknown name, unreadable or malformed file.
    """
    text, name = source_text(name_or_path)
    return parse_toml(text), name


def source_text(name_or_path: str) -> tuple[str, str]:
    """``(text, name)`` of a built-in scenario or of a scenario file (regular, at most 256 kB)."""
    if name_or_path in builtin_names():
        return builtin_text(name_or_path), name_or_path
    path = FsPath(name_or_path)
    if path.suffix != ".toml" and not path.exists():
        raise unknown_scenario(name_or_path)
    return read_text(path), path.stem


MAX_KEY_PARTS = 64  #: dotted parts of one key or table header (Python's TOML parser is quadratic in them)
_KEY_DOT = re.compile(r"""(?<=[A-Za-z_\-"'\]])\s*\.\s*(?=[A-Za-z_\-"'\[])""")


def parse_toml(text: str) -> dict:
    """The document of a TOML text; malformed or absurdly nested text is a ConfigError."""
    for lineno, row in enumerate(text.splitlines(), start=1):
        if len(_KEY_DOT.findall(row)) >= MAX_KEY_PARTS:  # a dot between key characters, not in a number
            raise ConfigError("", f"malformed TOML: line {lineno}: a key of more than {MAX_KEY_PARTS} dotted parts")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"malformed TOML: {exc}") from None
    except RecursionError:
        raise ConfigError("", "malformed TOML: nested too deeply") from None


#: Top-level tables; [sweep] is read by :mod:`auvtrack.sweeps` (a single run ignores it).
TOP_KEYS = ("description", "vehicle", "controller", "reference", "current", "initial", "simulation", "sweep")
#: Names of the paths and attitudes a file can give (registered in references.py: see catalog.py).
PATHS = tuple(PATH_KINDS)
ATTITUDES = tuple(ATTITUDE_KINDS)
#: Keys of [reference] that each path and attitude reads (for "not used with ..." messages).
PATH_KEYS = {name: tuple(k.name for k in kind.keys) for name, kind in PATH_KINDS.items()}
ATTITUDE_KEYS = {name: tuple(k.name for k in kind.keys) for name, kind in ATTITUDE_KINDS.items()}
#: Arguments of Scenario that a file writes under another key.
_FILE_KEYS = {"initial_pose[4]": "initial.attitude[1]", "initial_pose": "initial"}


def _sized(value, n: int) -> bool:
    return hasattr(value, "__len__") and not isinstance(value, (str, bytes)) and len(value) == n


def from_document(document: dict, name: str = "scenario") -> Scenario | SetpointScenario:
    """Validate a TOML document (as a dict) and build the :class:`Scenario`.

    With ``controller.type = "depth-heading"`` it is a
    :class:`~auvtrack.scenario.setpoint.SetpointScenario` instead.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    if controller_type(document) != "kinematic":  # a setpoint controller (autopilot_spec.CONTROLLER_TYPES)
        from auvtrack.scenario.setpoint import from_document as setpoint_document

        return setpoint_document(document, name)
    top = Table(document, "")
    top.used.update(TOP_KEYS)
    top.finish()
    description = top.string("description", "")

    veh = top.table("vehicle", required=True)
    actuation, thrust = _vehicle(veh)
    he = actuation.he
    try:
        actuation.check()
    except NotRealizableError as exc:
        if thrust is None or not thrust.coupled:
            raise
        raise NotRealizableError(exc.key, exc.message + " (the thrusters also act on coupled DOF combinations, "
                                 "which the kinematic law cannot use)") from None

    ctl = top.table("controller", required=True)
    ctl.raw("type", "kinematic")
    gain_raw = ctl.raw("gain")
    gains = gain_raw if isinstance(gain_raw, list) else [gain_raw]
    for i, g in enumerate(gains):
        if not isinstance(g, (int, float)) or isinstance(g, bool) or not math.isfinite(g) or g <= 0:
            where = f"controller.gain[{i}]" if isinstance(gain_raw, list) else "controller.gain"
            raise ConfigError(where, f"each gain must be a finite number > 0, got {g!r}")
        check_magnitude(f"controller.gain[{i}]" if isinstance(gain_raw, list) else "controller.gain", float(g))
    as_printed = ctl.boolean("as_printed", False)

    ref = top.table("reference", required=True)
    parameters = _parameters(ref)
    reference = _reference(ref, as_printed, parameters, any(he[3:]))

    cur = top.table("current")
    current = _current(cur, parameters)
    cur.finish()

    ini = top.table("initial")
    pose = ini.vector("position", 3, [0.0, 0.0, 0.0]) + ini.vector("attitude", 3, [0.0, 0.0, 0.0])
    dynamics = read_dynamics(veh, ctl, ini, _thrusters(veh))
    veh.finish()
    ctl.finish()
    ini.finish()

    simulation = read_simulation(top.table("simulation"), SimulationSettings())

    try:
        scenario = Scenario(
            name=name,
            description=description,
            actuation=actuation,
            gain=tuple(float(g) for g in gains),
            reference=reference,
            current=current,
            initial_pose=pose,
            simulation=simulation,
            as_printed=as_printed,
            document=document,
            thrusters=thrust,
            dynamics=dynamics,
        )
    except ConfigError as exc:
        if exc.key not in _FILE_KEYS:
            raise
        raise type(exc)(_FILE_KEYS[exc.key], exc.message) from None
    if dynamics is not None:
        scenario.closed_loop()  # checks K_v counts and that the thrusters can steer the actuated velocities
    return scenario


def read_simulation(sim: Table, d: SimulationSettings) -> SimulationSettings:
    """The ``[simulation]`` table, ``d`` giving the defaults (the settings check themselves)."""
    simulation = SimulationSettings(
        t_final=sim.raw("t_final", d.t_final),
        rtol=sim.raw("rtol", d.rtol),
        atol=sim.raw("atol", d.atol),
        sample=sim.raw("sample", d.sample),
        method=sim.string("method", d.method, choices=METHODS),
        max_steps=sim.raw("max_steps", d.max_steps),
        max_step=sim.raw("max_step", d.max_step),
        max_wall_time=sim.raw("max_wall_time", d.max_wall_time),
    )
    sim.finish()
    return simulation


def _actuated(veh: Table):
    """ha from ``actuated`` names, a ``thrusters`` preset, ``[[vehicle.thruster]]`` tables or a built-in vehicle."""
    given = [k for k in ("actuated", "thrusters", "thruster") if veh.has(k)]
    dyn = veh.raw("dynamics") if veh.has("dynamics") else None
    builtin = dyn.get("model") if isinstance(dyn, dict) else None
    if isinstance(builtin, str):
        from auvtrack.vehicles import get, names

        vehicle = get(builtin) if builtin in names() else None
        if vehicle is not None and vehicle.actuated:  # steered by fins: its actuation is its own
            return _own_actuation(veh, given, vehicle), None
    if not given and isinstance(builtin, str):
        analysis = analyse(get(builtin).thrusters)  # the built-in vehicle's own thrusters
        return analysis.ha, analysis
    if not given:
        veh.refuse_misspelt("actuated", "thrusters", "thruster")
    if len(given) != 1:
        what = "none of" if not given else "more than one of"
        raise ConfigError("vehicle", f"{what} actuated, thrusters, thruster: give exactly one")
    if given[0] == "actuated":
        return parse_mask(veh.raw("actuated"), VELOCITY_NAMES, "vehicle.actuated"), None
    if given[0] == "thrusters":
        preset = veh.string("thrusters", choices=PRESETS)
        return _preset(preset)
    analysis = analyse(_thrusters(veh))
    return analysis.ha, analysis


def _own_actuation(veh: Table, given: list[str], vehicle) -> tuple[bool, ...]:
    """ha of a built-in vehicle without thrusters; ``actuated`` may repeat it, thrusters are refused."""
    mask = parse_mask(list(vehicle.actuated), VELOCITY_NAMES, "vehicle.actuated")
    what = f"the {vehicle.name} is actuated by its propeller and fins ({', '.join(vehicle.actuated)})"
    for key in given:
        if key != "actuated":
            raise ConfigError(veh.key(key), f"{what}: it has no thrusters; leave {key} out")
    if given and parse_mask(veh.raw("actuated"), VELOCITY_NAMES, "vehicle.actuated") != mask:
        raise ConfigError(veh.key("actuated"), f"{what}; got {veh.raw('actuated')!r} (leave it out)")
    return mask


def _thrusters(veh: Table) -> tuple[Thruster, ...]:
    """The thrusters ``[vehicle]`` gives: a preset or ``[[vehicle.thruster]]`` tables; empty otherwise."""
    if veh.has("thrusters"):
        return PRESETS[veh.string("thrusters", choices=PRESETS)]
    if not veh.has("thruster"):
        return ()
    items = veh.raw("thruster")
    if not isinstance(items, list) or not items:
        raise ConfigError("vehicle.thruster", "expected one or more [[vehicle.thruster]] tables")
    thrusters = []
    for i, item in enumerate(items):
        tab = Table(item, f"vehicle.thruster[{i}]")
        position = tab.vector("position", 3)
        direction = tab.vector("direction", 3)
        if not any(direction):
            raise ConfigError(f"vehicle.thruster[{i}].direction", "must not be the zero vector")
        max_thrust = tab.number("max_thrust", None, positive=True) if tab.has("max_thrust") else None
        min_thrust = tab.number("min_thrust") if tab.has("min_thrust") else None
        lag = tab.number("time_constant", 0.0, minimum=0.0)
        tab.finish()
        try:
            thrusters.append(Thruster(position, direction, max_thrust, min_thrust, lag))
        except ConfigError as err:
            raise ConfigError(f"vehicle.thruster[{i}].{err.key}", err.message) from None
    return tuple(thrusters)


def _preset(preset: str):
    analysis = replace(analyse(PRESETS[preset]), preset=preset)
    return analysis.ha, analysis


def vehicle_analysis(document: dict) -> tuple[Actuation, ThrustAnalysis | None]:
    """Masks, control point and thrust analysis of a document's [vehicle], not checked for realizability."""
    return _vehicle(Table(document, "").table("vehicle", required=True))


def _vehicle(veh: Table) -> tuple[Actuation, ThrustAnalysis | None]:
    r_e = veh.vector("control_point", 3, [0.0, 0.0, 0.0])
    he = parse_mask(veh.raw("controlled"), OUTPUT_NAMES, "vehicle.controlled")
    ha, thrust = _actuated(veh)
    return Actuation(ha, he, r_e, validate=False), thrust


def _parameters(ref: Table) -> dict[str, float]:
    table = ref.table("parameters")
    out = {}
    for key in list(table.data):
        if not key.isidentifier() or key == "t" or key in FUNCTIONS or key in CONSTANTS:
            raise ConfigError(table.key(key), "a parameter name must be an identifier other than t, "
                              "the function names and pi, e")
        out[key] = table.number(key)
    return out


def _build(kind: Kind, table: Table, parameters: dict):
    """Read the keys a registered path or attitude takes, then build it (it checks its own values)."""
    args: dict[str, Any] = {}
    for key in kind.keys:
        default = kind.default(key)
        fallback = () if default is REQUIRED else (default,)
        value: Any
        if key.kind == "vector":
            value = table.vector(key.name, 3, *fallback)
        elif key.kind == "number":
            value = table.number(key.name, *fallback)
        elif key.kind == "expression":
            value = parse(table.raw(key.name, *fallback), table.key(key.name), parameters)
        else:
            value = table.raw(key.name, *fallback)
        args[key.arg] = value
    if kind.wants_keys:
        args["keys"] = tuple(table.key(k.name) for k in kind.keys)
    return kind.build(**args)


def _reference(ref: Table, as_printed: bool, parameters: dict, angles_controlled: bool) -> Reference:
    kind = ref.string("path", choices=PATHS)
    path = _build(PATH_KINDS[kind], ref, parameters)
    default = "tangent" if angles_controlled else "fixed"
    mode = ref.string("attitude", default, choices=ATTITUDES)
    attitude = _build(ATTITUDE_KINDS[mode], ref, parameters)
    others = {k: f"not used with path = {kind!r}" for keys in PATH_KEYS.values() for k in keys}
    others.update({k: f"not used with attitude = {mode!r}" for keys in ATTITUDE_KEYS.values() for k in keys})
    ref.finish(others)
    if as_printed:
        if kind != "spiral" or mode != "look-at":
            raise ConfigError(
                "controller.as_printed", "the lecture program's ref_traj is path = 'spiral' with attitude = 'look-at'"
            )
        return LectureProgramSpiral(path, attitude)
    return Reference(path, attitude)


def _current(cur: Table, parameters: dict):
    raw = cur.raw("velocity", [0.0, 0.0, 0.0])
    if not isinstance(raw, list) or len(raw) != 3:
        raise ConfigError("current.velocity", f"expected a list of 3 numbers or expressions in t, got {raw!r}")
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw):
        return ConstantCurrent(cur.vector("velocity", 3, [0.0, 0.0, 0.0]))
    exprs = [parse(v, f"current.velocity[{i}]", parameters) for i, v in enumerate(raw)]
    return ExpressionCurrent(exprs, raw)
