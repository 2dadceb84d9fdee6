"""BlueROV2 Heavy: von Benzon et al. (2022), "An Open-Source Benchmark Simulator: Control of a
BlueROV2 Underwater Robot", J. Mar. Sci. Eng. 10(12) 1898, Table A1.

Body origin O at the CG (the paper's r_g = 0); the centre of buoyancy 1 cm above
it. Values as in the paper's Table A1 and its open ports (dynamics.md):

- m = 13.5 kg, displaced volume 0.0134 m^3, rho = 1000 kg/m^3 (fresh water),
  g = 9.82 m/s^2: W = 132.57 N, B = 131.59 N, 0.98 N heavy.
- I = diag(0.26, 0.23, 0.37) kg m^2 at the CG; r_g = 0, r_b = (0, 0, -0.01) m.
- M_A = diag(6.36, 7.12, 18.68, 0.189, 0.135, 0.222) (roll 0.189, not the
  0.1858 of one port).
- D_lin = diag(13.7, 0, 33.0, 0, 0.8, 0), D_quad = diag(141, 217, 190, 1.19,
  0.47, 1.5).
- Eight T200 thrusters, rank-6 B (fully actuated). T1-T4 horizontal at
  (0.156, 0.111, 0.085) m turned about z by 0, 5.05, 1.91 and pi rad, thrusting
  along (1, -1, 0)/sqrt 2 turned by 0, pi/2, 3 pi/2, pi; T5-T8 vertical at
  (0.12, 0.218, 0) m turned by 0, 4.15, 1.01, pi, thrusting along (0, 0, -1)
  (up). The published angles are kept as printed (5.05 and 1.91 are the mirror
  images of the first position to 2 decimals).
- Limits +-30.4 N: the paper's thrust curve
  F(V) = -140.3 V^9 + 389.9 V^7 - 404.1 V^5 + 176.0 V^3 + 8.9 V at full input
  |V| = 1; no time constant (the paper's thrusters follow their input).
"""

from __future__ import annotations

import math

from auvtrack.kinematics.thrusters import Thruster
from auvtrack.vehicles.model import VehicleModel

__all__ = ["model", "thrusters", "T200_MAX_THRUST", "t200_thrust"]


def t200_thrust(v: float) -> float:
    """Thrust of a T200 at normalised input ``v`` in [-1, 1], N (von Benzon et al. 2022)."""
    return -140.3 * v**9 + 389.9 * v**7 - 404.1 * v**5 + 176.0 * v**3 + 8.9 * v


T200_MAX_THRUST = t200_thrust(1.0)


def _turned(vector, angle):
    c, s = math.cos(angle), math.sin(angle)
    x, y, z = vector
    return (c * x - s * y, s * x + c * y, z)


def thrusters() -> tuple[Thruster, ...]:
    """The eight thrusters T1-T8, positions from O (the CG), body axes."""
    horizontal = [Thruster(_turned((0.156, 0.111, 0.085), p), _turned((1 / math.sqrt(2), -1 / math.sqrt(2), 0.0), d),
                           T200_MAX_THRUST)
                  for p, d in zip((0.0, 5.05, 1.91, math.pi), (0.0, math.pi / 2, 3 * math.pi / 2, math.pi))]
    vertical = [Thruster(_turned((0.12, 0.218, 0.0), p), (0.0, 0.0, -1.0), T200_MAX_THRUST)
                for p in (0.0, 4.15, 1.01, math.pi)]
    return tuple(horizontal + vertical)


def model() -> VehicleModel:
    """The 6-DOF model; O at the CG."""
    return VehicleModel(13.5, [0.26, 0.23, 0.37], (0.0, 0.0, 0.0), (0.0, 0.0, -0.01), volume=0.0134, rho=1000.0,
                        gravity=9.82, added_mass=[6.36, 7.12, 18.68, 0.189, 0.135, 0.222],
                        linear_damping=[13.7, 0.0, 33.0, 0.0, 0.8, 0.0],
                        quadratic_damping=[141.0, 217.0, 190.0, 1.19, 0.47, 1.5],
                        origin="the CG; CB 0.01 m above it", name="bluerov2-heavy")
