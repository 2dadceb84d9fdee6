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

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.scenario.schema import Table

__all__ = ["Dynamics", "read_dynamics", "dynamic_loop", "actuator_limits", "CONTROLLER_KEYS", "MODEL_FACTORS"]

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
    model : VehicleModel
        The plant's model (the truth), about the body origin O.
    thrusters : tuple of Thruster
        Empty: an ideal vehicle that makes tau on its actuated DOFs directly.
    velocity_gain : tuple of float
        K_v, 1/s, one per actuated velocity (or one for all).
    model_factors : dict of str to float
        Scale factors of the controller's model (:data:`MODEL_FACTORS`).
    rate : float or None
        Controller rate, Hz; None: continuous.
    initial_velocity : tuple of 6 float
        nu_r at t = 0, body axes.
    vehicle : str
        Built-in vehicle name, or "" for numbers given in the file.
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

            nu_c1, _ = self.model.current_velocity(pose, self.initial_velocity, current(0.0))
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
        if self.thrusters:
            config = configuration_matrix(self.thrusters)
            return [VelocityStage(law, self.controller_model(), self.velocity_gain, config),
                    AllocationStage(Allocator.from_thrusters(self.thrusters))]
        basis = np.eye(6)[:, list(law.actuation.actuated)]
        return [VelocityStage(law, self.controller_model(), self.velocity_gain, basis), ForceStage()]

    def describe(self) -> dict:
        """For the summary's settings."""
        out = {"vehicle": self.vehicle or self.model.name, "velocity_gain": list(self.velocity_gain),
               "controller_model": dict(self.model_factors), "rate_hz": self.rate,
               "initial_velocity": list(self.initial_velocity), "thrusters": len(self.thrusters)}
        if self.fins:
            out.update(actuator_limits=actuator_limits(self.model), current_axes=self.model.current_axes,
                       actuator_lead_s=list(self.lead) if self.lead else None)
        return out


def actuator_limits(model) -> dict[str, float]:
    """``{"delta_r": rad, "delta_s": rad, "n_rpm": rpm}``: the limits of a fin vehicle's actuators."""
    return dict(zip(("delta_r", "delta_s", "n_rpm"), (float(v) for v in model.limits)))


def dynamic_loop(law, plant, stages, rate: float | None = None):
    """The closed loop of a dynamic scenario: continuous, or sampled at ``rate`` Hz (:mod:`.dynamic_loop`)."""
    from auvtrack.simulation.dynamic_loop import DynamicLoop, SampledLoop

    return SampledLoop(law, plant, stages, rate) if rate else DynamicLoop(law, plant, stages)


def read_dynamics(veh: Table, ctl: Table, ini: Table, thrusters: tuple) -> Dynamics | None:
    """The :class:`Dynamics` of a document, or None for a kinematic scenario.

    Parameters
    ----------
    veh, ctl, ini : Table
        ``[vehicle]``, ``[controller]`` and ``[initial]``.
    thrusters : tuple of Thruster
        Those ``[vehicle]`` gives (a preset or tables); empty if none.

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
    if name and not thrusters and not veh.has("actuated"):
        thrusters = get(name).thrusters
    gain = ctl.raw("velocity_gain", 1.0)
    gains = gain if isinstance(gain, list) else [gain]
    for i, g in enumerate(gains):
        if not isinstance(g, (int, float)) or isinstance(g, bool) or not math.isfinite(g) or g <= 0:
            where = ctl.key("velocity_gain") + (f"[{i}]" if isinstance(gain, list) else "")
            raise ConfigError(where, f"each gain must be a finite number > 0, got {g!r}")
    rate = ctl.number("rate", positive=True) if ctl.has("rate") else None
    fins = fin_kit(model) is not None
    if fins and ctl.has("model"):
        raise ConfigError(ctl.key("model"), f"not available for model = {name!r} (its controller uses the "
                          "published model)")
    factors_table = ctl.table("model")
    factors = {k: factors_table.number(k, positive=True) for k in MODEL_FACTORS if factors_table.has(k)}
    factors_table.finish()
    velocity = ini.vector("velocity", 6, [0.0] * 6)
    actuators = lead = None
    for table, key in ((ini, "actuators"), (ctl, "actuator_lead")):
        if table.has(key) and not fins:
            raise ConfigError(table.key(key), "only for a vehicle steered by fins (such as model = 'remus100')")
    if fins:
        actuators = ini.vector("actuators", 3) if ini.has("actuators") else None
        if actuators is not None:
            for i, (value, limit) in enumerate(zip(actuators, actuator_limits(model).values())):
                if abs(value) > limit:
                    raise ConfigError(f"{ini.key('actuators')}[{i}]", f"beyond the limit {limit:g} "
                                      f"(rudder and stern planes in rad, propeller in rpm), got {value:g}")
        lead = ctl.vector("actuator_lead", 3) if ctl.has("actuator_lead") else None
        if lead is not None and not all(v > 0 for v in lead):
            raise ConfigError(ctl.key("actuator_lead"), f"expected 3 time constants > 0 (s), got {list(lead)}")
    return Dynamics(model, tuple(thrusters), tuple(float(g) for g in gains), factors, rate, tuple(velocity), name,
                    None if actuators is None else tuple(actuators), None if lead is None else tuple(lead))
