"""Kinematic scenarios: the lecture's law on a vehicle (kinematic, or with dynamics), validated.

:func:`from_document` reads a document whose ``controller.type`` is ``"kinematic"`` (the default)
into a :class:`Scenario`; :func:`auvtrack.scenario.reader.from_document` dispatches to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from auvtrack.checks.follow import vertical_tangent
from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation
from auvtrack.kinematics.law import KinematicController, _gains
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.kinematics.thrusters import ThrustAnalysis
from auvtrack.navigation.config import Navigation, check_navigation
from auvtrack.ocean.at_vehicle import WATER_KNOWLEDGE, check_below_surface, known_water
from auvtrack.ocean.currents import ExpressionCurrent, check_sea_speed
from auvtrack.references import LectureProgramSpiral, Reference
from auvtrack.rules import SPEED, check_magnitude, vector
from auvtrack.scenario.autopilot import DEPTH_HEADING_KEYS
from auvtrack.scenario.dynamics import Dynamics, check_rate, read_dynamics
from auvtrack.scenario.quaternion import (
    check_euler_lateral,
    check_lateral,
    quaternion_controller,
    quaternion_loop,
    quaternion_plant,
)
from auvtrack.scenario.schema import Table
from auvtrack.scenario.sections import (
    read_current,
    read_parameters,
    read_reference,
    read_thrusters,
    read_vehicle,
    read_waves,
    run_length,
)
from auvtrack.scenario.settings import TOP_KEYS, SimulationSettings, read_simulation
from auvtrack.simulation.blocks import Current
from auvtrack.simulation.loop import ClosedLoop

__all__ = ["Scenario", "from_document"]


def _sized(value, n: int) -> bool:
    return hasattr(value, "__len__") and not isinstance(value, (str, bytes)) and len(value) == n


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
    water : {"true", "mean", "none"}
        What the law's feedforward knows of the water (``controller.water``): the current itself (the
        plant's, at O), its mean (:func:`~auvtrack.ocean.at_vehicle.known_water`), or nothing.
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
    water: str = "true"
    navigation: Navigation | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        for name, kind, what in (("actuation", Actuation, "an Actuation"), ("reference", Reference, "a Reference "
                                 "(a path and an attitude)"), ("current", Current, "a current (ConstantCurrent, "
                                 "ExpressionCurrent)"), ("simulation", SimulationSettings, "SimulationSettings")):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise ConfigError(name, f"expected {what}, got {type(value).__name__}")
        self.actuation.check()
        object.__setattr__(self, "gain", _gains(self.gain, len(self.actuation.controlled)))
        if not _sized(self.initial_pose, 6):
            raise ConfigError("initial", f"expected 6 finite numbers (x, y, z m; phi, theta, psi rad), got "
                              f"{self.initial_pose!r}")
        # each entry named by its key in a file, whether the pose came from one, a constructor or replace
        pose = (vector(self.initial_pose[:3], 3, "initial.position")
                + vector(self.initial_pose[3:], 3, "initial.attitude"))
        if abs(pose[4]) >= math.radians(89.9) and self.simulation.attitude == "euler":
            raise ConfigError("initial.attitude[1]", f"theta must be within +-89.9 deg (J2 is singular at +-90 deg), "
                              f"got {math.degrees(pose[4]):.4g} deg; simulation.attitude = \"quaternion\" has no "
                              "such limit")
        object.__setattr__(self, "initial_pose", pose)
        if not isinstance(self.as_printed, bool):
            raise ConfigError("controller.as_printed", f"expected true or false, got {self.as_printed!r}")
        if self.as_printed and not isinstance(self.reference, LectureProgramSpiral):
            raise ConfigError("controller.as_printed", "the lecture program's ref_traj is path = 'spiral' with "
                              "attitude = 'look-at' (a LectureProgramSpiral)")
        for name in ("name", "description"):
            if not isinstance(getattr(self, name), str):
                raise ConfigError(name, f"expected a string, got {getattr(self, name)!r}")
        if self.thrusters is not None and not isinstance(self.thrusters, ThrustAnalysis):
            raise ConfigError("vehicle.thruster", f"expected a ThrustAnalysis or None, got "
                              f"{type(self.thrusters).__name__}")
        if self.dynamics is not None and not isinstance(self.dynamics, Dynamics):
            raise ConfigError("vehicle.dynamics", f"expected Dynamics or None, got {type(self.dynamics).__name__}")
        k = len(self.actuation.actuated)
        if self.dynamics is not None and len(self.dynamics.velocity_gain) not in (1, k):
            raise ConfigError("controller.velocity_gain", f"expected one number or {k} (one per actuated velocity), "
                              f"got {len(self.dynamics.velocity_gain)}")
        if self.dynamics is not None and self.dynamics.rate is not None:
            check_rate(self.dynamics.rate, max(self.gain) + max(self.dynamics.velocity_gain), "Lambda + K_v",
                       self.simulation.t_final)
        if self.water not in WATER_KNOWLEDGE:
            raise ConfigError("controller.water", f"expected one of {', '.join(WATER_KNOWLEDGE)}, got {self.water!r}")
        if self.navigation is not None:
            check_navigation(self.navigation, self.dynamics)
            if self.navigation.estimated and self.simulation.attitude == "quaternion":
                raise ConfigError("navigation.estimator", "'eskf' runs on the Euler-angle plants only: the controller "
                                  "on the estimate is not wired for simulation.attitude = \"quaternion\" (use "
                                  "attitude = \"euler\", or estimator = 'truth')")
        self.controller()  # the law's own preconditions
        check_lateral(self)
        check_euler_lateral(self)
        self.check_signals()
        check_below_surface(self.current, self.initial_pose[2], "initial.position[2]", "the vehicle starts")

    def controller(self) -> KinematicController:
        """The kinematic law of this scenario (on a quaternion pose with ``simulation.attitude = "quaternion"``)."""
        if self.simulation.attitude == "quaternion":
            return quaternion_controller(self)
        return KinematicController(
            self.actuation, self.gain, self.reference, known_water(self.current, self.water), as_printed=self.as_printed
        )

    def plant(self):
        """The vehicle model of this scenario in its current: kinematic (eq. 8-10), or Fossen's with dynamics."""
        if self.simulation.attitude == "quaternion":
            return quaternion_plant(self)
        if self.dynamics is not None:
            return self.dynamics.plant(self.current, self.initial_pose)
        return KinematicPlant(self.actuation, self.current)

    def closed_loop(self) -> ClosedLoop:
        """Plant, law and (with dynamics) the velocity and allocation stages: the ``f(t, x)`` the integrator sees."""
        law = self.controller()
        if self.simulation.attitude == "quaternion":
            return quaternion_loop(self, law)
        if self.dynamics is not None:
            loop = self.dynamics.loop(law, self.current, self.initial_pose)
            if self.navigation is not None and self.navigation.estimated:  # the controller reads the estimate
                from auvtrack.navigation.in_loop import navigated

                return navigated(loop, self.navigation, self.simulation.sample)
            return loop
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
                raise _unevaluable(self.reference, t, exc) from None
            for i, v in enumerate(eta + deta):
                if not math.isfinite(v):
                    what = ("value of " if i < 6 else "rate of ") + OUTPUT_NAMES[i % 6]
                    raise ConfigError("reference", f"{what} is not finite at t = {t:g} s")
            pace = math.sqrt(deta[0] ** 2 + deta[1] ** 2 + deta[2] ** 2)
            if pace > SPEED.high:  # a reference no vehicle follows: refused, not run until the budget ends
                raise ConfigError("reference", f"moves at {pace:.3g} m/s at t = {t:g} s, beyond {SPEED.high:g} m/s "
                                  f"(the fastest underwater vehicles reach about that): a slower path")
            if not all(math.isfinite(c) for c in current):
                raise ConfigError("current.velocity", f"not finite at t = {t:g} s")
            speed = math.sqrt(sum(c * c for c in current))  # expressions and sums are bounded where sampled
            check_sea_speed(speed, "current.velocity" if isinstance(self.current, ExpressionCurrent) else "current",
                            f" at t = {t:g} s")
            check_below_surface(self.current, eta[2], "reference", f"E's reference at t = {t:g} s is")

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
            "controller_water": self.water,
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
        if self.navigation is not None:
            settings["navigation"] = self.navigation.describe()
        return settings

    def with_simulation(self, **overrides: Any) -> Scenario:
        """A copy with some simulation settings replaced (None values are ignored)."""
        changes = {k: v for k, v in overrides.items() if v is not None}
        return replace(self, simulation=replace(self.simulation, **changes))


def from_document(document: dict, name: str = "scenario") -> Scenario:
    """Validate a TOML document of a kinematic controller (as a dict) and build the :class:`Scenario`.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    top = Table(document, "")
    top.used.update(TOP_KEYS)
    top.finish()
    description = top.string("description", "")

    veh = top.table("vehicle", required=True)
    actuation, thrust = read_vehicle(veh)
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
    parameters = read_parameters(ref)
    reference = read_reference(ref, as_printed, parameters, any(he[3:]))

    cur = top.table("current")
    current = read_current(cur, parameters, run_length(document), read_waves(top.table("waves")))
    cur.finish()
    water = ctl.string("water", "true", choices=WATER_KNOWLEDGE)

    ini = top.table("initial")
    pose = ini.vector("position", 3, [0.0, 0.0, 0.0]) + ini.vector("attitude", 3, [0.0, 0.0, 0.0])
    dynamics = read_dynamics(veh, ctl, ini, read_thrusters(veh), max((float(g) for g in gains), default=None))
    veh.finish()
    ctl.finish({k: "only with controller.type = 'depth-heading' (the autopilot; without type, the controller is "
                   "the kinematic law)" for k in DEPTH_HEADING_KEYS if k not in ("type", "rate")})
    ini.finish({k: "only with controller.type = 'depth-heading' (the autopilot)" for k in ("ground_velocity",)})

    simulation = read_simulation(top.table("simulation"), SimulationSettings())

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
        water=water,
        navigation=Navigation.from_document(document),
    )
    if dynamics is not None:
        scenario.closed_loop()  # checks K_v counts and that the thrusters can steer the actuated velocities
    return scenario


def _unevaluable(reference: Any, t: float, exc: Exception) -> ConfigError:
    """The refusal of a reference that cannot be evaluated at ``t``, naming the key that causes it.

    The path is evaluated alone: when it is sound, the attitude failed, and a look-at attitude fails only
    where the path passes over (or under) its point (the horizontal distance rho = 0: ``phi = atan2(rho,
    z - z_pa)`` and its rate are undefined there).
    """
    from auvtrack.references import LookAt

    path = getattr(reference, "path", None)
    if path is None:
        return ConfigError("reference", f"cannot be evaluated at t = {t:g} s: {exc}")
    try:
        path(t)
    except (ArithmeticError, ValueError):
        return ConfigError("reference.path", f"cannot be evaluated at t = {t:g} s: {exc}")
    attitude = getattr(reference, "attitude", None)
    if isinstance(attitude, LookAt):
        return ConfigError("reference.look_at", f"the path passes over this point at t = {t:g} s (horizontal "
                           "distance 0: the look-at roll and its rate are undefined there); move it off the path")
    return ConfigError("reference.attitude", f"cannot be evaluated at t = {t:g} s: {exc}")
