"""The ``[controller]`` of a setpoint scenario: ``type = "depth-heading"`` and its keys.

``controller.type`` chooses the control philosophy (docs/scenarios.md):

- ``"kinematic"`` (the default): the lecture's law on a control point E
  tracking a reference path, with the dynamic cascade under it when the
  vehicle has dynamics;
- ``"depth-heading"``: Fossen's REMUS 100 depth and heading autopilots
  (:class:`~auvtrack.autopilots.depth_heading.DepthHeadingAutopilot`) holding a depth, a
  heading and a propeller speed. Keys: ``depth`` (m, NED, positive down),
  ``heading`` (deg), ``rpm``; ``rate`` (Hz: sampled with a zero-order hold, 50
  as published; absent: continuous time); a ``[controller.gains]`` table
  overriding the published :class:`~auvtrack.autopilots.depth_heading.DepthHeadingGains` by
  name, in their units (rad, s);
- ``"path-following"``: a LOS guidance law on waypoints in front of those autopilots, and
  ``"manoeuvre"``: the turning circle and the zigzag (:mod:`auvtrack.scenario.guided`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from auvtrack.autopilots.depth_heading import DepthHeadingAutopilot, DepthHeadingGains
from auvtrack.errors import ConfigError
from auvtrack.rules import number
from auvtrack.scenario.schema import Table

__all__ = ["CONTROLLER_TYPES", "DepthHeadingSpec", "controller_type", "read_depth_heading", "read_gains",
           "KINEMATIC_KEYS"]

#: Values of ``controller.type``; the first is the default.
CONTROLLER_TYPES = ("kinematic", "depth-heading", "path-following", "manoeuvre")
#: Keys of [controller] a depth-heading controller reads.
DEPTH_HEADING_KEYS = ("type", "depth", "heading", "rpm", "rate", "gains")
#: Largest sampling rate, Hz (the sampled run takes one integration step per sample).
MAX_RATE = 1000.0


@dataclass(frozen=True)
class DepthHeadingSpec:
    """What a depth-heading controller is asked to do.

    Attributes
    ----------
    depth : float
        Wanted depth, m (NED z, positive down; 0 to 100).
    heading : float
        Wanted heading, rad.
    rpm : float
        Propeller speed, rpm (0 to 1525).
    rate : float or None
        Sampling rate, Hz, with a zero-order hold (50 as published); None: continuous time.
    gains : DepthHeadingGains
        Gains and reference models (published values by default).

    Raises
    ------
    ConfigError
        Naming the scenario-file key (``controller.depth``, ``controller.gains.kp_z``).
    """

    depth: float
    heading: float
    rpm: float
    rate: float | None = None
    gains: DepthHeadingGains = field(default_factory=DepthHeadingGains)

    def __post_init__(self):
        if self.rate is not None:
            rate = number(self.rate, "controller.rate", positive=True)
            if rate > MAX_RATE:
                raise ConfigError("controller.rate", f"must be a number of Hz in (0, {MAX_RATE:g}], got {rate:g}")
            object.__setattr__(self, "rate", rate)
        if not isinstance(self.gains, DepthHeadingGains):
            raise ConfigError("controller.gains", f"expected DepthHeadingGains, got {type(self.gains).__name__}")
        try:
            self.autopilot()
        except ConfigError as exc:
            raise ConfigError(f"controller.{exc.key}", exc.message) from None

    @property
    def sample_time(self) -> float:
        """Sampling period, s (0.02, the published one, for a continuous controller's discrete twin)."""
        return 1.0 / self.rate if self.rate else 0.02

    def autopilot(self) -> DepthHeadingAutopilot:
        """A fresh :class:`DepthHeadingAutopilot` with these settings, at rest."""
        return DepthHeadingAutopilot(self.depth, self.heading, self.rpm, sample_time=self.sample_time,
                                     gains=self.gains)

    def describe(self) -> dict:
        """For the summary's settings (heading in degrees, as written in a file)."""
        return {"type": "depth-heading", "depth_m": self.depth, "heading_deg": math.degrees(self.heading),
                "rpm": self.rpm, "rate_hz": self.rate,
                "gains": {f.name: getattr(self.gains, f.name) for f in fields(self.gains)}}


def controller_type(document: dict) -> str:
    """``controller.type`` of a document (default ``"kinematic"``), checked against :data:`CONTROLLER_TYPES`."""
    ctl = document.get("controller")
    if not isinstance(ctl, dict) or "type" not in ctl:
        return CONTROLLER_TYPES[0]
    return Table(ctl, "controller").string("type", choices=CONTROLLER_TYPES)


def read_depth_heading(ctl: Table) -> DepthHeadingSpec:
    """The :class:`DepthHeadingSpec` of a ``[controller]`` table with ``type = "depth-heading"``.

    Keys of the kinematic law (``gain``, ``velocity_gain``, ...) are refused,
    naming the controller type; so are unknown keys.
    """
    ctl.string("type", choices=CONTROLLER_TYPES)
    depth = ctl.number("depth")
    heading = math.radians(ctl.number("heading"))
    rpm = ctl.number("rpm")
    rate = ctl.number("rate", positive=True) if ctl.has("rate") else None
    gains = read_gains(ctl)
    not_here = "not used with controller.type = 'depth-heading' (the autopilot has its own gains: [controller.gains])"
    ctl.finish({k: not_here for k in KINEMATIC_KEYS})
    return DepthHeadingSpec(depth, heading, rpm, rate, gains)


#: Keys of the kinematic law's [controller], refused by the autopilots' controller types.
KINEMATIC_KEYS = ("gain", "velocity_gain", "model", "as_printed", "actuator_lead")


def read_gains(ctl: Table) -> DepthHeadingGains:
    """``[controller.gains]``: the published :class:`DepthHeadingGains` with the table's overrides by name.

    Raises
    ------
    ConfigError
        An unknown or misspelt gain, or a value that is not a positive number (``controller.gains.kp_z``).
    """
    table = ctl.table("gains")
    names = [f.name for f in fields(DepthHeadingGains)]
    overrides = {name: table.number(name) for name in names if table.has(name)}
    table.refuse_misspelt(*names)
    for key in table.data:
        if key not in names:
            raise ConfigError(table.key(key), f"unknown gain (valid: {', '.join(names)})")
    return replace(DepthHeadingGains(), **overrides)  # its errors name controller.gains.NAME
