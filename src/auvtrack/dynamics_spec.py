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

Without ``[vehicle.dynamics]`` these keys are refused and the scenario stays
kinematic, unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import ConfigError
from .schema import Table

__all__ = ["Dynamics", "read_dynamics", "dynamic_loop", "CONTROLLER_KEYS", "MODEL_FACTORS"]

#: Keys of [controller] that only a dynamic scenario reads.
CONTROLLER_KEYS = ("velocity_gain", "rate", "model")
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

    def controller_model(self):
        """The model the velocity law uses: the plant's, scaled by :attr:`model_factors`."""
        if all(v == 1.0 for v in self.model_factors.values()):
            return self.model
        return self.model.scaled(**self.model_factors)

    def plant(self, current):
        """The 12-state :class:`~auvtrack.dynamic_plant.DynamicPlant` (plus lagged thrusters) in the current."""
        from .dynamic_plant import DynamicPlant

        return DynamicPlant(self.model, current, self.thrusters or None, self.initial_velocity)

    def stages(self, law) -> list:
        """Velocity control then allocation (or tau directly, without thrusters)."""
        from .allocation import Allocator
        from .dynamic_control import AllocationStage, ForceStage, VelocityStage
        from .thrusters import configuration_matrix

        if self.thrusters:
            config = configuration_matrix(self.thrusters)
            return [VelocityStage(law, self.controller_model(), self.velocity_gain, config),
                    AllocationStage(Allocator.from_thrusters(self.thrusters))]
        basis = np.eye(6)[:, list(law.actuation.actuated)]
        return [VelocityStage(law, self.controller_model(), self.velocity_gain, basis), ForceStage()]

    def describe(self) -> dict:
        """For the summary's settings."""
        return {"vehicle": self.vehicle or self.model.name, "velocity_gain": list(self.velocity_gain),
                "controller_model": dict(self.model_factors), "rate_hz": self.rate,
                "initial_velocity": list(self.initial_velocity), "thrusters": len(self.thrusters)}


def dynamic_loop(law, plant, stages, rate: float | None = None):
    """The closed loop of a dynamic scenario: continuous, or sampled at ``rate`` Hz (:mod:`.dynamic_loop`)."""
    from .dynamic_loop import DynamicLoop, SampledLoop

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
    from .vehicles import dynamics_from_table, get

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
    factors_table = ctl.table("model")
    factors = {k: factors_table.number(k, positive=True) for k in MODEL_FACTORS if factors_table.has(k)}
    factors_table.finish()
    velocity = ini.vector("velocity", 6, [0.0] * 6)
    return Dynamics(model, tuple(thrusters), tuple(float(g) for g in gains), factors, rate, tuple(velocity), name)
