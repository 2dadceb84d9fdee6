"""The dynamic half of a scenario: vehicle model, thrusters, velocity-loop settings, and their parts.

A scenario with a ``[vehicle.dynamics]`` table runs the full cascade::

    kinematic law (eq. 37-38) -> VelocityStage (D1-D3) -> AllocationStage -> DynamicPlant

Its keys (docs/scenarios.md):

- ``[vehicle.dynamics]``: a built-in ``model = "..."`` or the numbers
  (:func:`auvtrack.vehicles.dynamics_from_table`). With a built-in model and no
  ``thrusters``/``[[vehicle.thruster]]``/``actuated`` in ``[vehicle]``, the
  vehicle's own thrusters are used.
- ``[controller]``: ``velocity_gain`` (K_v, 1/s: one number or one per actuated
  velocity, default 1), ``rate`` (Hz: a sampled controller with zero-order hold;
  continuous when absent), ``[controller.model]`` scale factors ``mass``,
  ``added_mass``, ``damping``, ``buoyancy`` of the controller's model relative
  to the plant's (default 1: the model is known).
- ``[initial] velocity``: nu_r at t = 0 (6 numbers, body axes, m/s and rad/s).
- For a vehicle steered by fins (``model = "remus100"``): ``[vehicle.dynamics] current_axes``
  ("full" or "yaw"), ``[initial] actuators`` (rudder rad, stern planes rad, propeller rpm at
  t = 0; default: the controller's first command), ``[controller] actuator_lead`` (3 time
  constants, s: command through the actuator lags, :mod:`auvtrack.vehicles.remus.cascade`).

Without ``[vehicle.dynamics]`` these keys are refused and the scenario stays
kinematic, unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.ocean.at_vehicle import water_at
from auvtrack.rules import (
    BUOYANCY_RATIO,
    GAIN,
    MODEL_FACTOR,
    SHORTEST_LAG,
    is_number,
    number,
    vector,
    velocity6,
    within,
)
from auvtrack.scenario.schema import Table, suggest

__all__ = ["Dynamics", "read_dynamics", "dynamic_loop", "actuator_limits", "check_rate", "lowest_stable_rate",
           "CONTROLLER_KEYS", "MODEL_FACTORS"]

#: Keys of [controller] that only a dynamic scenario reads.
CONTROLLER_KEYS = ("velocity_gain", "rate", "model", "actuator_lead")
#: Scale factors of [controller.model] and what each multiplies (``VehicleModel.scaled``).
MODEL_FACTORS = {
    "mass": "the rigid-body mass and inertia (so the weight too)",
    "added_mass": "the added-mass matrix M_A",
    "damping": "the linear and quadratic damping",
    "buoyancy": "the buoyancy B",
}


@dataclass(frozen=True)
class Dynamics:
    """What a dynamic scenario adds to a kinematic one.

    Attributes
    ----------
    model : VehicleModel or a fin vehicle's model
        The plant's model (the truth), about the body origin O.
    thrusters : tuple of Thruster
        The thrusters, in the order of B's columns; empty for a vehicle steered by fins, or with
        ``ideal``.
    velocity_gain : tuple of float
        K_v, 1/s, one per actuated velocity (or one for all), each > 0.
    model_factors : dict of str to float
        Scale factors of the controller's model (:data:`MODEL_FACTORS`), each > 0.
    rate : float or None
        Controller rate, Hz; None: continuous. Above ``max(velocity_gain) / 2`` (:func:`lowest_stable_rate`;
        a :class:`~auvtrack.scenario.kinematic.Scenario` asks ``(max(gain) + max(velocity_gain)) / 2``).
    initial_velocity : tuple of 6 float
        nu_r at t = 0, body axes.
    vehicle : str
        Built-in vehicle name, or "" for numbers given in the file.
    initial_actuators : tuple of 3 float or None
        A fin vehicle's actuators at t = 0 (rad, rad, rpm), within their limits; None: the first command.
    lead : tuple of 3 float or None
        A fin vehicle's actuator lead, s, each > 0 and at most the actuator's own time constant.
    ideal : bool
        True: an ideal vehicle without thrusters that makes tau on its actuated velocities directly
        (a file: ``[vehicle] actuated`` and no thrusters). Must be said: no thrusters is not a default.

    Raises
    ------
    ConfigError
        However it is built (read from a file, constructed, or copied with :func:`dataclasses.replace`),
        naming the scenario file's dotted key (``controller.rate``, ``initial.velocity[2]``).
    """

    model: Any
    thrusters: tuple = ()
    velocity_gain: tuple[float, ...] = (1.0,)
    model_factors: dict = field(default_factory=dict)
    rate: float | None = None
    initial_velocity: tuple[float, ...] = (0.0,) * 6
    vehicle: str = ""
    initial_actuators: tuple[float, ...] | None = None
    lead: tuple[float, ...] | None = None
    ideal: bool = False

    def __post_init__(self):
        from auvtrack.kinematics.thrusters import Thruster
        from auvtrack.vehicles import fin_kit, names
        from auvtrack.vehicles.model import VehicleModel

        fins = fin_kit(self.model) is not None
        if not fins and not isinstance(self.model, VehicleModel):
            raise ConfigError("vehicle.dynamics", "expected a vehicle model (a VehicleModel, or a built-in "
                              f"vehicle's model), got {type(self.model).__name__}")
        if not isinstance(self.vehicle, str) or (self.vehicle and self.vehicle not in names()):
            raise ConfigError("vehicle.dynamics.model", f"unknown vehicle {self.vehicle!r}; built-in: "
                              f"{', '.join(names())}")
        if not isinstance(self.ideal, bool):
            raise ConfigError("vehicle.actuated", f"ideal: expected true or false, got {self.ideal!r}")
        thrusters = tuple(self.thrusters) if isinstance(self.thrusters, (tuple, list)) else None
        if thrusters is None or not all(isinstance(th, Thruster) for th in thrusters):
            raise ConfigError("vehicle.thruster", f"expected a tuple of Thruster, got {self.thrusters!r}")
        object.__setattr__(self, "thrusters", thrusters)
        if fins and (thrusters or self.ideal):
            raise ConfigError("vehicle.thruster", "a vehicle steered by fins has no thrusters and is not ideal")
        if not fins and bool(thrusters) == self.ideal:
            raise ConfigError("vehicle.thruster", "thrusters and an ideal vehicle together (leave the thrusters "
                              "out, or ideal = False)" if thrusters else "no thrusters: give them, or say ideal = "
                              "True for a vehicle that makes tau on its actuated velocities directly (a file: "
                              "[vehicle] actuated without thrusters)")
        object.__setattr__(self, "velocity_gain", _gains(self.velocity_gain))
        object.__setattr__(self, "model_factors", _factors(self.model_factors, fins))
        object.__setattr__(self, "rate", _rate(self.rate, max(self.velocity_gain), "K_v"))
        object.__setattr__(self, "initial_velocity", velocity6(self.initial_velocity, "initial.velocity"))
        if not fins:
            _check_buoyancy(self.model)
        for key, value in (("initial.actuators", self.initial_actuators), ("controller.actuator_lead", self.lead)):
            if value is not None and not fins:
                raise ConfigError(key, "only for a vehicle steered by fins (such as model = 'remus100')")
        if self.initial_actuators is not None:
            actuators = vector(self.initial_actuators, 3, "initial.actuators")
            for i, (value, limit) in enumerate(zip(actuators, actuator_limits(self.model).values())):
                if abs(value) > limit * (1 + 1e-12):
                    raise ConfigError(f"initial.actuators[{i}]", f"beyond the limit {limit:.6g} (rudder and stern "
                                      f"planes in rad, propeller in rpm), got {value:g}")
            object.__setattr__(self, "initial_actuators", actuators)
        if self.lead is not None:
            lead = vector(self.lead, 3, "controller.actuator_lead")
            lags = [float(v) for v in self.model.time_constants]
            if not all(min(SHORTEST_LAG, lag) <= value <= lag * (1 + 1e-12) for value, lag in zip(lead, lags)):
                raise ConfigError("controller.actuator_lead", f"expected 3 time constants, each > 0 (at "
                                  f"least {SHORTEST_LAG:g} s: a shorter one only makes the run stiff) and at most the "
                                  f"actuator's own ({', '.join(f'{v:g}' for v in lags)} s: lead = T is the plain "
                                  f"command, a longer one only slows the actuator), got {list(lead)}")
            object.__setattr__(self, "lead", lead)

    @property
    def fins(self) -> bool:
        """True for a vehicle steered by fins and a propeller (the REMUS 100), not thrusters."""
        return hasattr(self.model, "actuator_rates")

    def controller_model(self):
        """The model the velocity law uses: the plant's, scaled by :attr:`model_factors`."""
        if all(v == 1.0 for v in self.model_factors.values()):
            return self.model
        return self.model.scaled(**self.model_factors)

    def plant(self, current, pose=(0.0,) * 6):
        """The plant in the current: the 12-state :class:`~auvtrack.dynamics.plant.DynamicPlant` (plus lagged
        thrusters), or the 15-state :class:`~auvtrack.vehicles.remus.plant.Remus100Plant` started at the pose
        ``pose`` (6,) with nu_r = :attr:`initial_velocity` (and the actuators at :attr:`initial_actuators`,
        zero if None: :meth:`loop` sets the controller's first command)."""
        if self.fins:
            from auvtrack.vehicles import fin_kit

            nu_c1, _ = self.model.current_velocity(pose, self.initial_velocity, water_at(current, 0.0, pose))
            nu = [v + c for v, c in zip(self.initial_velocity, nu_c1.tolist() + [0.0] * 3)]
            return fin_kit(self.model).plant(self.model, current, nu, self.initial_actuators or (0.0, 0.0, 0.0))
        from auvtrack.dynamics.plant import DynamicPlant

        return DynamicPlant(self.model, current, self.thrusters or None, self.initial_velocity)

    def loop(self, law, current, pose):
        """The closed loop of law, plant and stages (:func:`dynamic_loop`).

        A fin vehicle without ``[initial] actuators`` starts with its actuators
        where the controller first commands them (at t = 0 on the initial
        state), as a vehicle already under way would be.
        """
        plant = self.plant(current, pose)
        loop = dynamic_loop(law, plant, self.stages(law, plant), self.rate)
        if self.fins and self.initial_actuators is None:
            plant.initial_actuators = tuple(float(v) for v in loop.control(0.0, loop.initial_state(pose)))
        return loop

    def stages(self, law, plant=None) -> list:
        """Velocity control then allocation (or tau directly, without thrusters); ``plant`` for a fin vehicle."""
        from auvtrack.dynamics.allocation import Allocator
        from auvtrack.dynamics.stages import AllocationStage, ForceStage, VelocityStage
        from auvtrack.kinematics.thrusters import configuration_matrix

        if self.fins:
            from auvtrack.vehicles import fin_kit

            plant = plant or self.plant(law.current)
            return fin_kit(self.model).stages(law, self.model, self.velocity_gain, plant, self.lead)
        from auvtrack.checks.steering import check_steering

        controller = self.controller_model()
        config = configuration_matrix(self.thrusters) if self.thrusters else None
        check_steering(law.actuation, self.model, controller, config, factors=self.model_factors)
        if config is not None:
            return [VelocityStage(law, controller, self.velocity_gain, config),
                    AllocationStage(Allocator.from_thrusters(self.thrusters))]
        basis = np.eye(6)[:, list(law.actuation.actuated)]
        return [VelocityStage(law, controller, self.velocity_gain, basis), ForceStage()]

    def describe(self) -> dict:
        """For the summary's settings."""
        out = {"vehicle": self.vehicle or self.model.name, "velocity_gain": list(self.velocity_gain),
               "controller_model": dict(self.model_factors), "rate_hz": self.rate,
               "initial_velocity": list(self.initial_velocity), "thrusters": len(self.thrusters),
               "ideal": self.ideal}
        if self.fins:
            out.update(actuator_limits=actuator_limits(self.model), current_axes=self.model.current_axes,
                       actuator_lead_s=list(self.lead) if self.lead else None)
        return out


def _check_buoyancy(model) -> None:
    """Refuse a plant whose buoyancy is no hull's: B/W outside :data:`auvtrack.rules.BUOYANCY_RATIO`.

    Checked on the plant, not in :class:`~auvtrack.vehicles.model.VehicleModel`: a controller's model
    scaled by ``[controller.model] mass`` is wrong on purpose, its W far from B.
    """
    ratio, bound = model.buoyancy / model.weight, BUOYANCY_RATIO
    if not bound.low <= ratio <= bound.high:
        key = "vehicle.dynamics." + ("volume" if getattr(model, "volume", None) is not None else "buoyancy")
        raise ConfigError(key, f"B/W = {ratio:.4g} (B = {model.buoyancy:.4g} N, W = {model.weight:.4g} N) is outside "
                          f"{bound.low:g} to {bound.high:g}: {bound.why}")


def lowest_stable_rate(gain: float) -> float:
    """The rate, Hz, at and below which a loop held between samples diverges: ``gain / 2``.

    ``gain`` is ``K_v`` for the velocity loop alone, ``Lambda + K_v`` for the cascade. Continuous, the
    velocity error decays as ``dz/dt = -K_v z``; with the output held for ``h = 1 / rate`` it is multiplied
    by ``1 - K_v h`` each sample, which shrinks only while ``K_v h < 2``. Under it the kinematic law's
    error (``de/dt = -Lambda e`` once the velocity follows) and the velocity error evolve by the one-sample
    map ``[[1 - h^2 K L / 2, h - h^2 (L + K) / 2], [-h K L, 1 - h (L + K)]]`` (L = Lambda, K = K_v; E's
    error and its rate, the computed torque held), whose eigenvalues stay inside the unit circle
    (Jury: ``1 + trace + det = 4 - 2 h (L + K) > 0``, the other conditions then hold) exactly while
    ``(Lambda + K_v) h < 2``.
    """
    return gain / 2.0


def check_rate(rate: float, gain: float, what: str, t_final: float | None = None) -> None:
    """Refuse a controller rate the run cannot resolve: a hold longer than the run, or an unstable hold.

    Parameters
    ----------
    rate : float
        ``controller.rate``, Hz (finite, > 0).
    gain : float
        The rate of the loop the held output closes, 1/s (:func:`lowest_stable_rate`).
    what : str
        Its name, for the message ("K_v", "Lambda + K_v").
    t_final : float, optional
        The run's length, s: the hold ``1 / rate`` must be shorter (at least one sample after t = 0).
    """
    if t_final is not None and rate * t_final <= 1.0:
        raise ConfigError("controller.rate", f"{rate:g} Hz holds its first output for {1 / rate:g} s, not shorter "
                          f"than the run (t_final = {t_final:g} s): it must exceed 1 / t_final = {1 / t_final:g} Hz")
    low = lowest_stable_rate(gain)
    if rate <= low:
        raise ConfigError("controller.rate", f"{rate:g} Hz is too slow for {what} = {gain:g} 1/s: with the output "
                          f"held for h = 1/rate, the errors shrink each sample only while ({what}) h < 2, so "
                          f"rate must exceed ({what})/2 = {low:g} Hz")


def _rate(rate, gain: float, what: str) -> float | None:
    if rate is None:
        return None
    value = number(rate, "controller.rate", positive=True)
    check_rate(value, gain, what)
    return value


def _gains(value) -> tuple[float, ...]:
    """K_v: one number or one per actuated velocity, each finite and > 0."""
    if is_number(value):
        return (within(number(value, "controller.velocity_gain", positive=True), "controller.velocity_gain", GAIN),)
    items = list(value) if isinstance(value, (list, tuple)) else None
    if not items:
        raise ConfigError("controller.velocity_gain", f"expected a number or a list of numbers (1/s), got {value!r}")
    if len(items) > 6:
        raise ConfigError("controller.velocity_gain", f"expected one number or one per actuated velocity (at most "
                          f"6), got {len(items)}")
    key = "controller.velocity_gain" if len(items) == 1 else "controller.velocity_gain[{}]"
    return tuple(within(number(g, key.format(i), positive=True), key.format(i), GAIN) for i, g in enumerate(items))


def _factors(value, fins: bool) -> dict[str, float]:
    """The controller model's scale factors: known names, each finite and > 0; none for a fin vehicle."""
    if not isinstance(value, Mapping):
        raise ConfigError("controller.model", f"expected a table of scale factors, got {value!r}")
    if fins and value:
        raise ConfigError("controller.model", "not available for a vehicle steered by fins (its controller uses "
                          "the published model)")
    out = {}
    for name, factor in value.items():
        if name not in MODEL_FACTORS:
            raise ConfigError(f"controller.model.{name}", f"unknown key{suggest(name, MODEL_FACTORS)} (valid: "
                              f"{', '.join(MODEL_FACTORS)})")
        key = f"controller.model.{name}"
        out[name] = within(number(factor, key, positive=True), key, MODEL_FACTOR)
    return out


def actuator_limits(model) -> dict[str, float]:
    """``{"delta_r": rad, "delta_s": rad, "n_rpm": rpm}``: the limits of a fin vehicle's actuators."""
    return dict(zip(("delta_r", "delta_s", "n_rpm"), (float(v) for v in model.limits)))


def dynamic_loop(law, plant, stages, rate: float | None = None):
    """The closed loop of a dynamic scenario: continuous, or its chain held at ``rate`` Hz."""
    from auvtrack.simulation.loop import ClosedLoop

    return ClosedLoop(law, plant, stages, rate or None)


def read_dynamics(veh: Table, ctl: Table, ini: Table, thrusters: tuple, law_gain: float | None = None
                  ) -> Dynamics | None:
    """The :class:`Dynamics` of a document, or None for a kinematic scenario.

    The tables' values are handed to :class:`Dynamics` as they are; it checks them (one path for a file,
    a constructor call and :func:`dataclasses.replace`).

    Parameters
    ----------
    veh, ctl, ini : Table
        ``[vehicle]``, ``[controller]`` and ``[initial]``.
    thrusters : tuple of Thruster
        Those ``[vehicle]`` gives (a preset or tables); empty if none.
    law_gain : float, optional
        The kinematic law's largest gain Lambda, 1/s: a rate is then judged against ``Lambda + K_v``
        (the cascade's bound) before the spec is built, so that the first refusal states the real bound.

    Raises
    ------
    ConfigError
        Naming the key: a dynamic key in a kinematic scenario, a bad gain, rate or factor.
    """
    if not veh.has("dynamics"):
        for key in CONTROLLER_KEYS:
            if ctl.has(key):
                raise ConfigError(ctl.key(key), "only for a dynamic scenario (add a [vehicle.dynamics] table)")
        if ini.has("velocity"):
            raise ConfigError(ini.key("velocity"), "only for a dynamic scenario (add a [vehicle.dynamics] table)")
        return None
    from auvtrack.vehicles import dynamics_from_table, fin_kit, get

    raw = veh.raw("dynamics")
    if not isinstance(raw, dict):
        raise ConfigError(veh.key("dynamics"), "expected a table [vehicle.dynamics]")
    model = dynamics_from_table(raw, veh.key("dynamics"))
    name = raw.get("model", "")
    fins = fin_kit(model) is not None
    if name and not thrusters and not veh.has("actuated"):
        thrusters = get(name).thrusters
    factors = ctl.table("model")
    factors.finish(expected=MODEL_FACTORS)
    values = {k: factors.raw(k) for k in factors.data}
    velocity = ini.vector("velocity", 6, [0.0] * 6)
    actuators = ini.vector("actuators", 3) if ini.has("actuators") else None
    lead = ctl.vector("actuator_lead", 3) if ctl.has("actuator_lead") else None
    rate = ctl.raw("rate") if ctl.has("rate") else None
    if rate is not None and law_gain is not None:
        gain = law_gain + max(_gains(ctl.raw("velocity_gain", 1.0)))
        check_rate(number(rate, "controller.rate", positive=True), gain, "Lambda + K_v")
    return Dynamics(model, tuple(thrusters), ctl.raw("velocity_gain", 1.0), values, rate, velocity, name,
                    actuators, lead, ideal=not fins and not thrusters)
