"""Vehicle dynamics: Fossen's 6-DOF rigid body with hydrodynamics, thrusters and the vehicles.

Every model here states where its body origin O is (:attr:`VehicleModel.origin`).
Velocities ``nu`` are those of O in body axes; ``nu_r = nu - nu_c`` is relative
to the water (dynamics.md).

- :class:`VehicleModel` (:mod:`.model`): M, C(nu_r), D(nu_r), g(eta), and the
  accelerations the integrator calls.
- :func:`get`, :func:`names`, :class:`Vehicle` (:mod:`.registry`): the built-in
  vehicles ``bluerov2-heavy`` (:mod:`.bluerov2`), ``four-thruster-auv`` and
  ``six-thruster-auv`` (the lecture's Figures 6 and 5 on the REMUS 100 hull,
  :mod:`.spheroid`), each a model and its thrusters.
- :func:`remus100` (:mod:`.remus`): Fossen's REMUS 100 with its fins and propeller; :func:`fin_kit` gives
  generic code what it needs of a vehicle steered by fins without naming it.
- :func:`dynamics_from_table` (:mod:`.config`): a scenario's ``[vehicle.dynamics]``.
"""

from auvtrack.vehicles.config import dynamics_from_table
from auvtrack.vehicles.model import VehicleModel
from auvtrack.vehicles.registry import Vehicle, fin_actuators, fin_kit, get, names
from auvtrack.vehicles.remus.model import remus100

__all__ = ["VehicleModel", "Vehicle", "get", "names", "dynamics_from_table", "fin_kit", "fin_actuators", "remus100"]
