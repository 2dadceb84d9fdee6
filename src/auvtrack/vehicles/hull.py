"""Hydrodynamics of a slender, cylinder-shaped hull: added mass, lift and drag, cross-flow drag.

The three pieces of Fossen's torpedo-hull models (Fossen 2021, sections 8.4.2
and 6.7; the REMUS 100 of PythonVehicleSimulator):

- :func:`spheroid_k_factors`: Lamb's k-factors of a prolate spheroid (added mass);
- :func:`hull_lift_drag`: lift and drag on the hull by angle of attack, treated
  as a low-aspect-ratio wing (Beard and McLain 2012);
- :class:`CrossFlowDrag`: quadratic cross-flow drag in sway and yaw by strip
  theory, with the 2-D coefficient of Hoerner's curve.

Axes are body axes of the body origin O, which is the hull centre (CO): x
forward, y starboard, z down. Forces in N, moments in N m, velocities relative
to the water (``nu_r``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["spheroid_k_factors", "hull_lift_drag", "lift_drag", "hoerner_cross_flow_coefficient", "CrossFlowDrag",
           "cross_flow"]

#: Oswald efficiency number of the hull seen as a wing.
OSWALD_EFFICIENCY = 0.7

# Hoerner's 2-D cross-flow drag coefficient against B / (2 T), digitised
# (Fossen 2021, Figure 6.9; the table of MSS and PythonVehicleSimulator).
_HOERNER_B_OVER_2T = np.array([
    0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336,
    0.9880, 1.3081, 1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
])
_HOERNER_CD = np.array([
    1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796,
    0.8284, 0.7599, 0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
])


def spheroid_k_factors(a: float, b: float) -> tuple[float, float, float]:
    """Lamb's k-factors of a prolate spheroid with semi-axes a > b (Fossen 2021, eq. 8.99-8.101).

    With the eccentricity ``e = sqrt(1 - (b/a)^2)``::

        alpha0 = 2 (1 - e^2) / e^3 (ln((1+e)/(1-e)) / 2 - e)
        beta0  = 1 / e^2 - (1 - e^2) / (2 e^3) ln((1+e)/(1-e))
        k1 = alpha0 / (2 - alpha0),  k2 = beta0 / (2 - beta0)
        k' = e^4 (beta0 - alpha0) / ((2 - e^2) (2 e^2 - (2 - e^2)(beta0 - alpha0)))

    Parameters
    ----------
    a, b : float
        Semi-major (along x) and semi-minor axes, m.

    Returns
    -------
    k1, k2, k_prime : float
        Added mass in surge is ``k1 m``, in sway and heave ``k2 m``, added
        inertia in pitch and yaw ``k_prime I_y`` (m the displaced mass, I_y its
        moment of inertia about the centre).
    """
    if not a > b > 0:
        raise ValueError(f"a prolate spheroid needs a > b > 0, got a = {a}, b = {b}")
    e = math.sqrt(1.0 - (b / a) ** 2)
    log_term = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e**2) / e**3 * (0.5 * log_term - e)
    beta0 = 1.0 / e**2 - (1.0 - e**2) / (2.0 * e**3) * log_term
    k1 = alpha0 / (2.0 - alpha0)
    k2 = beta0 / (2.0 - beta0)
    k_prime = e**4 * (beta0 - alpha0) / ((2.0 - e**2) * (2.0 * e**2 - (2.0 - e**2) * (beta0 - alpha0)))
    return k1, k2, k_prime


def hull_lift_drag(u_r: float, w_r: float, speed: float, *, rho: float, span: float, area: float,
                   cd0: float) -> tuple[float, float]:
    """Lift and drag on the hull by angle of attack, in body axes (surge X, heave Z).

    The hull is a wing of span ``b`` (its diameter) and area S (Beard and McLain
    2012, as in Fossen's ``forceLiftDrag``): angle of attack
    ``alpha = atan2(w_r, u_r)``, aspect ratio ``AR = b^2 / S``,
    ``CL = CL_alpha alpha`` with ``CL_alpha = pi AR / (1 + sqrt(1 + (AR/2)^2))``,
    ``CD = CD_0 + CL^2 / (pi e AR)`` (e = 0.7). Drag ``F_D = 1/2 rho U_r^2 S CD``
    acts against the flow, lift ``F_L = 1/2 rho U_r^2 S CL`` across it; turned
    from flow to body axes by alpha.

    Parameters
    ----------
    u_r, w_r : float
        Relative surge and heave velocities, m/s (they set alpha).
    speed : float
        Relative speed U_r = |(u_r, v_r, w_r)|, m/s (it sets the dynamic pressure).
    rho : float
        Water density, kg/m^3.
    span, area : float
        Span b (m) and planform area S (m^2) of the equivalent wing.
    cd0 : float
        Parasitic drag coefficient at zero angle of attack, referred to S.

    Returns
    -------
    X, Z : float
        Force on the hull along body x and z, N.
    """
    return lift_drag(u_r, w_r, speed, rho, span, area, cd0)


def lift_drag(u_r: float, w_r: float, speed: float, rho: float, span: float, area: float,
              cd0: float) -> tuple[float, float]:
    """:func:`hull_lift_drag` with positional arguments: the statement on plain floats (the kernels compile it)."""
    alpha = math.atan2(w_r, u_r)
    aspect = span**2 / area
    cl_alpha = math.pi * aspect / (1.0 + math.sqrt(1.0 + (aspect / 2.0) ** 2))
    cl = cl_alpha * alpha
    cd = cd0 + cl**2 / (math.pi * OSWALD_EFFICIENCY * aspect)
    q_s = 0.5 * rho * speed**2 * area
    drag, lift = q_s * cd, q_s * cl
    ca, sa = math.cos(alpha), math.sin(alpha)
    return -ca * drag + sa * lift, -sa * drag - ca * lift


def hoerner_cross_flow_coefficient(beam: float, draft: float) -> float:
    """Hoerner's 2-D cross-flow drag coefficient, interpolated at B / (2 T).

    Parameters
    ----------
    beam, draft : float
        Beam B and draft T of the section, m (both the diameter for a cylinder,
        B / 2T = 0.5).

    Returns
    -------
    float
        C_D of the 2-D section (about 1.198 for a circle).
    """
    return float(np.interp(beam / (2.0 * draft), _HOERNER_B_OVER_2T, _HOERNER_CD))


class CrossFlowDrag:
    """Quadratic cross-flow drag in sway and yaw by strip theory.

    Each station x_i along the hull sees the sideways flow ``v_r + x_i r``; its
    drag ``-1/2 rho T C_D |v_r + x_i r| (v_r + x_i r) dx`` gives the sway force
    and, times x_i, the yaw moment. As in Fossen's ``crossFlowDrag`` the sum runs
    over the ``n + 1`` stations ``x_i = -L/2 + i L/n``, i = 0..n, each weighted
    ``L/n`` (so the two end stations count fully: a Riemann sum, not the
    trapezoidal rule).

    Parameters
    ----------
    length : float
        Hull length L, m, centred on O.
    beam, draft : float
        Section beam and draft, m (the diameter, twice, for a cylinder).
    rho : float
        Water density, kg/m^3.
    strips : int, optional
        Number n of strips (20 as published).
    """

    def __init__(self, length: float, beam: float, draft: float, *, rho: float, strips: int = 20):
        if strips < 1:
            raise ValueError(f"strips must be at least 1, got {strips}")
        dx = length / strips
        self.stations: NDArray = -length / 2.0 + dx * np.arange(strips + 1)
        self.half_length, self.dx, self.strips = length / 2.0, dx, strips
        self.coefficient = hoerner_cross_flow_coefficient(beam, draft)
        self._k = 0.5 * rho * draft * self.coefficient * dx

    def __call__(self, v_r: float, r: float) -> tuple[float, float]:
        """Sway force Y (N) and yaw moment N (N m) at relative sway velocity v_r (m/s), yaw rate r (rad/s)."""
        return cross_flow(self._k, self.half_length, self.dx, self.strips, v_r, r)


def cross_flow(k: float, half_length: float, dx: float, strips: int, v_r: float, r: float) -> tuple[float, float]:
    """:meth:`CrossFlowDrag.__call__` on plain floats: ``k = 1/2 rho T C_D dx``, the stations ``-L/2 + i dx``,
    i = 0..strips; sway force Y (N) and yaw moment N (N m). The statement the kernels compile."""
    y = n = 0.0
    for i in range(int(strips) + 1):
        x = -half_length + dx * i
        flow = v_r + x * r
        f = abs(flow) * flow
        y += f
        n += x * f
    return -k * y, -k * n
