"""The REMUS 100: Fossen's published model, its fins and propeller, their allocation, plant and cascade.

This package is the REMUS 100's kit: what generic code (the scenario readers, ``check``) asks of a
vehicle steered by fins, reached through :func:`auvtrack.vehicles.fin_kit` so that no generic module
names the vehicle.

- :mod:`.model` (Fossen 2021, section 8.4.2), :mod:`.fins`, :mod:`.propeller`;
- :mod:`.allocation`: surge force, pitch and yaw moments to propeller and fins;
- :mod:`.plant`: the 15-state plant with actuator lags; :mod:`.cascade`: computed torque through the fins;
- :mod:`.fin_check`: the moments a reference needs against the fins' authority (``auvtrack check``);
- :mod:`.runs`, :mod:`.compare`: PythonVehicleSimulator's published run, and the two philosophies side by side.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from auvtrack.vehicles.remus.cascade import FinAllocationStage, FinVelocityStage
from auvtrack.vehicles.remus.fin_check import fin_report
from auvtrack.vehicles.remus.model import Remus100, remus100
from auvtrack.vehicles.remus.plant import Remus100Plant

__all__ = ["Remus100", "remus100", "model", "plant", "stages", "fin_report", "owns"]


def owns(vehicle_model: Any) -> bool:
    """Whether ``vehicle_model`` is this kit's (a :class:`Remus100`)."""
    return isinstance(vehicle_model, Remus100)


def model(current_axes: str = "yaw") -> Remus100:
    """Fossen's REMUS 100 with the current turned into body axes by the heading (``"yaw"``) or J1^T (``"full"``)."""
    return Remus100(current_axes=current_axes)


def plant(vehicle_model: Remus100, current, nu: Sequence[float], actuators: Sequence[float]) -> Remus100Plant:
    """The 15-state plant: pose, velocity over ground ``nu`` (6,) body axes, and the lagged actuators (3,)."""
    return Remus100Plant(vehicle_model, current, nu, actuators)


def stages(law, vehicle_model: Remus100, velocity_gain: Sequence[float], plant: Remus100Plant,
           lead: Sequence[float] | None) -> list:
    """Computed torque through the fins, then the allocation to propeller and fins (with its actuator lead)."""
    return [FinVelocityStage(law, vehicle_model, velocity_gain, plant), FinAllocationStage(vehicle_model, plant, lead)]
