"""The REMUS 100 hull as a prolate spheroid: mass, inertia, added mass (Lamb), ROV-style damping.

Fossen (2021, section 8.4.2) and PythonVehicleSimulator model the REMUS 100 as
a spheroid of length L = 1.6 m and diameter d = 0.19 m (semi-axes a = L/2,
b = d/2) that displaces its own weight. The body origin O is the centre of the
hull, CO; the CG is 2 cm below it and the centre of buoyancy at O.

- m = 4/3 pi rho a b^2 (31.03 kg at rho = 1026), W = B = m g.
- Inertia at the CG: I_x = 2/5 m b^2, I_y = I_z = 1/5 m (a^2 + b^2).
- Added mass about CO from Lamb's k-factors (:func:`~auvtrack.vehicles.hull.spheroid_k_factors`):
  M_A = diag(m k1, m k2, m k2, 0.3 I_x, k' I_y, k' I_y).
- Linear damping from Fossen's time constants and damping ratios:
  diag(M11/20, M22/20, M33/20, 2 0.3 w_roll M44, 2 0.8 w_pitch M55, M66/1)
  with w_roll = sqrt(W z_g / M44), w_pitch = sqrt(W z_g / M55); kept constant
  (the published model fades D11, D22 with exp(-3 U_r) and replaces them by
  lift, drag and cross-flow terms; a thruster-driven hull has no fins, so it
  gets the quadratic drag below instead).
- Quadratic damping, ROV-style (diagonal), from the published drag data:
  surge 1/2 rho Cd pi b^2 with Cd = 0.42 (Allen et al. 2000, as in Fossen's
  CD_0); sway and heave by strip theory over the spheroid's outline,
  1/2 rho Cd_2D (pi a b), and yaw and pitch 1/2 rho Cd_2D (8/15) b a^4 (the
  strip integral of the local diameter 2 b sqrt(1 - x^2/a^2) times |x|^3),
  with Cd_2D = 1.198 from Hoerner's curve at B/2T = 0.5 (the value Fossen's
  code interpolates); roll: the thruster pods, each a 0.1 m x 0.08 m side area
  with Cd = 1 at 0.15 m from the axis, 1/2 rho Cd A r^3 per pod.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from auvtrack.vehicles.hull import hoerner_cross_flow_coefficient, spheroid_k_factors
from auvtrack.vehicles.model import VehicleModel

__all__ = ["spheroid_added_mass", "remus100_hull", "LENGTH", "DIAMETER", "RHO", "GRAVITY"]

LENGTH, DIAMETER, RHO, GRAVITY = 1.6, 0.19, 1026.0, 9.81
R_G = (0.0, 0.0, 0.02)
AXIAL_CD = 0.42
CROSSFLOW_CD = hoerner_cross_flow_coefficient(DIAMETER, DIAMETER)  # B/2T = 0.5: 1.198
POD_AREA, POD_CD, POD_RADIUS = 0.1 * 0.08, 1.0, 0.15


def spheroid_added_mass(mass: float, a: float, b: float, roll_factor: float = 0.3) -> NDArray:
    """Diagonal of M_A about the spheroid's centre, shape (6,): (m k1, m k2, m k2, r44 I_x, k' I_y, k' I_y).

    ``roll_factor`` r44 (0.3 in Fossen's REMUS 100): an ideal fluid adds no roll
    inertia to a body of revolution; the published model adds 30 % of I_x.
    """
    k1, k2, kp = spheroid_k_factors(a, b)
    ix, iy = 0.4 * mass * b**2, 0.2 * mass * (a**2 + b**2)
    return np.array([mass * k1, mass * k2, mass * k2, roll_factor * ix, kp * iy, kp * iy])


def remus100_hull(pods: int, name: str = "") -> VehicleModel:
    """The REMUS 100 spheroid with ``pods`` thruster pods, O at the hull's centre CO (see the module).

    Parameters
    ----------
    pods : int
        Number of thruster pods on struts (they set the roll drag).
    name : str
        The model's name.
    """
    a, b = LENGTH / 2, DIAMETER / 2
    m = 4.0 / 3.0 * math.pi * RHO * a * b**2
    inertia = [0.4 * m * b**2, 0.2 * m * (a**2 + b**2), 0.2 * m * (a**2 + b**2)]
    added = spheroid_added_mass(m, a, b)
    bare = VehicleModel(m, inertia, R_G, (0.0, 0.0, 0.0), rho=RHO, gravity=GRAVITY, added_mass=added)
    mm, w, zg = bare.mass_matrix, bare.weight, R_G[2]
    w_roll, w_pitch = math.sqrt(w * zg / mm[3, 3]), math.sqrt(w * zg / mm[4, 4])
    linear = [mm[0, 0] / 20, mm[1, 1] / 20, mm[2, 2] / 20, 2 * 0.3 * w_roll * mm[3, 3],
              2 * 0.8 * w_pitch * mm[4, 4], mm[5, 5] / 1]
    half_rho = 0.5 * RHO
    transverse = half_rho * CROSSFLOW_CD * math.pi * a * b
    rotation = half_rho * CROSSFLOW_CD * 8.0 / 15.0 * b * a**4
    roll = pods * half_rho * POD_CD * POD_AREA * POD_RADIUS**3
    quadratic = [half_rho * AXIAL_CD * math.pi * b**2, transverse, transverse, roll, rotation, rotation]
    return VehicleModel(m, inertia, R_G, (0.0, 0.0, 0.0), rho=RHO, gravity=GRAVITY, added_mass=added,
                        linear_damping=linear, quadratic_damping=quadratic,
                        origin="the centre of the hull (CO); CG 0.02 m below it, CB at O", name=name)
