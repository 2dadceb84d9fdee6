"""Guided scenarios of the REMUS 100: path following (LOS guidance on waypoints) and the ITTC manoeuvres.

- ``controller.type = "path-following"``: a ``[guidance]`` table (law, look-ahead, gains, switch radius,
  waypoints, observer gain; :class:`~auvtrack.guidance.laws.GuidanceSettings`) and the autopilots'
  ``[controller]`` keys ``rpm``, ``rate`` and ``[controller.gains]``;
  :class:`~auvtrack.autopilots.path_stage.PathFollowingStage` flies it.
- ``controller.type = "manoeuvre"``: ``kind = "turning-circle"`` or ``"zigzag"``, ``rudder_deg``,
  ``heading_deg`` (zigzag), ``execute_s``, ``depth``, ``rpm``, ``rate``, ``[controller.gains]``;
  :class:`~auvtrack.autopilots.manoeuvre_stage.ManoeuvreStage` flies it.

Both are sampled (``rate`` Hz, default 20: MSS's ``SIMremus100.m`` runs at h = 0.05 s): the guidance,
its estimates, the leg, the zigzag's rudder side and the autopilots advance at the samples, the plant is
integrated under the hold by RK4 sub-steps (:func:`auvtrack.simulation.held.solve_held`). The keys of a
kinematic scenario are refused as in :mod:`auvtrack.scenario.setpoint`; so is every unknown key.
docs/scenarios.md ("Path following", "Manoeuvres") lists the keys, docs/guidance.md the method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from auvtrack.autopilots.depth_heading import DepthHeadingAutopilot, DepthHeadingGains
from auvtrack.errors import ConfigError
from auvtrack.guidance.laws import GuidanceSettings
from auvtrack.guidance.track import Waypoints
from auvtrack.rules import number
from auvtrack.scenario.autopilot import KINEMATIC_KEYS, MAX_RATE, read_gains
from auvtrack.scenario.fin_base import FinScenario, read_fin_document
from auvtrack.scenario.schema import Table

__all__ = ["PathFollowingSpec", "ManoeuvreSpec", "PathFollowingScenario", "ManoeuvreScenario",
           "path_following_document", "manoeuvre_document", "GUIDANCE_KEYS", "MANOEUVRES"]

#: Keys of [guidance] (GuidanceSettings' fields, the waypoints and the LOS observer's gain).
GUIDANCE_KEYS = tuple(f.name for f in fields(GuidanceSettings)) + ("waypoints", "observer_gain")
#: Values of ``controller.kind`` of a manoeuvre.
MANOEUVRES = ("turning-circle", "zigzag")
#: Default rate of the guided controllers, Hz (MSS: h = 0.05 s).
DEFAULT_RATE = 20.0


def _rate(rate: float, key: str = "controller.rate") -> float:
    rate = number(rate, key, positive=True)
    if rate > MAX_RATE:
        raise ConfigError(key, f"must be a number of Hz in (0, {MAX_RATE:g}], got {rate:g}")
    return rate


def _autopilot(depth: float, heading: float, rpm: float, rate: float, gains: DepthHeadingGains,
               depth_key: str) -> DepthHeadingAutopilot:
    try:
        return DepthHeadingAutopilot(depth, heading, rpm, sample_time=1.0 / rate, gains=gains)
    except ConfigError as exc:
        key = depth_key if exc.key == "depth" else f"controller.{exc.key}"
        raise ConfigError(key, exc.message) from None


@dataclass(frozen=True)
class PathFollowingSpec:
    """What a path-following controller is asked to do.

    Attributes
    ----------
    guidance : GuidanceSettings
        The law and its gains (keys ``guidance.*``).
    points : ndarray, shape (n, 3)
        Waypoints, NED, m (``guidance.waypoints``).
    rpm : float
        Propeller speed, rpm (0 to 1525).
    rate : float
        Guidance and autopilot rate, Hz.
    observer_gain : float
        ``K_f`` of the LOS observers, 1/s (MSS: 0.5).
    gains : DepthHeadingGains
        The autopilots' gains (``[controller.gains]``).
    """

    guidance: GuidanceSettings
    points: Any
    rpm: float = 1525.0
    rate: float = DEFAULT_RATE
    observer_gain: float = 0.5
    gains: DepthHeadingGains = field(default_factory=DepthHeadingGains)

    def __post_init__(self):
        if not isinstance(self.guidance, GuidanceSettings):
            raise ConfigError("guidance", f"expected GuidanceSettings, got {type(self.guidance).__name__}")
        path = self.guidance.waypoints(self.points)
        object.__setattr__(self, "points", path.points)
        object.__setattr__(self, "rate", _rate(self.rate))
        object.__setattr__(self, "observer_gain", number(self.observer_gain, "guidance.observer_gain", positive=True))
        if self.guidance.law != "alos3d":
            deep = [k for k, z in enumerate(path.points[:, 2]) if not 0.0 <= z <= 100.0]
            if deep:
                raise ConfigError("guidance.waypoints", f"waypoint {deep[0]} is at depth {path.points[deep[0], 2]:g} "
                                  "m: the depth autopilot of a 2-D law holds 0 to 100 m")
        self.autopilot()

    def waypoints(self) -> Waypoints:
        """The path with its switch radius and rule."""
        return self.guidance.waypoints(self.points)

    def autopilot(self) -> DepthHeadingAutopilot:
        """Fresh autopilots at rest (their depth and heading set at each sample by the stage)."""
        return _autopilot(float(np.clip(self.points[1, 2], 0.0, 100.0)), 0.0, self.rpm, self.rate, self.gains,
                          "guidance.waypoints")

    def describe(self) -> dict:
        """For the summary's settings."""
        g = self.guidance
        return {"type": "path-following", "law": g.law, "look_ahead_h_m": g.delta_h, "look_ahead_v_m": g.delta_v,
                "kappa_m_s": g.kappa, "gamma_h": g.gamma_h, "gamma_v": g.gamma_v, "switch_radius_m": g.switch_radius,
                "switching": g.switching, "waypoints": np.asarray(self.points).tolist(), "rpm": self.rpm,
                "rate_hz": self.rate, "observer_gain": self.observer_gain,
                "gains": {f.name: getattr(self.gains, f.name) for f in fields(self.gains)}}


@dataclass(frozen=True)
class ManoeuvreSpec:
    """A turning circle or a zigzag, after a straight approach on the autopilots.

    Attributes
    ----------
    kind : {"turning-circle", "zigzag"}
    rudder_deg : float
        Rudder angle, deg (> 0: to starboard first; at most the rudder's limit).
    heading_deg : float
        Zigzag: the heading change at which the rudder is reversed, deg, in (0, 180).
    execute_s : float
        Time the rudder is put over, s (> 0: before it the autopilots hold the initial heading and the depth).
    depth : float
        Depth the stern planes hold throughout, m (0 to 100).
    rpm : float
        Propeller speed, rpm.
    rate : float
        Autopilot rate, Hz.
    gains : DepthHeadingGains
    """

    kind: str
    rudder_deg: float
    execute_s: float
    depth: float
    heading_deg: float = 10.0
    rpm: float = 1525.0
    rate: float = DEFAULT_RATE
    gains: DepthHeadingGains = field(default_factory=DepthHeadingGains)

    def __post_init__(self):
        if self.kind not in MANOEUVRES:
            raise ConfigError("controller.kind", f"must be one of {', '.join(MANOEUVRES)}, got {self.kind!r}")
        rudder = number(self.rudder_deg, "controller.rudder_deg", positive=True)
        object.__setattr__(self, "rudder_deg", rudder)
        heading = number(self.heading_deg, "controller.heading_deg", positive=True)
        if heading >= 180.0:
            raise ConfigError("controller.heading_deg", f"must be below 180 degrees, got {heading:g}")
        object.__setattr__(self, "heading_deg", heading)
        object.__setattr__(self, "execute_s", number(self.execute_s, "controller.execute_s", positive=True))
        object.__setattr__(self, "rate", _rate(self.rate))
        self.autopilot(0.0)

    def autopilot(self, heading: float) -> DepthHeadingAutopilot:
        """Fresh autopilots holding ``heading`` (rad) and the depth."""
        return _autopilot(self.depth, heading, self.rpm, self.rate, self.gains, "controller.depth")

    def describe(self) -> dict:
        """For the summary's settings."""
        return {"type": "manoeuvre", "kind": self.kind, "rudder_deg": self.rudder_deg,
                **({"heading_change_deg": self.heading_deg} if self.kind == "zigzag" else {}),
                "execute_s": self.execute_s, "depth_hold_m": self.depth, "rpm": self.rpm, "rate_hz": self.rate,
                "gains": {f.name: getattr(self.gains, f.name) for f in fields(self.gains)}}


class _Guided(FinScenario):
    """The parts of the two guided kinds that are alike (sampled at ``controller.rate``)."""

    @property
    def sample_rate(self) -> float:
        """Rate of the sampled controller, Hz."""
        return self.controller.rate

    def substeps(self) -> int:
        """RK4 steps per sample: the hold over the plant's fastest time constant (the 0.1-s fin lag)."""
        from auvtrack.simulation.held import fastest_rate, substeps

        loop = self.closed_loop()
        x = loop.initial_state(self.initial_pose)
        return substeps(1.0 / self.controller.rate, fastest_rate(loop.plant.rhs, 0.0, x, loop.control(0.0, x)))

    def summary_settings(self, max_step: float) -> dict:
        """The settings ``summary.json`` records."""
        return {**self.common_settings(max_step, "RK4 sub-steps per sample (zero-order hold)"),
                "controller": self.controller.describe()}


@dataclass(frozen=True)
class PathFollowingScenario(_Guided, FinScenario):
    """The REMUS 100 following waypoints: a LOS law in front of Fossen's autopilots (module docstring)."""

    controller: PathFollowingSpec

    CONTROLLER_TYPE = "path-following"

    def _check_controller(self) -> None:
        if not isinstance(self.controller, PathFollowingSpec):
            raise ConfigError("controller", f"expected a PathFollowingSpec, got {type(self.controller).__name__}")

    def closed_loop(self):
        """The plant under the guidance stage, sampled at ``controller.rate``."""
        from auvtrack.autopilots.path_stage import PathFollowingStage
        from auvtrack.simulation.loop import ClosedLoop

        c = self.controller
        plant = self.plant()
        stage = PathFollowingStage(c.autopilot(), c.guidance, c.waypoints(), c.observer_gain,
                                   float(self.model().limits[0]))
        return self.estimated(ClosedLoop(None, plant, [stage]))

    def describe_lines(self) -> list[str]:
        """What ``auvtrack check`` prints about the controller and the vehicle."""
        c, g = self.controller, self.controller.guidance
        gain = {"los": "", "ilos": f", kappa {g.kappa:g} m/s", "alos": f", gamma_h {g.gamma_h:g}",
                "alos3d": f", gamma_h {g.gamma_h:g}, gamma_v {g.gamma_v:g}"}[g.law]
        legs = len(c.points) - 1
        return [f"controller: path following, {g.law} (look-ahead {g.delta_h:g} m horizontal, {g.delta_v:g} m "
                f"vertical{gain}) in front of Fossen's depth and heading autopilots, sampled at {c.rate:g} Hz",
                f"path: {len(c.points)} waypoints, {legs} leg{'s' * (legs > 1)}, switch radius {g.switch_radius:g} m "
                f"({g.switching}); propeller {c.rpm:g} rpm; LOS observer gain {c.observer_gain:g} 1/s",
                self.vehicle_line()]


@dataclass(frozen=True)
class ManoeuvreScenario(_Guided, FinScenario):
    """The REMUS 100's turning circle or zigzag (ITTC), the stern planes holding depth."""

    controller: ManoeuvreSpec

    CONTROLLER_TYPE = "manoeuvre"

    def _check_controller(self) -> None:
        if not isinstance(self.controller, ManoeuvreSpec):
            raise ConfigError("controller", f"expected a ManoeuvreSpec, got {type(self.controller).__name__}")

    def __post_init__(self):
        super().__post_init__()
        limit = math.degrees(float(self.model().limits[0]))
        if self.controller.rudder_deg > limit * (1 + 1e-12):
            raise ConfigError("controller.rudder_deg", f"beyond the rudder's limit {limit:g} deg, got "
                              f"{self.controller.rudder_deg:g}")
        if self.controller.execute_s >= self.simulation.t_final:
            raise ConfigError("controller.execute_s", f"{self.controller.execute_s:g} s is not before the run's end "
                              f"(simulation.t_final = {self.simulation.t_final:g} s)")

    def closed_loop(self):
        """The plant under the manoeuvre stage, sampled at ``controller.rate``."""
        from auvtrack.autopilots.manoeuvre_stage import ManoeuvreStage
        from auvtrack.simulation.loop import ClosedLoop

        c = self.controller
        stage = ManoeuvreStage(c.autopilot(self.initial_pose[5]), c.kind, math.radians(c.rudder_deg),
                               math.radians(c.heading_deg), c.execute_s)
        return self.estimated(ClosedLoop(None, self.plant(), [stage]))

    def describe_lines(self) -> list[str]:
        """What ``auvtrack check`` prints about the controller and the vehicle."""
        c = self.controller
        what = (f"turning circle, rudder {c.rudder_deg:g} deg" if c.kind == "turning-circle"
                else f"zigzag {c.rudder_deg:g}/{c.heading_deg:g}")
        return [f"controller: manoeuvre, {what} at t = {c.execute_s:g} s after a straight approach on the heading "
                f"autopilot; stern planes hold {c.depth:g} m; {c.rpm:g} rpm; sampled at {c.rate:g} Hz",
                self.vehicle_line()]


def path_following_document(document: dict, name: str = "scenario") -> PathFollowingScenario:
    """Validate a document with ``controller.type = "path-following"`` and build its scenario.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    ctl, common = read_fin_document(document, "path-following", "the guidance law follows [guidance] waypoints",
                                    ("guidance",))
    ctl.string("type")
    rpm = ctl.number("rpm", 1525.0)
    rate = ctl.number("rate", DEFAULT_RATE, positive=True)
    gains = read_gains(ctl)
    not_here = "not used with controller.type = 'path-following'"
    ctl.finish({**{k: f"{not_here} (the guidance law sets them: [guidance])" for k in ("depth", "heading")},
                **{k: not_here for k in KINEMATIC_KEYS}})
    g = Table(document.get("guidance", {}), "guidance")
    if "guidance" not in document:
        raise ConfigError("guidance", "missing (the table of the guidance law: law, waypoints, ...)")
    raw = g.raw("waypoints")
    values = {f.name: g.raw(f.name) for f in fields(GuidanceSettings) if g.has(f.name)}
    observer = g.raw("observer_gain", 0.5)
    g.finish()
    for key, value in values.items():
        if key not in ("law", "switching") and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise ConfigError(f"guidance.{key}", f"expected a number, got {value!r}")
    if not isinstance(raw, list) or not all(isinstance(p, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in p) for p in raw):
        raise ConfigError("guidance.waypoints", f"expected a list of [x, y, z] points in metres, got {raw!r}")
    if isinstance(observer, bool) or not isinstance(observer, (int, float)):
        raise ConfigError("guidance.observer_gain", f"expected a number, got {observer!r}")
    spec = PathFollowingSpec(GuidanceSettings(**values), raw, rpm, rate, float(observer), gains)
    return PathFollowingScenario(name=name, controller=spec, document=document, **common)


def manoeuvre_document(document: dict, name: str = "scenario") -> ManoeuvreScenario:
    """Validate a document with ``controller.type = "manoeuvre"`` and build its scenario.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    ctl, common = read_fin_document(document, "manoeuvre", "the rudder is set open loop: controller.rudder_deg")
    ctl.string("type")
    kind = ctl.string("kind", choices=MANOEUVRES)
    spec = ManoeuvreSpec(kind, ctl.number("rudder_deg", 15.0 if kind == "turning-circle" else 10.0),
                         ctl.number("execute_s"), ctl.number("depth", common["initial_pose"][2]),
                         ctl.number("heading_deg", 10.0) if kind == "zigzag" else 10.0, ctl.number("rpm", 1525.0),
                         ctl.number("rate", DEFAULT_RATE, positive=True), read_gains(ctl))
    not_here = "not used with controller.type = 'manoeuvre'"
    ctl.finish({"heading": f"{not_here} (the approach holds the initial heading: initial.attitude)",
                **({"heading_deg": f"{not_here} with kind = 'turning-circle' (a zigzag's reversal angle)"}
                   if kind == "turning-circle" else {}),
                **{k: not_here for k in KINEMATIC_KEYS}})
    return ManoeuvreScenario(name=name, controller=spec, document=document, **common)
