"""Control fins of a torpedo AUV: a tail rudder (yaw) and stern planes (pitch).

A fin of area A with lift slope CL_delta at angle delta in a flow of speed U
gives, as in Fossen's REMUS 100 (Fossen 2021, section 8.4.2):

- lift across the flow ``F = -1/2 rho U^2 A CL_delta delta`` (a positive rudder
  angle pushes the tail to port, Y < 0, and turns the bow to starboard);
- drag ``X = -1/2 rho U^2 A CL_delta delta^2``.

A rudder sees the flow of the horizontal plane, ``U_rh^2 = u_r^2 + v_r^2``; the
stern planes that of the vertical plane, ``U_rv^2 = u_r^2 + w_r^2``. At
``x_f`` on the body x axis the lift makes the moments ``N = x_f Y`` (rudder)
and ``M = -x_f Z`` (stern planes). Body axes of O (the hull centre), SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Fin", "fin_angle", "fin_drag"]


def fin_drag(gain: float, speed_sq: float, delta: float) -> float:
    """Drag of a fin along body x, N: ``-gain U^2 delta^2`` with ``gain = 1/2 rho A CL_delta`` (plain floats)."""
    return -gain * speed_sq * delta * delta


def fin_angle(gain: float, limit: float, speed_sq: float, force: float) -> tuple[float, bool]:
    """Deflection (rad) giving the lift ``force`` (N) in a flow of U^2 = ``speed_sq``, clipped to ``limit``.

    The statement of :meth:`Fin.angle_for_lift` on plain floats (compiled for the kernels by
    :mod:`auvtrack.vehicles.torpedo`): the inverse of ``lift = -gain U^2 delta``. Where U = 0 the
    fin has no authority: 0 for a zero force, else the limit in the force's direction.
    Returns ``(delta, saturated)``.
    """
    denom = gain * speed_sq
    if denom > 0.0:
        exact = -force / denom
    else:
        exact = 0.0 if force == 0.0 else -math.copysign(math.inf, force)
    return min(limit, max(-limit, exact)), abs(exact) > limit


@dataclass(frozen=True)
class Fin:
    """One control surface (or a pair moved together) with linear lift.

    Parameters
    ----------
    area : float
        Total area A of the surface, m^2.
    lift_slope : float
        Lift coefficient per radian CL_delta.
    x : float
        Position along the body x axis, m (negative: aft of O).
    limit : float
        Largest deflection |delta|, rad.
    rho : float
        Water density, kg/m^3.
    """

    area: float
    lift_slope: float
    x: float
    limit: float
    rho: float

    @property
    def gain(self) -> float:
        """``1/2 rho A CL_delta``, N s^2/m^2 per rad: lift = -gain U^2 delta."""
        return 0.5 * self.rho * self.area * self.lift_slope

    def lift(self, speed_sq, delta):
        """Lift across the flow, N: ``-1/2 rho U^2 A CL_delta delta`` (floats or arrays; delta used as given)."""
        return -self.gain * speed_sq * delta

    def drag(self, speed_sq, delta):
        """Drag along body x, N: ``-1/2 rho U^2 A CL_delta delta^2`` (floats or arrays)."""
        return fin_drag(self.gain, speed_sq, delta)

    def angle_for_lift(self, speed_sq: float, force: float) -> tuple[float, bool]:
        """Deflection that gives a lift force, clipped to the limit (floats: the allocation's hot path).

        Parameters
        ----------
        speed_sq : float
            U^2 of the flow at the fin, m^2/s^2.
        force : float
            Wanted lift, N (same sign convention as :meth:`lift`).

        Returns
        -------
        delta : float
            Deflection, rad, with ``|delta| <= limit``. Where U = 0 the fin has no
            authority: delta is 0 for a zero force, else the limit in the force's
            direction.
        saturated : bool
            True when the wanted force needs more than the limit.
        """
        return fin_angle(self.gain, self.limit, speed_sq, force)

    def max_lift(self, speed_sq: ArrayLike) -> NDArray | float:
        """Largest |lift| at the limit deflection, N."""
        return self.gain * np.asarray(speed_sq) * self.limit
