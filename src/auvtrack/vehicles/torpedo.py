"""A torpedo-shaped vehicle steered by a rudder and stern planes, driven by one propeller: its equations, compiled.

Fossen's REMUS 100 (Fossen 2021, section 8.4.2; PythonVehicleSimulator ``remus100.py``) is one
vehicle of this build; :class:`~auvtrack.vehicles.remus.model.Remus100` packs its numbers
(:func:`pack`) and calls these statements in a single run, and the compiled sweep kernel
(:mod:`auvtrack.sweeps._fin_numba`) calls the same functions: each equation is written once, here or
in the component it belongs to (:func:`auvtrack.vehicles.hull.lift_drag`,
:func:`auvtrack.vehicles.hull.cross_flow`, :func:`auvtrack.vehicles.fins.fin_angle`,
:func:`auvtrack.vehicles.propeller.propeller_forces`, :func:`auvtrack.vehicles.forces.quadratic`,
:func:`auvtrack.vehicles.forces.restoring`). Body axes of O (the hull centre), SI units, rpm for the
propeller; velocities ``nu_r`` relative to the water unless said otherwise.

The packed model (``P[o:o + SIZE]``, :func:`pack`): the hull (density, span, wing area, CD_0, the
cross-flow constant, L/2, the strip width and count), the linear damping (6), ``W - B`` and
``W r_g - B r_b`` (3), the rudder's and the stern planes' ``1/2 rho A CL_delta``, position x and limit,
the propeller's limit and numbers (12), the inverse lags of the three actuators, the flag of the
current's axes (1: J1^T v_c, 0: the heading only, as published), M^-1 (36, row-major) and the
quadratic form of C(nu) nu (216).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from auvtrack.kinematics import products, rotations
from auvtrack.simulation.compiled import called, statement
from auvtrack.vehicles import fins, hull, propeller
from auvtrack.vehicles.forces import _times, quadratic, restoring
from auvtrack.vehicles.rigid_body import restoring_numbers

__all__ = ["pack", "water", "hull_forces", "propeller_forces", "actuator_forces", "acceleration", "allocate",
           "SIZE", "LIMITS", "INV_LAG", "RUDDER_X", "PLANES_X"]

RHO, SPAN, AREA, CD0, CROSS_K, HALF_LENGTH, DX, STRIPS = range(8)
DAMPING = 8  #: 6 linear damping coefficients
DW, MOMENTS = 14, 15  #: W - B (N); W r_g - B r_b (3, N m)
RUDDER_GAIN, RUDDER_X, PLANES_GAIN, PLANES_X = 18, 19, 20, 21
LIMITS = 22  #: rudder (rad), stern planes (rad), propeller (rpm)
PROPELLER = 25  #: d, rho, d^4, d^5, KT_0, KQ_0, KT slope, KQ slope, wake, thrust deduction, torque scale
INV_LAG = 36  #: 1 / T of the rudder, the stern planes, the propeller (1/s)
FULL_AXES = 39
MASS_INV = 40
QUAD = 76
SIZE = 292

_lift_drag = statement(hull.lift_drag)
_cross_flow = statement(hull.cross_flow)
_fin_angle = statement(fins.fin_angle)
_fin_drag = statement(fins.fin_drag)
_propeller_forces = statement(propeller.propeller_forces)
_propeller_rpm = statement(propeller.propeller_rpm)
_j1_entries = statement(rotations.j1_entries)
_rotate_back = statement(products.rotate_back)
_body_current_rate = statement(products.body_current_rate)


def pack(model) -> NDArray:
    """The numbers of a fin-and-propeller model (a :class:`~auvtrack.vehicles.remus.model.Remus100`), shape (SIZE,)."""
    p = np.zeros(SIZE)
    cross = model.cross_flow
    p[RHO:STRIPS + 1] = (model.rho, model.diameter, model.wing_area, model.cd0, cross._k, cross.half_length,
                         cross.dx, cross.strips)
    p[DAMPING:DAMPING + 6] = model.linear_damping
    p[DW:DW + 4] = restoring_numbers(model.weight, model.buoyancy, tuple(model.r_g.tolist()),
                                     tuple(model.r_b.tolist()))
    p[RUDDER_GAIN:PLANES_X + 1] = (model.rudder.gain, model.rudder.x, model.stern_planes.gain, model.stern_planes.x)
    p[LIMITS:LIMITS + 3] = model.limits
    pr = model.propeller
    d = pr.diameter
    p[PROPELLER:PROPELLER + 11] = (d, pr.rho, d**4, d**5, pr.kt0, pr.kq0, pr.kt_slope, pr.kq_slope, pr.wake,
                                   pr.thrust_deduction, pr.torque_scale)
    p[INV_LAG:INV_LAG + 3] = 1.0 / np.asarray(model.time_constants, dtype=float)
    p[FULL_AXES] = 1.0 if model.current_axes == "full" else 0.0
    p[MASS_INV:MASS_INV + 36] = np.asarray(model.mass_inverse, dtype=float).ravel()
    p[QUAD:QUAD + 216] = model._quadratic
    return p


@statement
def water(P, o, phi, theta, psi, p, q, r, vx, vy, vz, ax, ay, az):
    """The current in body axes (m/s) and its rate (m/s^2), a 6-tuple, for the inertial current v and its rate a.

    Turned by the heading only, ``Rz(psi)^T v`` with the rate ``(r v_c, -r u_c, 0)`` (as published), or,
    with ``P[o + FULL_AXES]``, by ``J1(eta)^T`` with ``d/dt J1^T v = J1^T v x omega + J1^T a`` (exact).
    """
    cp, sp = math.cos(psi), math.sin(psi)
    if P[o + FULL_AXES] == 0.0:
        uc, vc = cp * vx + sp * vy, -sp * vx + cp * vy
        return (uc, vc, vz, r * vc + cp * ax + sp * ay, -r * uc - sp * ax + cp * ay, az)
    R = _j1_entries(math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), cp, sp)
    c0, c1, c2 = _rotate_back(R, vx, vy, vz)
    r0, r1, r2 = _rotate_back(R, ax, ay, az)
    d0, d1, d2 = _body_current_rate(p, q, r, c0, c1, c2, r0, r1, r2)
    return (c0, c1, c2, d0, d1, d2)


@called
def hull_forces(P, o, phi, theta, ur, vr, wr, p, q, r):
    """Everything but the actuators and inertia, ``tau_hull - C nu_r - D nu_r - g``, a 6-tuple (N, N m).

    Hull lift and drag by angle of attack, cross-flow drag by strips, linear damping faded out in surge and
    sway with speed (``exp(-3 U_r)``), C(nu_r) nu_r with the published C_A entries zeroed, g(eta).
    """
    speed = math.sqrt(ur * ur + vr * vr + wr * wr)
    x_h, z_h = _lift_drag(ur, wr, speed, P[o + RHO], P[o + SPAN], P[o + AREA], P[o + CD0])
    y_cf, n_cf = _cross_flow(P[o + CROSS_K], P[o + HALF_LENGTH], P[o + DX], P[o + STRIPS], vr, r)
    fade = math.exp(-3.0 * speed)
    d = o + DAMPING
    c0, c1, c2, c3, c4, c5 = quadratic(P, o + QUAD, ur, vr, wr, p, q, r)
    g0, g1, g2, g3, g4, g5 = restoring(P[o + DW], P[o + MOMENTS], P[o + MOMENTS + 1], P[o + MOMENTS + 2],
                                       math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta))
    return (x_h - fade * P[d] * ur - c0 - g0, y_cf - fade * P[d + 1] * vr - c1 - g1, z_h - P[d + 2] * wr - c2 - g2,
            -P[d + 3] * p - c3 - g3, -P[d + 4] * q - c4 - g4, n_cf - P[d + 5] * r - c5 - g5)


@statement
def propeller_forces(P, o, n_rpm, speed):
    """The propeller's net surge force (N) and roll moment (N m) at n (rpm, as given) and vehicle speed U (m/s)."""
    k = o + PROPELLER
    return _propeller_forces(n_rpm, speed, P[k], P[k + 1], P[k + 2], P[k + 3], P[k + 4], P[k + 5], P[k + 6],
                             P[k + 7], P[k + 8], P[k + 9], P[k + 10])


@statement
def actuator_forces(P, o, u, v, w, ur, vr, wr, c0, c1, c2):
    """Generalised force of the fins and the propeller, a 6-tuple (N, N m), for the positions (rad, rad, rpm).

    ``(u, v, w)`` over ground set the propeller's advance speed, ``(ur, vr, wr)`` the flow over the fins;
    the positions are clipped to the limits here. Lift ``-gain U^2 delta`` (rudder: ``U_rh^2 = u_r^2 +
    v_r^2``; stern planes: ``U_rv^2 = u_r^2 + w_r^2``), drag ``-gain U^2 delta^2``, moments ``N = x_r Y``,
    ``M = -x_s Z``.
    """
    lim = o + LIMITS
    d_r = min(P[lim], max(-P[lim], c0))
    d_s = min(P[lim + 1], max(-P[lim + 1], c1))
    n = min(P[lim + 2], max(-P[lim + 2], c2))
    u_rh2, u_rv2 = ur * ur + vr * vr, ur * ur + wr * wr
    x_prop, k_prop = propeller_forces(P, o, n, math.sqrt(u * u + v * v + w * w))
    k_r, k_s = P[o + RUDDER_GAIN], P[o + PLANES_GAIN]
    y_r = -k_r * u_rh2 * d_r
    z_s = -k_s * u_rv2 * d_s
    x_fins = -k_r * u_rh2 * d_r * d_r - k_s * u_rv2 * d_s * d_s
    return (x_prop + x_fins, y_r, z_s, k_prop, -P[o + PLANES_X] * z_s, P[o + RUDDER_X] * y_r)


@called
def acceleration(P, o, phi, theta, psi, u, v, w, p, q, r, c0, c1, c2, vx, vy, vz, ax, ay, az):
    """``nu_dot = nu_c_dot + M^-1 (tau_act + hull_forces)`` of O over ground, a 6-tuple (m/s^2, rad/s^2).

    Attitude (rad) and velocity over ground (m/s, rad/s) of O; actual actuator positions (rad, rad, rpm,
    clipped here); the inertial current (m/s) and its rate (m/s^2).
    """
    uc, vc, wc, a0, a1, a2 = water(P, o, phi, theta, psi, p, q, r, vx, vy, vz, ax, ay, az)
    ur, vr, wr = u - uc, v - vc, w - wc
    h = hull_forces(P, o, phi, theta, ur, vr, wr, p, q, r)
    f = actuator_forces(P, o, u, v, w, ur, vr, wr, c0, c1, c2)
    out = _times(P, o + MASS_INV, (h[0] + f[0], h[1] + f[1], h[2] + f[2], h[3] + f[3], h[4] + f[4], h[5] + f[5]))
    return (out[0] + a0, out[1] + a1, out[2] + a2, out[3], out[4], out[5])


@statement
def allocate(P, o, u, v, w, ur, vr, wr, x_wanted, m_wanted, n_wanted):
    """Rudder and stern-plane angles (rad) and propeller speed (rpm) for a surge force X (N) and pitch and yaw
    moments M, N (N m), within the limits, and which were clipped: ``(delta_r, delta_s, n, sat_r, sat_s, sat_n)``.

    The fins from M and N at the present flow (``(ur, vr, wr)``: ``N = x_r Y_r``, ``M = -x_s Z_s``), then the
    propeller for the rest of X after the fins' drag, at the speed over ground ``(u, v, w)``.
    """
    u_rh2, u_rv2 = ur * ur + vr * vr, ur * ur + wr * wr
    lim = o + LIMITS
    k_r, k_s = P[o + RUDDER_GAIN], P[o + PLANES_GAIN]
    delta_r, sat_r = _fin_angle(k_r, P[lim], u_rh2, n_wanted / P[o + RUDDER_X])
    delta_s, sat_s = _fin_angle(k_s, P[lim + 1], u_rv2, -m_wanted / P[o + PLANES_X])
    fin_drag = _fin_drag(k_r, u_rh2, delta_r) + _fin_drag(k_s, u_rv2, delta_s)
    k = o + PROPELLER
    n_rpm, sat_n = _propeller_rpm(x_wanted - fin_drag, math.sqrt(u * u + v * v + w * w), P[lim + 2], P[k], P[k + 1],
                                  P[k + 2], P[k + 4], P[k + 6], P[k + 8], P[k + 9])
    return delta_r, delta_s, n_rpm, sat_r, sat_s, sat_n
