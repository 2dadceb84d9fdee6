"""zyx Euler angles to and from unit quaternions, and Euler angles derived continuously through theta = +-90 deg.

Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed. (2021), sec. 2.2.2;
MSS ``LIBRARY/kinematics/euler2q.m`` and ``q2euler.m``. Angles (phi, theta, psi) in rad as
everywhere in the library: ``J1 = Rz(psi) Ry(theta) Rx(phi)``.

Continuous derivation (:func:`to_euler_near`, :func:`euler_path`): q2euler is unique only for
theta in (-90, 90) deg, and a motion that pitches through the vertical (a loop) has principal
angles that jump (theta folds back, phi and psi jump by pi). For outputs each sample is given
the Euler triple of its rotation nearest the previous sample's, chosen among

* the two branches of the same rotation, ``(phi, theta, psi)`` and ``(phi + pi, pi - theta, psi + pi)``,
* each angle shifted by a multiple of 2 pi (unwrapped),

so a smooth rotation gives smooth angles wherever cos(theta) is not 0, with theta free to leave
[-90, 90] deg (it passes 90 deg and goes on to 180 deg in a loop). At the singularity itself
(``|cos theta| < GIMBAL``) only ``phi - psi`` (theta = +90 deg) or ``phi + psi`` (theta = -90 deg)
is defined: psi is kept from the previous sample and phi follows from that combination.
The statements are plain floats (``math`` only), as those of :mod:`auvtrack.attitude.quaternion`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.attitude.quaternion import Quat, Vec, each

__all__ = ["from_euler", "to_euler", "to_euler_near", "from_euler_array", "to_euler_array", "euler_path", "GIMBAL",
           "body_rates_rate"]

#: Below this |cos theta| the Euler angles are derived as at gimbal lock (psi kept from the previous sample).
GIMBAL = 1e-7
_TWO_PI = 2.0 * math.pi


def from_euler(phi: float, theta: float, psi: float) -> Quat:
    """The unit quaternion of zyx Euler angles, ``q = q_z(psi) (x) q_y(theta) (x) q_x(phi)``, with ``q0 >= 0``.

    (MSS ``euler2q.m`` goes through the rotation matrix; this is the same rotation in closed form
    from the half angles, then the sign rule.)

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch, yaw, rad.

    Returns
    -------
    tuple of 4 floats
        q with ``R(q) = J1(phi, theta, psi)`` and ``q0 >= 0``.
    """
    cf, sf = math.cos(0.5 * phi), math.sin(0.5 * phi)
    ct, st = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cp, sp = math.cos(0.5 * psi), math.sin(0.5 * psi)
    q0 = cp * ct * cf + sp * st * sf
    q1 = cp * ct * sf - sp * st * cf
    q2 = cp * st * cf + sp * ct * sf
    q3 = sp * ct * cf - cp * st * sf
    if q0 < 0.0:
        return (-q0, -q1, -q2, -q3)
    return (q0, q1, q2, q3)


def to_euler(q0: float, q1: float, q2: float, q3: float) -> Vec:
    """The principal zyx Euler angles of q (MSS ``q2euler.m``): phi, psi in (-pi, pi], theta in [-pi/2, pi/2].

    ``phi = atan2(R21, R22)``, ``theta = atan2(-R20, sqrt(R21^2 + R22^2))`` (no arcsine: no domain error
    for a q slightly off unit norm, and full accuracy near +-90 deg), ``psi = atan2(R10, R00)``, with
    the entries of R(q). Sign-invariant. At theta = +-90 deg phi and psi are not unique (the values
    are those of rounding): see :func:`to_euler_near`.

    Returns
    -------
    tuple of 3 floats
        (phi, theta, psi), rad.
    """
    r00 = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    r10 = 2.0 * (q1 * q2 + q3 * q0)
    r20 = 2.0 * (q1 * q3 - q2 * q0)
    r21 = 2.0 * (q2 * q3 + q1 * q0)
    r22 = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
    return (math.atan2(r21, r22), math.atan2(-r20, math.sqrt(r21 * r21 + r22 * r22)), math.atan2(r10, r00))


def to_euler_near(q0: float, q1: float, q2: float, q3: float, phi_prev: float, theta_prev: float,
                  psi_prev: float) -> Vec:
    """The zyx Euler angles of q nearest ``(phi_prev, theta_prev, psi_prev)``: continuous along a motion.

    Of the two branches ``(phi, theta, psi)`` and ``(phi + pi, pi - theta, psi + pi)`` of the
    rotation, each angle unwrapped to within pi of its previous value, the one with the smaller
    sum of absolute changes. Where ``|cos theta| < GIMBAL`` (gimbal lock) psi is the previous psi
    and phi follows from ``phi - psi = atan2(R01, R02)`` (theta = +90 deg) or
    ``phi + psi = atan2(-R01, -R02)`` (theta = -90 deg), unwrapped to the previous phi.

    Parameters
    ----------
    q0, q1, q2, q3 : float
        The attitude (sign irrelevant).
    phi_prev, theta_prev, psi_prev : float
        The previous sample's angles, rad (any branch, unwrapped).

    Returns
    -------
    tuple of 3 floats
        (phi, theta, psi), rad, theta not confined to [-pi/2, pi/2].
    """
    r00 = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    r01 = 2.0 * (q1 * q2 - q3 * q0)
    r02 = 2.0 * (q1 * q3 + q2 * q0)
    r10 = 2.0 * (q1 * q2 + q3 * q0)
    r20 = 2.0 * (q1 * q3 - q2 * q0)
    r21 = 2.0 * (q2 * q3 + q1 * q0)
    r22 = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
    c = math.sqrt(r21 * r21 + r22 * r22)
    theta = math.atan2(-r20, c)
    if c < GIMBAL:
        psi = psi_prev
        if theta > 0.0:
            phi = math.atan2(r01, r02) + psi
        else:
            phi = math.atan2(-r01, -r02) - psi
        phi = phi + _TWO_PI * math.floor((phi_prev - phi) / _TWO_PI + 0.5)
        theta = theta + _TWO_PI * math.floor((theta_prev - theta) / _TWO_PI + 0.5)
        return (phi, theta, psi)
    phi = math.atan2(r21, r22)
    psi = math.atan2(r10, r00)
    a1 = phi + _TWO_PI * math.floor((phi_prev - phi) / _TWO_PI + 0.5)
    b1 = theta + _TWO_PI * math.floor((theta_prev - theta) / _TWO_PI + 0.5)
    c1 = psi + _TWO_PI * math.floor((psi_prev - psi) / _TWO_PI + 0.5)
    phi2, theta2, psi2 = phi + math.pi, math.pi - theta, psi + math.pi
    a2 = phi2 + _TWO_PI * math.floor((phi_prev - phi2) / _TWO_PI + 0.5)
    b2 = theta2 + _TWO_PI * math.floor((theta_prev - theta2) / _TWO_PI + 0.5)
    c2 = psi2 + _TWO_PI * math.floor((psi_prev - psi2) / _TWO_PI + 0.5)
    d1 = abs(a1 - phi_prev) + abs(b1 - theta_prev) + abs(c1 - psi_prev)
    d2 = abs(a2 - phi_prev) + abs(b2 - theta_prev) + abs(c2 - psi_prev)
    if d2 < d1:
        return (a2, b2, c2)
    return (a1, b1, c1)


def body_rates_rate(cf: float, sf: float, ct: float, st: float, dphi: float, dtheta: float, a: float, b: float,
                    c: float) -> Vec:
    """``(d/dt J2^-1) (a, b, c)``: the rate of the Euler-rates-to-body-rates map (lecture eq. 7) applied to a vector.

    ``J2^-1 = [[1, 0, -st], [0, cf, sf ct], [0, -sf, cf ct]]`` (:func:`auvtrack.kinematics.products.body_rates`)
    has no singularity, nor has its rate: ``omega' = (d/dt J2^-1) eta' + J2^-1 eta''`` gives the angular
    acceleration of an Euler attitude also at theta = +-90 deg.

    Parameters
    ----------
    cf, sf, ct, st : float
        cos and sin of phi and theta.
    dphi, dtheta : float
        Their rates, rad/s.
    a, b, c : float
        The vector, here the Euler rates (rad/s).
    """
    return (-ct * dtheta * c,
            -sf * dphi * b + (cf * ct * dphi - sf * st * dtheta) * c,
            -cf * dphi * b - (sf * ct * dphi + cf * st * dtheta) * c)


def from_euler_array(angles: ArrayLike) -> NDArray:
    """Quaternions (q0 >= 0), shape (..., 4), of Euler angles of shape (..., 3), rad (:func:`from_euler`)."""
    return each(from_euler, (4,), angles)


def to_euler_array(q: ArrayLike) -> NDArray:
    """Principal Euler angles, shape (..., 3), rad, of quaternions of shape (..., 4) (:func:`to_euler`)."""
    return each(to_euler, (3,), q)


def euler_path(q: ArrayLike, start: ArrayLike | None = None) -> NDArray:
    """Euler angles along a sampled motion, continuous through theta = +-90 deg (:func:`to_euler_near`).

    Parameters
    ----------
    q : array_like, shape (n, 4)
        The attitude at successive samples (signs may flip from sample to sample).
    start : array_like, shape (3,), optional
        The angles the first sample is taken nearest to (say the initial Euler angles of a
        scenario, to follow its branch and unwrapping); by default the first sample's principal angles.

    Returns
    -------
    ndarray, shape (n, 3)
        (phi, theta, psi) per sample, rad; each sample the triple nearest the one before.
    """
    qs = np.asarray(q, dtype=float)
    out = np.empty((qs.shape[0], 3))
    prev = to_euler(*qs[0].tolist()) if start is None else tuple(np.asarray(start, dtype=float).tolist())
    for i, row in enumerate(qs.tolist()):
        prev = to_euler_near(*row, *prev)
        out[i] = prev
    return out
