"""What every scenario of a fin-steered vehicle under its own autopilots shares: the vehicle, current, start.

``controller.type = "depth-heading"`` (:mod:`auvtrack.scenario.setpoint`),
``"path-following"`` and ``"manoeuvre"`` (:mod:`auvtrack.scenario.guided`) fly
the REMUS 100 (``[vehicle.dynamics] model = "remus100"``) through Fossen's
autopilots: no reference path of E, no kinematic law. :class:`FinScenario`
holds and checks what they share (the vehicle, its current convention, the
current, the initial pose, velocity and actuators, the simulation settings)
and builds the plant; :func:`read_fin_document` reads those tables of a TOML
document, refusing the kinematic scenario's keys with one line naming the
key and the controller type.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from auvtrack.errors import ConfigError
from auvtrack.navigation.config import Navigation, check_autopilot
from auvtrack.ocean.at_vehicle import check_below_surface, water_at
from auvtrack.rules import vector, velocity6
from auvtrack.scenario.schema import Table
from auvtrack.scenario.sections import read_current, read_waves, run_length
from auvtrack.scenario.settings import TOP_KEYS, SimulationSettings, read_simulation
from auvtrack.simulation.blocks import Current
from auvtrack.vehicles.config import NUMBER_KEYS

__all__ = ["FinScenario", "read_fin_document", "VEHICLES", "SIMULATION_DEFAULTS"]

#: Vehicles these controllers can fly (``[vehicle.dynamics] model``).
VEHICLES = ("remus100",)
#: Simulation defaults: LSODA, which switches to its stiff method for the 0.1-s fin lag
#: (RK45 needs 3.6 times the evaluations, held back by stability, not accuracy; docs/remus100.md).
SIMULATION_DEFAULTS = SimulationSettings(method="LSODA", rtol=1e-6, atol=1e-8, max_step=math.inf)


@dataclass(frozen=True)
class FinScenario:
    """A validated scenario of a fin-steered vehicle under its own autopilots (the parts every kind shares).

    Attributes
    ----------
    name, description : str
    controller
        What the autopilots are asked to do (each kind's own spec, checked by :meth:`_check_controller`).
    current : Current
        Inertial sea current.
    initial_pose : tuple of 6 float
        Pose of O (the hull centre) at t = 0: m, rad.
    initial_velocity : tuple of 6 float
        Velocity of O at t = 0, body axes: relative to the water (nu_r, as in every dynamic scenario),
        or over ground (nu, the published model's state) when ``velocity_over_ground``.
    simulation : SimulationSettings
    velocity_over_ground : bool
        How :attr:`initial_velocity` is meant (file: ``[initial] ground_velocity`` instead of ``velocity``).
    initial_actuators : tuple of 3 float
        Actual rudder (rad), stern planes (rad), propeller (rpm) at t = 0; published: at rest, (0, 0, 0).
    current_axes : {"yaw", "full"}
        How the model turns the current into body axes (published: ``"yaw"``).
    vehicle : str
        The vehicle's name (``"remus100"``).
    document : dict
        The TOML document it was read from.
    """

    name: str
    description: str
    controller: Any
    current: Current
    initial_pose: tuple[float, ...] = (0.0,) * 6
    initial_velocity: tuple[float, ...] = (0.0,) * 6
    simulation: SimulationSettings = SIMULATION_DEFAULTS
    velocity_over_ground: bool = False
    initial_actuators: tuple[float, ...] = (0.0, 0.0, 0.0)
    current_axes: str = "yaw"
    vehicle: str = "remus100"
    document: dict = field(default_factory=dict, compare=False, repr=False)
    navigation: Navigation | None = field(default=None, compare=False, repr=False)

    #: Outputs the autopilots control (depth and heading of O).
    controlled = ("z", "psi")
    #: No kinematic cascade.
    dynamics = None
    #: ``controller.type`` of this kind, for messages.
    CONTROLLER_TYPE: ClassVar[str] = ""

    def __post_init__(self):
        if not isinstance(self.simulation, SimulationSettings):
            raise ConfigError("simulation", f"expected SimulationSettings, got {type(self.simulation).__name__}")
        if self.simulation.attitude != "euler":
            raise ConfigError("simulation.attitude", 'the fin-steered vehicles run in Euler angles: "euler"')
        self._check_controller()
        if not isinstance(self.current, Current):
            raise ConfigError("current", f"expected a current (ConstantCurrent, ExpressionCurrent), got "
                              f"{type(self.current).__name__}")
        for name in ("name", "description"):
            if not isinstance(getattr(self, name), str):
                raise ConfigError(name, f"expected a string, got {getattr(self, name)!r}")
        if not isinstance(self.velocity_over_ground, bool):
            raise ConfigError("initial.ground_velocity", f"velocity_over_ground: expected true or false, got "
                              f"{self.velocity_over_ground!r}")
        pose = vector(self.initial_pose, 6, "initial.position")
        if abs(pose[4]) >= math.radians(89.9):
            raise ConfigError("initial.attitude[1]", "theta must be within +-89.9 deg (J2 is singular at +-90 deg)")
        object.__setattr__(self, "initial_pose", pose)
        velocity_key = "initial.ground_velocity" if self.velocity_over_ground else "initial.velocity"
        object.__setattr__(self, "initial_velocity", velocity6(self.initial_velocity, velocity_key))
        actuators = vector(self.initial_actuators, 3, "initial.actuators")
        if self.vehicle not in VEHICLES:
            raise ConfigError("vehicle.dynamics.model", f"controller.type = {self.CONTROLLER_TYPE!r} flies "
                              f"{', '.join(VEHICLES)}, got {self.vehicle!r}")
        limits = self.model().limits.tolist()  # the vehicle's own (this also checks current_axes)
        for i, (value, limit) in enumerate(zip(actuators, limits)):
            if abs(value) > limit * (1 + 1e-12):
                raise ConfigError(f"initial.actuators[{i}]", f"beyond the limit {limit:.6g} (rudder and stern planes "
                                  f"in rad, propeller in rpm), got {value:g}")
        object.__setattr__(self, "initial_actuators", actuators)
        check_below_surface(self.current, pose[2], "initial.position[2]", "the vehicle starts")
        if self.navigation is not None:
            check_autopilot(self.navigation, getattr(self.controller, "rate", None))

    def estimated(self, loop: Any) -> Any:
        """The loop ``loop`` itself, or with ``[navigation] estimator = "eskf"`` its sampled stage on the estimate
        (:func:`auvtrack.navigation.in_loop.navigated`)."""
        if self.navigation is None or not self.navigation.estimated:
            return loop
        from auvtrack.navigation.in_loop import navigated

        return navigated(loop, self.navigation, self.simulation.sample)

    def _check_controller(self) -> None:
        """Refuse a controller of the wrong kind (each kind's own)."""

    def closed_loop(self):
        """The plant under the kind's stage (each kind's own)."""
        raise NotImplementedError

    def summary_settings(self, max_step: float) -> dict:
        """The settings ``summary.json`` records (each kind's own, from :meth:`common_settings`)."""
        raise NotImplementedError

    def model(self):
        """Fossen's REMUS 100 with this scenario's current convention."""
        from auvtrack.vehicles import fin_kit, get

        kit = fin_kit(get(self.vehicle).model)
        try:
            return kit.model(current_axes=self.current_axes)
        except ConfigError as exc:
            raise ConfigError(f"vehicle.dynamics.{exc.key}", exc.message) from None

    def plant(self):
        """The 15-state REMUS 100 plant in this scenario's current, started at the initial velocity and actuators."""
        from auvtrack.vehicles import fin_kit

        model = self.model()
        nu = list(self.initial_velocity)
        if not self.velocity_over_ground:  # nu = nu_r + nu_c, the current in body axes at the initial pose
            nu_c1, _ = model.current_velocity(self.initial_pose, nu, water_at(self.current, 0.0, self.initial_pose))
            nu = [v + c for v, c in zip(nu, nu_c1.tolist() + [0.0] * 3)]
        return fin_kit(model).plant(model, self.current, nu, self.initial_actuators)

    def with_simulation(self, **overrides: Any):
        """A copy with some simulation settings replaced (None values are ignored)."""
        changes = {k: v for k, v in overrides.items() if v is not None}
        return replace(self, simulation=replace(self.simulation, **changes))

    def default_max_step(self) -> float:
        """The largest step when ``simulation.max_step`` is unset: none (the solver chooses), s."""
        return math.inf

    def common_settings(self, max_step: float, method: str) -> dict:
        """The settings every kind's ``summary.json`` records (its controller added by the kind)."""
        sim = self.simulation
        return {
            "description": self.description,
            "vehicle": self.vehicle,
            "current_axes": self.current_axes,
            "controlled": list(self.controlled),
            "control_point": [0.0, 0.0, 0.0],
            "current_inertial": self.current.describe(),
            "initial_pose": list(self.initial_pose),
            "initial_velocity": list(self.initial_velocity),
            "initial_velocity_frame": "over ground" if self.velocity_over_ground else "relative to the water",
            "initial_actuators": list(self.initial_actuators),
            "document": self.document,
            "simulation": {"t_final": sim.t_final, "rtol": sim.rtol, "atol": sim.atol, "sample": sim.sample,
                           "method": method, "max_steps": sim.max_steps, "max_step": max_step,
                           "max_wall_time": sim.max_wall_time},
            **({"navigation": self.navigation.describe()} if self.navigation is not None else {}),
        }

    def vehicle_line(self) -> str:
        """The vehicle's line of ``auvtrack check``: fin and propeller limits, current convention."""
        model = self.model()
        fin, rpm = math.degrees(float(model.limits[0])), float(model.limits[2])
        return (f"vehicle: {self.vehicle} (fins +-{fin:g} deg, time constant 0.1 s; propeller <= {rpm:g} rpm, 1 s), "
                f"current in body axes: {self.current_axes!r}")


def read_fin_document(document: dict, kind: str, why_no_reference: str, tables: tuple[str, ...] = ()) \
        -> tuple[Table, dict]:
    """Read the shared tables of a fin-vehicle document: ``(the [controller] Table, the FinScenario keywords)``.

    ``tables`` are the kind's own top-level tables (``"guidance"``), which the caller reads; the
    keywords lack ``name``, ``controller`` and ``document``.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    not_here = f"not used with controller.type = {kind!r}"
    top = Table(document, "")
    top.used.update(TOP_KEYS + tables)
    top.finish()
    if "reference" in document:
        raise ConfigError("reference", f"{not_here} ({why_no_reference}; remove the table)")
    description = top.string("description", "")
    veh = top.table("vehicle", required=True)
    dyn = veh.table("dynamics", required=True)
    vehicle = dyn.string("model", choices=VEHICLES)
    current_axes = dyn.string("current_axes", "yaw", choices=("yaw", "full"))
    dyn.finish({k: f"{not_here} (it flies the built-in {vehicle} with its published numbers)" for k in NUMBER_KEYS})
    veh.finish({k: f"{not_here} (the autopilot controls the hull centre's depth and heading through the "
                   "vehicle's own fins and propeller)"
                for k in ("control_point", "controlled", "actuated", "thrusters", "thruster")})
    controller = top.table("controller", required=True)
    cur = top.table("current")
    current = read_current(cur, {}, run_length(document), read_waves(top.table("waves")))
    cur.finish()
    ini = top.table("initial")
    pose = ini.vector("position", 3, [0.0, 0.0, 0.0]) + ini.vector("attitude", 3, [0.0, 0.0, 0.0])
    if ini.has("velocity") and ini.has("ground_velocity"):
        raise ConfigError("initial.ground_velocity", "give velocity (relative to the water) or ground_velocity "
                          "(over ground), not both")
    over_ground = ini.has("ground_velocity")
    velocity = ini.vector("ground_velocity" if over_ground else "velocity", 6, [0.0] * 6)
    actuators = ini.vector("actuators", 3, [0.0, 0.0, 0.0])
    ini.finish()
    simulation = read_simulation(top.table("simulation"), SIMULATION_DEFAULTS)
    return controller, dict(description=description, current=current, initial_pose=pose, initial_velocity=velocity,
                            simulation=simulation, velocity_over_ground=over_ground, initial_actuators=actuators,
                            current_axes=current_axes, vehicle=vehicle, navigation=Navigation.from_document(document))
