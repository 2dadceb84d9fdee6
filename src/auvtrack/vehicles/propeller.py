"""A single-screw propeller with linear open-water curves KT(J_a), KQ(J_a).

Fossen's REMUS 100 (after Allen et al. 2000; Fossen 2021 section 8.4.2): with n
the shaft speed in rev/s, D the diameter and ``V_a = w_a U`` the advance speed
(``w_a = 0.944``, one minus the wake fraction), the advance number is
``J_a = V_a / (n D)`` and, for forward thrust (n > 0),

    KT = KT_0 + (KT_max - KT_0) / J_a,max * J_a,   T = rho D^4 KT n^2,
    KQ = KQ_0 + (KQ_max - KQ_0) / J_a,max * J_a,   Q = rho D^5 KQ n^2;

for n <= 0 (braking) only the bollard values KT_0, KQ_0 enter:
``T = rho D^4 KT_0 |n| n``. The hull feels the net thrust ``(1 - t) T`` (t the
thrust deduction) along body x and the roll moment ``torque_scale * Q`` (the
published model scales Q by 1/10 to match experiments).

U is the speed of the vehicle through the inertial frame, |(u, v, w)|, not its
speed relative to the water: that is how the published model computes it, and it
is kept so that results compare number for number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Propeller", "propeller_forces", "propeller_rpm"]


def propeller_forces(n_rpm: float, speed: float, d: float, rho: float, d4: float, d5: float, kt0: float, kq0: float,
                     kt_slope: float, kq_slope: float, wake: float, deduction: float,
                     torque_scale: float) -> tuple[float, float]:
    """Net surge force on the hull (N) and roll moment (N m) at n (rpm) and vehicle speed U (m/s): plain floats.

    The statement of :meth:`Propeller.forces` (compiled for the kernels by :mod:`auvtrack.vehicles.torpedo`):
    ``d`` the diameter (m), ``d4, d5`` its 4th and 5th powers, ``kt_slope = (KT_max - KT_0) / J_a,max``
    (and KQ's), ``wake`` = V_a / U, ``deduction`` the thrust deduction t. ``n_rpm`` is used as given.
    """
    n = n_rpm / 60.0
    if n > 0.0:
        va_over_d = wake * speed / d
        thrust = rho * d4 * (kt0 * n * n + kt_slope * va_over_d * n)
        torque = rho * d5 * (kq0 * n * n + kq_slope * va_over_d * n)
    else:
        thrust = rho * d4 * kt0 * abs(n) * n
        torque = rho * d5 * kq0 * abs(n) * n
    return (1.0 - deduction) * thrust, torque_scale * torque


def propeller_rpm(force: float, speed: float, limit: float, d: float, rho: float, d4: float, kt0: float,
                  kt_slope: float, wake: float, deduction: float) -> tuple[float, bool]:
    """The shaft speed (rpm, within +-``limit``) for a net surge force (N) at speed U (m/s), and whether it was
    clipped: the statement of :meth:`Propeller.rpm_for_force` on plain floats (arguments as
    :func:`propeller_forces`)."""
    k = (1.0 - deduction) * rho * d4
    if force >= 0.0:
        lin = kt_slope * wake * speed / d
        n_rpm = 60.0 * (-lin + math.sqrt(lin * lin + 4.0 * kt0 * force / k)) / (2.0 * kt0)
    else:
        n_rpm = -60.0 * math.sqrt(-force / (k * kt0))
    return min(limit, max(-limit, n_rpm)), abs(n_rpm) > limit


@dataclass(frozen=True)
class Propeller:
    """Open-water propeller model; speeds in rpm at the interface, rev/s inside.

    Parameters
    ----------
    diameter : float
        D, m.
    rho : float
        Water density, kg/m^3.
    kt0, kq0 : float
        Thrust and torque coefficients at J_a = 0.
    kt_max, kq_max : float
        The same at ``ja_max``.
    ja_max : float
        Advance number of the design point.
    wake : float
        ``V_a / U`` (one minus the wake fraction).
    thrust_deduction : float
        t: the hull feels ``(1 - t) T``.
    torque_scale : float
        Factor on the roll moment Q.
    rpm_limit : float
        Largest |n|, rpm.
    """

    diameter: float
    rho: float
    kt0: float
    kq0: float
    kt_max: float
    kq_max: float
    ja_max: float
    wake: float
    thrust_deduction: float
    torque_scale: float
    rpm_limit: float

    def forces(self, n_rpm: float, speed: float) -> tuple[float, float]:
        """Net surge force on the hull (N) and roll moment (N m) at n (rpm) and vehicle speed U (m/s).

        ``n_rpm`` is used as given (clip it to the limit first).
        """
        d, rho = self.diameter, self.rho
        return propeller_forces(n_rpm, speed, d, rho, d**4, d**5, self.kt0, self.kq0, self.kt_slope, self.kq_slope,
                                self.wake, self.thrust_deduction, self.torque_scale)

    @property
    def kt_slope(self) -> float:
        """``(KT_max - KT_0) / J_a,max``: the slope of KT against J_a."""
        return (self.kt_max - self.kt0) / self.ja_max

    @property
    def kq_slope(self) -> float:
        """``(KQ_max - KQ_0) / J_a,max``."""
        return (self.kq_max - self.kq0) / self.ja_max

    def rpm_for_force(self, force: float, speed: float) -> tuple[float, bool]:
        """Shaft speed that gives a net surge force at vehicle speed U, clipped to the limit (floats).

        For ``force >= 0`` the positive root of ``(1-t) rho D^4 (KT_0 n^2 + s V_a/D n) = force``
        (s the slope of KT), the branch on which thrust grows with n; for
        ``force < 0`` the reverse branch ``n = -sqrt(|force| / ((1-t) rho D^4 KT_0))``.

        Parameters
        ----------
        force : float
            Wanted net surge force, N.
        speed : float
            Vehicle speed U, m/s.

        Returns
        -------
        n_rpm : float
            Shaft speed, rpm, within ``[-rpm_limit, rpm_limit]``.
        saturated : bool
            True when the wanted force needs more than the limit.
        """
        d = self.diameter
        return propeller_rpm(force, speed, self.rpm_limit, d, self.rho, d**4, self.kt0, self.kt_slope, self.wake,
                             self.thrust_deduction)
