"""Vehicle dynamics: Fossen's 6-DOF rigid body with hydrodynamics, thrusters and the vehicles.

Every model here states where its body origin O is. Velocities ``nu`` are those
of O in body axes; ``nu_r = nu - nu_c`` is relative to the water (dynamics.md).
"""
from .remus100 import remus100  # noqa: F401  (the function; the module stays importable by its full name)
