"""Scenarios: everything one run needs, read and validated from a TOML document.

The built-in scenarios are TOML files shipped in ``auvtrack/scenarios/``;
:func:`load` takes a built-in name or a path to a file of the same schema.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path as FsPath
from typing import Any

from .actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation, parse_mask
from .control import KinematicController
from .currents import ConstantCurrent
from .errors import ConfigError
from .integrate import METHODS
from .references import LectureProgramSpiral, LookAt, Reference, Spiral, Tangent
from .schema import Table

__all__ = ["Scenario", "SimulationSettings", "load", "builtin_names", "builtin_text", "from_document"]

PATHS = ("spiral",)
ATTITUDES = ("look-at", "tangent")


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
    """

    t_final: float = 200.0
    rtol: float = 1e-3
    atol: float = 1e-6
    sample: float = 0.1
    method: str = "RK45"

    def __post_init__(self):
        for name in ("t_final", "rtol", "atol", "sample"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or v <= 0:
                raise ConfigError(f"simulation.{name}", f"must be a finite number > 0, got {v!r}")
        if self.sample > self.t_final:
            raise ConfigError("simulation.sample", f"must not exceed t_final = {self.t_final:g}, got {self.sample:g}")
        if self.method not in METHODS:
            raise ConfigError("simulation.method", f"unknown method {self.method!r} (valid: {', '.join(METHODS)})")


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
    current : ConstantCurrent
        Inertial sea current.
    initial_pose : tuple of 6 float
        CG pose at t = 0: (x, y, z) m, (phi, theta, psi) rad.
    simulation : SimulationSettings
    as_printed : bool
        Reproduce the lecture program's bugs (``lecture-program`` only).
    document : dict
        The TOML document it was read from (for the summary).
    """

    name: str
    description: str
    actuation: Actuation
    gain: tuple[float, ...]
    reference: Reference
    current: ConstantCurrent
    initial_pose: tuple[float, ...]
    simulation: SimulationSettings = SimulationSettings()
    as_printed: bool = False
    document: dict = field(default_factory=dict, compare=False, repr=False)

    def controller(self) -> KinematicController:
        """The kinematic law of this scenario."""
        return KinematicController(
            self.actuation, self.gain, self.reference, self.current, as_printed=self.as_printed
        )

    def with_simulation(self, **overrides: Any) -> Scenario:
        """A copy with some simulation settings replaced (None values are ignored)."""
        changes = {k: v for k, v in overrides.items() if v is not None}
        return replace(self, simulation=replace(self.simulation, **changes))


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the package."""
    folder = resources.files("auvtrack") / "scenarios"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_text(name: str) -> str:
    """The TOML text of a built-in scenario."""
    if name not in builtin_names():
        raise ConfigError("", f"unknown scenario {name!r} (built-in: {', '.join(builtin_names())})")
    return (resources.files("auvtrack") / "scenarios" / f"{name}.toml").read_text(encoding="utf-8")


def load(name_or_path: str) -> Scenario:
    """Load a built-in scenario by name, or a TOML file by path.

    Raises
    ------
    ConfigError
        Unknown name, unreadable or malformed file, invalid settings.
    """
    if name_or_path in builtin_names():
        text, name = builtin_text(name_or_path), name_or_path
    else:
        path = FsPath(name_or_path)
        if path.suffix != ".toml" and not path.exists():
            raise ConfigError("", f"unknown scenario {name_or_path!r} (built-in: {', '.join(builtin_names())})")
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ConfigError("", f"cannot read file: {getattr(exc, 'strerror', None) or exc}") from None
        name = path.stem
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("", f"malformed TOML: {exc}") from None
    return from_document(document, name)


def from_document(document: dict, name: str = "scenario") -> Scenario:
    """Validate a TOML document (as a dict) and build the :class:`Scenario`."""
    top = Table(document, "")
    description = top.string("description", "")

    veh = top.table("vehicle", required=True)
    r_e = veh.vector("control_point", 3, [0.0, 0.0, 0.0])
    ha = parse_mask(veh.raw("actuated"), VELOCITY_NAMES, "vehicle.actuated")
    he = parse_mask(veh.raw("controlled"), OUTPUT_NAMES, "vehicle.controlled")
    veh.finish()
    actuation = Actuation(ha, he, r_e)

    ctl = top.table("controller", required=True)
    gain_raw = ctl.raw("gain")
    gains = gain_raw if isinstance(gain_raw, list) else [gain_raw]
    for g in gains:
        if not isinstance(g, (int, float)) or isinstance(g, bool) or not math.isfinite(g) or g <= 0:
            raise ConfigError("controller.gain", f"each gain must be a finite number > 0, got {g!r}")
    as_printed = ctl.boolean("as_printed", False)
    ctl.finish()

    reference = _reference(top.table("reference", required=True), as_printed)

    cur = top.table("current")
    current = ConstantCurrent(cur.vector("velocity", 3, [0.0, 0.0, 0.0]))
    cur.finish()

    ini = top.table("initial")
    pose = ini.vector("position", 3, [0.0, 0.0, 0.0]) + ini.vector("attitude", 3, [0.0, 0.0, 0.0])
    ini.finish()
    if abs(pose[4]) >= math.radians(89.9):
        raise ConfigError("initial.attitude[1]", "theta must be within +-89.9 deg (J2 is singular at +-90 deg)")

    sim = top.table("simulation")
    d = SimulationSettings()
    simulation = SimulationSettings(
        t_final=sim.number("t_final", d.t_final, positive=True),
        rtol=sim.number("rtol", d.rtol, positive=True),
        atol=sim.number("atol", d.atol, positive=True),
        sample=sim.number("sample", d.sample, positive=True),
        method=sim.string("method", d.method, choices=METHODS),
    )
    sim.finish()
    top.finish()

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
    )
    scenario.controller()  # checks gain counts and the law's preconditions
    return scenario


def _reference(ref: Table, as_printed: bool) -> Reference:
    kind = ref.string("path", choices=PATHS)
    spiral = Spiral(
        radius=ref.number("radius", 2.0, positive=True),
        omega=ref.number("omega", 0.1, positive=True),
        center=ref.vector("center", 3, [0.0, 0.0, -3.0]),
        climb_rate=ref.number("climb_rate", 0.025),
    )
    assert kind == "spiral"
    mode = ref.string("attitude", choices=ATTITUDES)
    if mode == "look-at":
        attitude = LookAt(ref.vector("look_at", 3, [0.0, 0.0, 0.0]))
    else:
        attitude = Tangent()
    ref.finish()
    if as_printed:
        if mode != "look-at":
            raise ConfigError(
                "controller.as_printed", "the lecture program's ref_traj is the spiral with attitude = 'look-at'"
            )
        return LectureProgramSpiral(spiral, attitude)
    return Reference(spiral, attitude)
