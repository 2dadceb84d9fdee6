"""The tables of a scenario document that every kind of scenario shares: vehicle, reference, current.

Each reader takes a :class:`~auvtrack.scenario.schema.Table` and gives the object it describes,
with the full dotted key in every refusal.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation, parse_mask
from auvtrack.kinematics.thrusters import PRESETS, ThrustAnalysis, Thruster, analyse
from auvtrack.ocean.at_vehicle import WaterAtVehicle
from auvtrack.ocean.changes import ChangingCurrent
from auvtrack.ocean.currents import ConstantCurrent, ExpressionCurrent
from auvtrack.ocean.field import Sum, TimeCurrent, Uniform, WaterField
from auvtrack.ocean.gauss_markov import GaussMarkovCurrent
from auvtrack.ocean.in_time import InTime
from auvtrack.ocean.profile import DepthProfile
from auvtrack.ocean.spectra import SPECTRA, make_spectrum
from auvtrack.ocean.waves import SeaState
from auvtrack.references import LectureProgramSpiral, Reference
from auvtrack.references.catalog import ATTITUDES as ATTITUDE_KINDS
from auvtrack.references.catalog import PATHS as PATH_KINDS
from auvtrack.references.catalog import REQUIRED, Kind
from auvtrack.scenario.schema import Table

__all__ = ["vehicle_analysis", "read_vehicle", "read_thrusters", "read_parameters", "read_reference", "read_current",
           "read_waves", "run_length", "CURRENT_KINDS",
           "PATHS", "ATTITUDES", "PATH_KEYS", "ATTITUDE_KEYS"]

#: Names of the paths and attitudes a file can give (registered in references.py: see catalog.py).
PATHS = tuple(PATH_KINDS)
ATTITUDES = tuple(ATTITUDE_KINDS)
#: Keys of [reference] that each path and attitude reads (for "not used with ..." messages).
PATH_KEYS = {name: tuple(k.name for k in kind.keys) for name, kind in PATH_KINDS.items()}
ATTITUDE_KEYS = {name: tuple(k.name for k in kind.keys) for name, kind in ATTITUDE_KINDS.items()}


def _actuated(veh: Table):
    """ha from ``actuated`` names, a ``thrusters`` preset, ``[[vehicle.thruster]]`` tables or a built-in vehicle."""
    given = [k for k in ("actuated", "thrusters", "thruster") if veh.has(k)]
    dyn = veh.raw("dynamics") if veh.has("dynamics") else None
    builtin = None
    if isinstance(dyn, dict) and "model" in dyn:
        from auvtrack.vehicles import get, names

        builtin = Table(dyn, veh.key("dynamics")).string("model", choices=names())  # the full key if refused
        vehicle = get(builtin)
        if vehicle.actuated:  # steered by fins: its actuation is its own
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
    analysis = analyse(read_thrusters(veh))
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


#: Thrusters a file may list: the allocation and thrusters.png grow with their count.
MAX_THRUSTERS = 32


def read_thrusters(veh: Table) -> tuple[Thruster, ...]:
    """The thrusters ``[vehicle]`` gives: a preset or ``[[vehicle.thruster]]`` tables; empty otherwise."""
    if veh.has("thrusters"):
        return PRESETS[veh.string("thrusters", choices=PRESETS)]
    if not veh.has("thruster"):
        return ()
    items = veh.raw("thruster")
    if not isinstance(items, list) or not items:
        raise ConfigError("vehicle.thruster", "expected one or more [[vehicle.thruster]] tables")
    if len(items) > MAX_THRUSTERS:  # every later step (allocation, the pictures) grows with their count
        raise ConfigError("vehicle.thruster", f"{len(items)} thrusters: at most {MAX_THRUSTERS} (a real vehicle has "
                          "a few; an ROV of many thrusters is modelled by its groups)")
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
    return read_vehicle(Table(document, "").table("vehicle", required=True))


def read_vehicle(veh: Table) -> tuple[Actuation, ThrustAnalysis | None]:
    r_e = veh.vector("control_point", 3, [0.0, 0.0, 0.0])
    he = parse_mask(veh.raw("controlled"), OUTPUT_NAMES, "vehicle.controlled")
    ha, thrust = _actuated(veh)
    return Actuation(ha, he, r_e, validate=False), thrust


def read_parameters(ref: Table) -> dict[str, float]:
    table = ref.table("parameters")
    out = {}
    for key in list(table.data):
        from auvtrack.references.expressions import CONSTANTS, FUNCTIONS  # SymPy, only for a file that uses it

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
            from auvtrack.references.expressions import parse  # SymPy, only for a file that uses it

            value = parse(table.raw(key.name, *fallback), table.key(key.name), parameters)
        else:
            value = table.raw(key.name, *fallback)
        args[key.arg] = value
    if kind.wants_keys:
        args["keys"] = tuple(table.key(k.name) for k in kind.keys)
    return kind.build(**args)


def read_reference(ref: Table, as_printed: bool, parameters: dict, angles_controlled: bool) -> Reference:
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


#: Values of ``current.kind``: a constant or expressions of t (``velocity``, the default), MSS's changing
#: current, a first-order Gauss-Markov process, a depth profile, or a sum of these (``[[current.parts]]``).
CURRENT_KINDS = ("constant", "changes", "gauss-markov", "profile", "sum")
_CHANGE_KEYS = ("speed_target", "speed_rate", "speed_time", "direction_target", "direction_rate", "direction_time")


def run_length(document: dict) -> float:
    """The run's ``simulation.t_final`` as written (s), or its default: how long a random current is realised."""
    from auvtrack.scenario.settings import SimulationSettings

    table = document.get("simulation") if isinstance(document, dict) else None
    value = table.get("t_final") if isinstance(table, dict) else None  # a table that is not one: refused later
    if isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < float("inf"):
        return float(value)
    return SimulationSettings.t_final


def read_current(cur: Table, parameters: dict, duration: float = 200.0, waves: SeaState | None = None):
    """The ``[current]`` table: its ``kind`` (:data:`CURRENT_KINDS`) and keys; ``duration`` (s) is how long a
    Gauss-Markov process is realised (the run's t_final); ``waves`` (:func:`read_waves`) are added to it.

    Returns today's :class:`ConstantCurrent` or :class:`ExpressionCurrent` for a current of ``velocity``
    without waves, an :class:`InTime` for a field uniform in space, else (a profile, waves) a
    :class:`WaterAtVehicle`, which the plants and the law evaluate at the vehicle's position O.
    """
    kind = cur.string("kind", "constant", choices=CURRENT_KINDS)
    field: WaterField
    if kind != "constant":
        field = _water(cur, kind, duration)
    else:
        raw = cur.raw("velocity", [0.0, 0.0, 0.0])
        if not isinstance(raw, list) or len(raw) != 3:
            raise ConfigError("current.velocity", f"expected a list of 3 numbers or expressions in t, got {raw!r}")
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw):
            steady = ConstantCurrent(cur.vector("velocity", 3, [0.0, 0.0, 0.0]))
            if waves is None:
                return steady
            field = Uniform(steady.velocity, key="current.velocity")
        else:
            from auvtrack.references.expressions import parse  # SymPy, only for a file that uses it

            exprs = [parse(v, f"current.velocity[{i}]", parameters) for i, v in enumerate(raw)]
            if waves is None:
                return ExpressionCurrent(exprs, raw)
            field = TimeCurrent(ExpressionCurrent(exprs, raw))
    if waves is not None:
        return WaterAtVehicle(Sum([field, waves], key=cur.prefix), key=cur.prefix)
    if _in_space(field):
        return WaterAtVehicle(field, key=cur.prefix)
    return InTime(field, cur.prefix)


def _in_space(field: WaterField) -> bool:
    """True when the field's velocity depends on the position (a profile somewhere in it)."""
    if isinstance(field, Sum):
        return any(_in_space(f) for f in field.parts)
    return isinstance(field, (DepthProfile, SeaState))


#: Keys of ``[waves]`` (:func:`read_waves`).
WAVE_KEYS = ("spectrum", "hs", "tp", "gamma", "direction", "spreading", "components", "seed", "normalise", "tail")


def read_waves(table: Table) -> SeaState | None:
    """The ``[waves]`` table as a realised sea state (None when the table is absent or empty).

    Keys: ``spectrum`` ("jonswap" or "pierson-moskowitz", default "jonswap"), ``hs`` (m) and ``tp`` (s)
    (required), ``gamma`` (JONSWAP, default 3.3), ``direction`` (deg, from north clockwise, the direction
    the waves travel towards; default 0), ``spreading`` (s of cos^2s, an integer; default none:
    long-crested), ``components`` (default 150), ``seed`` (default 0), ``normalise`` ("exact" or "dnv"),
    ``tail`` (fraction of m0 left above the highest component, default 0.001).
    """
    if not table.data:
        return None
    name = table.string("spectrum", "jonswap", choices=SPECTRA)
    spectrum = make_spectrum(name, table.raw("hs"), table.raw("tp"), table.raw("gamma", None),
                             table.string("normalise", "exact", choices=("exact", "dnv")), key=table.prefix)
    sea = SeaState(spectrum, table.raw("components", 150), table.raw("direction", 0.0), table.raw("spreading", None),
                   table.raw("seed", 0), tail=table.raw("tail", 1e-3), key=table.prefix)
    table.finish()
    return sea


def _water(table: Table, kind: str, duration: float) -> WaterField:
    """The water field of one ``[current]`` table (or one of its ``parts``) of this ``kind``."""
    key = table.prefix
    if kind == "changes":
        changes = {k: table.number(k) for k in _CHANGE_KEYS if table.has(k)}
        return ChangingCurrent(table.number("speed"), table.number("direction"), **changes,
                               vertical=table.number("vertical", 0.0), key=key)
    if kind == "gauss-markov":
        return GaussMarkovCurrent(table.raw("mean", [0.0, 0.0, 0.0]), table.raw("sigma"), table.raw("time_constant"),
                                  table.number("duration", duration, positive=True), seed=table.raw("seed", 0),
                                  bounds=table.raw("bounds", None), key=key)
    if kind == "constant":
        return Uniform(table.vector("velocity", 3), key=f"{key}.velocity")
    if kind == "profile":
        if table.has("file"):
            return DepthProfile(file=_string(table, "file"), ends=table.string("ends", "pchip"), key=key)
        return DepthProfile(table.raw("depths"), table.raw("velocities"), ends=table.string("ends", "pchip"), key=key)
    parts = table.raw("parts")
    if not isinstance(parts, list) or not parts:
        raise ConfigError(f"{key}.parts", f"expected one or more [[{key}.parts]] tables, got {parts!r}")
    fields = []
    for i, data in enumerate(parts):
        part = Table(data, f"{key}.parts[{i}]")
        fields.append(_water(part, part.string("kind", choices=CURRENT_KINDS[:4]), duration))
        part.finish()
    return Sum(fields, key=key)


def _string(table: Table, name: str) -> str:
    """A non-empty string entry (a file name: relative to the directory the command runs in)."""
    value = table.raw(name)
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(table.key(name), f"expected the name of a file, got {value!r}")
    return value
