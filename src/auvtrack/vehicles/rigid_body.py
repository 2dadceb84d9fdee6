"""The rigid body of Fossen's 6-DOF model: M_RB about O, C(nu) from M, restoring forces g(eta).

References: Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
2nd ed. 2021, eq. (3.44) (M_RB about O with the CG at r_g), Theorem 3.2
(C from M, "m2c") and eq. (4.6) (g(eta) of a submerged body). Axes: body axes
of O (x forward, y starboard, z down); forces in N, moments in N m.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.kinematics.rotations import skew
from auvtrack.vehicles.forces import restoring

__all__ = ["rigid_body_mass", "coriolis_from_mass", "restoring_forces", "restoring_entries", "restoring_numbers"]


def rigid_body_mass(mass: float, inertia_cg: ArrayLike, r_g: ArrayLike) -> NDArray:
    """Rigid-body mass matrix about the body origin O, shape (6, 6).

    ``M_RB = [[m I3, -m S(r_g)], [m S(r_g), I_CG - m S(r_g)^2]]``.

    Parameters
    ----------
    mass : float
        Mass m, kg.
    inertia_cg : array_like, shape (3, 3) or (3,)
        Inertia about the CG in body axes, kg m^2 (a diagonal may be given).
    r_g : array_like, shape (3,)
        Position of the CG from O, body axes, m.
    """
    inertia = np.asarray(inertia_cg, dtype=float)
    if inertia.shape == (3,):
        inertia = np.diag(inertia)
    s = skew(np.asarray(r_g, dtype=float))
    m = np.zeros((6, 6))
    m[:3, :3] = mass * np.eye(3)
    m[:3, 3:] = -mass * s
    m[3:, :3] = mass * s
    m[3:, 3:] = inertia - mass * s @ s
    return m


def coriolis_from_mass(mass_matrix: ArrayLike, nu: ArrayLike) -> NDArray:
    """Coriolis-centripetal matrix C(nu) from a mass matrix (Fossen's Theorem 3.2), shape (6, 6).

    ``C = [[0, -S(M11 nu1 + M12 nu2)], [-S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)]]``
    with M symmetrised first. C is skew-symmetric, so ``nu^T C(nu) nu = 0``.

    Parameters
    ----------
    mass_matrix : array_like, shape (6, 6)
        M_RB, M_A or their sum.
    nu : array_like, shape (6,)
        Body-axis velocity (u, v, w, p, q, r), m/s and rad/s.
    """
    m = np.asarray(mass_matrix, dtype=float)
    m = 0.5 * (m + m.T)
    nu = np.asarray(nu, dtype=float)
    a = m[:3, :3] @ nu[:3] + m[:3, 3:] @ nu[3:]
    b = m[3:, :3] @ nu[:3] + m[3:, 3:] @ nu[3:]
    c = np.zeros((6, 6))
    c[:3, 3:] = -skew(a)
    c[3:, :3] = -skew(a)
    c[3:, 3:] = -skew(b)
    return c


def restoring_forces(attitude: ArrayLike, weight: float, buoyancy: float, r_g: ArrayLike,
                     r_b: ArrayLike) -> NDArray:
    """Restoring forces and moments g(eta) of a submerged body, body axes, shape (6,).

    The equations of motion carry ``+ g(eta)`` on the left-hand side
    (``M nu_r_dot + C nu_r + D nu_r + g(eta) = tau``).

    Parameters
    ----------
    attitude : array_like, shape (3,)
        (phi, theta, psi), rad; psi does not enter.
    weight, buoyancy : float
        W = m g and B = rho g volume, N.
    r_g, r_b : array_like, shape (3,)
        CG and centre of buoyancy from O, body axes, m.
    """
    angles = np.asarray(attitude, dtype=float)
    xg, yg, zg = (float(v) for v in np.asarray(r_g, dtype=float))
    xb, yb, zb = (float(v) for v in np.asarray(r_b, dtype=float))
    return np.array(restoring_entries(float(angles[0]), float(angles[1]), weight, buoyancy, (xg, yg, zg),
                                      (xb, yb, zb)))


def restoring_entries(phi: float, theta: float, weight: float, buoyancy: float,
                      r_g: tuple[float, float, float], r_b: tuple[float, float, float]) -> tuple[float, ...]:
    """:func:`restoring_forces` on floats (roll and pitch in rad, r_g and r_b as 3 floats): 6 floats, N and N m.

    The statement :func:`auvtrack.vehicles.forces.restoring` (compiled), on this body's numbers.
    """
    return restoring(*restoring_numbers(weight, buoyancy, r_g, r_b), math.cos(phi), math.sin(phi), math.cos(theta),
                     math.sin(theta))


def restoring_numbers(weight: float, buoyancy: float, r_g: tuple[float, float, float],
                      r_b: tuple[float, float, float]) -> tuple[float, float, float, float]:
    """``(W - B, W r_g - B r_b)``: the numbers g(eta) is made of (:func:`auvtrack.vehicles.forces.restoring`)."""
    (xg, yg, zg), (xb, yb, zb) = r_g, r_b
    w, b = weight, buoyancy
    return w - b, xg * w - xb * b, yg * w - yb * b, zg * w - zb * b
