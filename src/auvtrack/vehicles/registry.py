"""Built-in vehicles by name: a model and its thrusters, for ``model = "..."`` in scenario files.

>>> from auvtrack import vehicles
>>> vehicles.names()
('bluerov2-heavy', 'four-thruster-auv', 'remus100', 'six-thruster-auv')
>>> v = vehicles.get("four-thruster-auv")
>>> len(v.thrusters), v.model.origin.split(";")[0]
(4, 'the centre of the hull (CO)')
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.kinematics.thrusters import PRESETS, Thruster
from auvtrack.vehicles import bluerov2
from auvtrack.vehicles.model import VehicleModel
from auvtrack.vehicles.remus.model import Remus100
from auvtrack.vehicles.spheroid import remus100_hull

__all__ = ["Vehicle", "get", "names", "fin_kit", "fin_actuators"]


@dataclass(frozen=True)
class Vehicle:
    """A built-in vehicle.

    Attributes
    ----------
    name : str
    model : VehicleModel or Remus100
        Its 6-DOF model (``model.origin`` says where O is).
    thrusters : tuple of Thruster
        Positions from the same O, body axes, with their limits; empty for a
        vehicle steered by fins.
    description : str
        One line for listings.
    actuated : tuple of str
        For a vehicle without thrusters: the velocities its actuators make (u, q, r for fins and a propeller).
    """

    name: str
    model: VehicleModel | Remus100
    thrusters: tuple[Thruster, ...]
    description: str
    actuated: tuple[str, ...] = ()


def _bluerov2() -> Vehicle:
    return Vehicle("bluerov2-heavy", bluerov2.model(), bluerov2.thrusters(),
                   "BlueROV2 Heavy (von Benzon et al. 2022): eight T200 thrusters (+-30.4 N), fully actuated")


def _remus100() -> Vehicle:
    return Vehicle("remus100", Remus100(current_axes="full"), (),
                   "REMUS 100 (Fossen 2021, section 8.4.2): propeller (1525 rpm), rudder and stern planes (15 deg); "
                   "actuates u, q, r", ("u", "q", "r"))


def _lecture(name: str, preset: str, what: str) -> Callable[[], Vehicle]:
    def build() -> Vehicle:
        thrusters = PRESETS[preset]
        return Vehicle(name, remus100_hull(len(thrusters), name), thrusters,
                       f"the lecture's {what} on the REMUS 100 spheroid hull (1.6 m, 31 kg), thrusters 25 N ahead, "
                       "20 N astern")
    return build


_BUILDERS: dict[str, Callable[[], Vehicle]] = {
    "bluerov2-heavy": _bluerov2,
    "four-thruster-auv": _lecture("four-thruster-auv", "four-thruster",
                                  "Figure 6 AUV: four thrusters along x (u, q, r)"),
    "remus100": _remus100,
    "six-thruster-auv": _lecture("six-thruster-auv", "six-thruster",
                                 "Figure 5 AUV: six thrusters (u, w, p, q, r)"),
}


def names() -> tuple[str, ...]:
    """Names of the built-in vehicles, sorted."""
    return tuple(sorted(_BUILDERS))


def get(name: str) -> Vehicle:
    """The built-in vehicle ``name`` (a new object each call).

    Raises
    ------
    ConfigError
        Key ``"model"`` when the name is unknown; the message lists the names.
    """
    if name not in _BUILDERS:
        raise ConfigError("model", f"unknown vehicle {name!r}; built-in: {', '.join(names())}")
    return _BUILDERS[name]()


def fin_kit(vehicle_model: Any):
    """The kit of a vehicle steered by fins (its model, plant, stages and checks), or None for any other model.

    Generic code (scenario readers, ``check``) reaches a fin vehicle's own modules only through this,
    so it never names a particular vehicle. Today's only kit is :mod:`auvtrack.vehicles.remus`.
    """
    from auvtrack.vehicles import remus

    return remus if remus.owns(vehicle_model) else None


#: The actuators a fin vehicle's saved run has, in the order of its model's ``limits`` and ``time_constants``.
FIN_ACTUATORS = ("delta_r", "delta_s", "n_rpm")


@functools.cache
def fin_actuators(name: str = "") -> tuple[dict[str, float], dict[str, float]] | None:
    """``(limits, lags)`` of the built-in fin vehicle ``name`` (rad, rpm; s), from its own model; None if none is.

    ``""`` gives the first built-in fin vehicle's: the stand-in for a saved run that names none.
    """
    candidates = [name] if name else list(names())
    for candidate in candidates:
        if candidate not in _BUILDERS:
            continue
        model = get(candidate).model
        if hasattr(model, "limits") and hasattr(model, "time_constants"):
            return (dict(zip(FIN_ACTUATORS, (float(v) for v in model.limits))),
                    dict(zip(FIN_ACTUATORS, (float(v) for v in model.time_constants))))
    return None
