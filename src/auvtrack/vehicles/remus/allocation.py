"""Allocation for the REMUS 100: wanted surge force, pitch and yaw moments -> propeller and fins.

The REMUS 100 actuates u, q and r (the lecture's Exercise 3): the propeller
gives the surge force, the stern planes the pitch moment ``M = -x_s Z_s`` and
the rudder the yaw moment ``N = x_r Y_r``. The fin lift grows as ``U_r^2 delta``
and the propeller thrust depends on the advance speed, so the allocation inverts
both models at the present velocity, in closed form:

1. the fin angles from M and N (linear in delta at the present flow);
2. their drag, quadratic in delta, is then known, and the propeller speed gives
   the rest of the surge force (the positive root of the thrust quadratic).

Each is clipped to its limit and flagged when clipped. The fins also push the
hull sideways and up or down (Y_r, Z_s) and the propeller rolls it (K): the
result carries the whole 6-DOF force, for a control law that accounts for the
unactuated degrees of freedom.

Body axes of O (the hull centre), SI units; rpm for the propeller.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.vehicles import torpedo
from auvtrack.vehicles.remus.model import Remus100

__all__ = ["FinAllocation", "allocate", "allocate_floats", "fin_authority", "speed_for_moments"]


@dataclass(frozen=True)
class FinAllocation:
    """The actuator positions for a wanted (X, M, N), and what they give.

    Attributes
    ----------
    controls : ndarray, shape (3,)
        Rudder angle (rad), stern-plane angle (rad), propeller speed (rpm), within the limits.
    saturated : ndarray of bool, shape (3,)
        Which of them were clipped (rudder, stern planes, propeller).
    tau : ndarray, shape (6,)
        The generalised force the controls produce, (X, Y, Z, K, M, N), N and N m.
    """

    controls: NDArray
    saturated: NDArray
    tau: NDArray

    @property
    def any_saturated(self) -> bool:
        """True if any actuator is at its limit."""
        return bool(self.saturated.any())


def allocate(model: Remus100, nu: ArrayLike, nu_r: ArrayLike, wanted: ArrayLike) -> FinAllocation:
    """Propeller speed and fin angles that give a surge force and pitch and yaw moments.

    Parameters
    ----------
    model : Remus100
    nu : array_like, shape (6,)
        Velocity of O in body axes (its |(u, v, w)| sets the propeller's advance speed).
    nu_r : array_like, shape (6,)
        Velocity relative to the water (it sets the flow over the fins).
    wanted : array_like, shape (3,)
        Surge force X (N), pitch moment M (N m), yaw moment N (N m) of the actuators.

    Returns
    -------
    FinAllocation
        Without saturation, ``tau[[0, 4, 5]]`` equals ``wanted``.
    """
    nu = np.asarray(nu, dtype=float)
    nu_r = np.asarray(nu_r, dtype=float)
    x_wanted, m_wanted, n_wanted = (float(v) for v in np.asarray(wanted, dtype=float))
    controls, saturated = allocate_floats(model, nu[:3].tolist(), nu_r[:3].tolist(), x_wanted, m_wanted, n_wanted)
    controls_array = np.array(controls)
    return FinAllocation(controls_array, np.array(saturated), model.actuator_forces(nu, nu_r, controls_array))


def allocate_floats(model: Remus100, nu1: Sequence[float], nu_r1: Sequence[float], x_wanted: float,
                    m_wanted: float, n_wanted: float) -> tuple[list[float], tuple[bool, bool, bool]]:
    """:func:`allocate` on floats, without the resulting force: the closed loop's hot path.

    Parameters
    ----------
    model : Remus100
    nu1 : sequence of 3 float
        (u, v, w) of O over ground, body axes, m/s (the propeller's advance speed).
    nu_r1 : sequence of 3 float
        (u_r, v_r, w_r) relative to the water, m/s (the flow over the fins).
    x_wanted, m_wanted, n_wanted : float
        Surge force (N), pitch and yaw moments (N m) of the actuators.

    Returns
    -------
    controls : list of 3 float
        (delta_r rad, delta_s rad, n rpm), within the limits.
    saturated : tuple of 3 bool
        Rudder, stern planes, propeller clipped.
    """
    u, v, w = (float(x) for x in nu1)
    ur, vr, wr = (float(x) for x in nu_r1)
    d_r, d_s, n, sat_r, sat_s, sat_n = torpedo.allocate(model.packed, 0, u, v, w, ur, vr, wr, float(x_wanted),
                                                       float(m_wanted), float(n_wanted))
    return [d_r, d_s, n], (sat_r, sat_s, sat_n)


def fin_authority(relative_speed: ArrayLike, model: Remus100 | None = None) -> tuple[NDArray, NDArray]:
    """Largest pitch and yaw moments the fins can give at a relative speed, straight flow.

    ``M_max = |x_s| 1/2 rho A_s CL_s U_r^2 delta_max`` and the same for the
    rudder, with the flow along the hull (U_rh = U_rv = U_r).

    Parameters
    ----------
    relative_speed : array_like
        Speed through the water U_r, m/s.
    model : Remus100, optional
        Default: the published REMUS 100.

    Returns
    -------
    pitch, yaw : ndarray
        Largest |M| and |N|, N m, shaped like ``relative_speed``.
    """
    model = model or Remus100()
    u2 = np.asarray(relative_speed, dtype=float) ** 2
    return (abs(model.stern_planes.x) * np.asarray(model.stern_planes.max_lift(u2)),
            abs(model.rudder.x) * np.asarray(model.rudder.max_lift(u2)))


def speed_for_moments(pitch: ArrayLike, yaw: ArrayLike, model: Remus100 | None = None) -> NDArray:
    """Least relative speed at which the fins can give both moments (inverse of :func:`fin_authority`).

    Parameters
    ----------
    pitch, yaw : array_like
        Needed pitch and yaw moments, N m (signs do not matter).
    model : Remus100, optional
        Default: the published REMUS 100.

    Returns
    -------
    ndarray
        U_r, m/s, so that ``fin_authority(U_r)`` covers ``|pitch|`` and ``|yaw|``.
    """
    model = model or Remus100()
    pitch_1, yaw_1 = fin_authority(1.0, model)
    return np.sqrt(np.maximum(np.abs(np.asarray(pitch, dtype=float)) / pitch_1,
                              np.abs(np.asarray(yaw, dtype=float)) / yaw_1))
