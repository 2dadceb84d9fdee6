"""The kinematic law on floats: the CG velocities that make E track its reference (lecture eq. 21-37).

One statement, :func:`block_law`, compiled by Numba (:func:`~auvtrack.simulation.compiled.statement`):
:class:`~auvtrack.kinematics.law.KinematicController` calls it at every right-hand side of a single
run, and the sweep kernel (:mod:`auvtrack.sweeps._kernel_numba`) inlines the same function for its
blocks of runs. It covers the block case of eq. (37) (he takes E's position and the angles whole or
not at all: every case of the lecture); the exact general form for any other he stays in
:meth:`~auvtrack.kinematics.law.KinematicController._general`.

With the feedback ``u = deta_d + Lambda (eta_d - eta_E)`` (eq. 22-26) on the controlled blocks,

    nu = M_p J1^T u_p + M_a J2^-1 u_a + M_c d + M_w omega_u        (eq. 37, then the scatter to u..r)

where the (6, 3) matrices hold ``[Sh^-1, -Sh^-1 Shu]`` scattered to (u, v, w, p, q, r) (:func:`pack`),
``d`` is the linear drift ``J1^T v_c + nu_r[:3]`` (only its unactuated entries have columns) and
``omega_u`` the plant's own unactuated rates relative to the water (zero for the kinematic plant).

Parameters are read from ``P[b + i * s]`` for row ``i`` of the layout below: ``s = 1`` for one run,
``s = BLOCK`` for a kernel's transposed block of runs (column ``b``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from auvtrack.kinematics import products
from auvtrack.simulation.compiled import statement

__all__ = ["block_law", "pack", "LAW", "SIZE"]

TWO_PI = 2.0 * math.pi
#: Rows of the layout: gains of the controlled outputs [0:6] (in their order), r_E [6:9]; the law's four
#: (6, 3) matrices row-major from LAW: from J1^T u_p, from J2^-1 u_a, from the linear drift, from the
#: angular drift. (Rows 9 to LAW are the sweep kernel's: current, path, attitude, simulation.)
LAW = 64
#: LAW as an int64, not a literal: Numba compiles a callee once per literal value it is given
_AT_LAW = np.int64(LAW)
SIZE = LAW + 72

_point = statement(products.point)
_rotate_back = statement(products.rotate_back)
_body_rates = statement(products.body_rates)
_body_rates_as_printed = statement(products.body_rates_as_printed)


def pack(actuation, gain, out: NDArray | None = None) -> NDArray:
    """Gains, r_E and the law's matrices of ``actuation`` (masks, E) in the layout, shape (SIZE,) (or into ``out``).

    Parameters
    ----------
    actuation : Actuation
        Masks and control point (eq. 11-12, 35).
    gain : sequence of float
        Lambda, 1/s, one per controlled output.
    """
    a = actuation
    ctrl, act, unact = a.controlled, a.actuated, a.unactuated
    k, m = len(ctrl), len(unact)
    fp = np.zeros(SIZE) if out is None else out
    fp[0:k] = gain
    fp[6:9] = a.control_point
    # eq. (37): V_a = Sh^-1 (J[he, he]^-1 u) - Sh^-1 Shu V_u, then (V_a, V_u) scattered to (u, v, w, p, q, r)
    combine = np.eye(k + m)
    combine[:k, :k] = np.linalg.inv(a.sh)
    if m:
        combine[:k, k:] = -combine[:k, :k] @ a.shu
    order = act + unact
    g = combine[[order.index(j) for j in range(6)]]
    law = np.zeros((4, 6, 3))
    if a.he[0]:
        law[0] = g[:, 0:3]
    if a.he[3]:
        law[1] = g[:, 3 * a.he[0]:3 * a.he[0] + 3]
    for j, q in enumerate(unact):
        law[2 if q < 3 else 3][:, q % 3] = g[:, k + j]
    fp[LAW:LAW + 72] = law.ravel()
    return fp


@statement
def _add_times(P, b, s, o, z0, z1, z2, n):
    """``n + M z`` for the (6, 3) matrix M in rows o to o + 18 of the layout (row-major); n a 6-tuple."""
    return (n[0] + P[b + o * s] * z0 + P[b + (o + 1) * s] * z1 + P[b + (o + 2) * s] * z2,
            n[1] + P[b + (o + 3) * s] * z0 + P[b + (o + 4) * s] * z1 + P[b + (o + 5) * s] * z2,
            n[2] + P[b + (o + 6) * s] * z0 + P[b + (o + 7) * s] * z1 + P[b + (o + 8) * s] * z2,
            n[3] + P[b + (o + 9) * s] * z0 + P[b + (o + 10) * s] * z1 + P[b + (o + 11) * s] * z2,
            n[4] + P[b + (o + 12) * s] * z0 + P[b + (o + 13) * s] * z1 + P[b + (o + 14) * s] * z2,
            n[5] + P[b + (o + 15) * s] * z0 + P[b + (o + 16) * s] * z1 + P[b + (o + 17) * s] * z2)


@statement
def block_law(P, b, s, R, cf, sf, ct, st, x0, x1, x2, x3, x4, x5, eta_d, deta_d, d0, d1, d2, w0, w1, w2,
              has_pos, has_ang, printed, angular_drift):
    """The CG velocities over ground the law asks for, and the errors of E (eq. 22 and 37, block case).

    Parameters
    ----------
    P, b, s : array, int, int
        The layout's rows ``P[b + i * s]`` (:func:`pack`).
    R, cf, sf, ct, st
        J1 of the pose (:func:`~auvtrack.kinematics.rotations.j1_entries`), cos and sin of phi and theta.
    x0 .. x5 : float
        CG pose, inertial NED: m and rad.
    eta_d, deta_d : 6-tuples
        E's reference and its rate (m, rad; m/s, rad/s); only the controlled blocks are read.
    d0, d1, d2 : float
        Linear drift, body axes: ``J1^T v_c`` plus the plant's own linear velocity relative to the water, m/s.
    w0, w1, w2 : float
        The plant's angular velocity relative to the water, rad/s (read when ``angular_drift``).
    has_pos, has_ang, printed, angular_drift : bool
        E's position block controlled; the angle block controlled; the lecture program's J2^T for J2^-1
        (errata, bug 1); an unactuated angular velocity the plant has.

    Returns
    -------
    nu : 6-tuple
        (u, v, w, p, q, r) over ground, body axes (actuated: V_adt of eq. 37; unactuated: the drift).
    error : 6-tuple
        ``eta_d - eta_E`` (m, rad; angles wrapped to [-pi, pi]); zero on the blocks not controlled.
    """
    n = _add_times(P, b, s, LAW + 36, d0, d1, d2, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    if angular_drift:
        n = _add_times(P, b, s, LAW + 54, w0, w1, w2, n)
    ep0 = ep1 = ep2 = ea0 = ea1 = ea2 = 0.0
    g = 0
    if has_pos:
        e0, e1, e2 = _point(R, x0, x1, x2, P[b + 6 * s], P[b + 7 * s], P[b + 8 * s])  # E (eq. 5)
        ep0, ep1, ep2 = eta_d[0] - e0, eta_d[1] - e1, eta_d[2] - e2
        u0 = deta_d[0] + P[b] * ep0
        u1 = deta_d[1] + P[b + s] * ep1
        u2 = deta_d[2] + P[b + 2 * s] * ep2
        z0, z1, z2 = _rotate_back(R, u0, u1, u2)  # J1^T u_p
        n = _add_times(P, b, s, _AT_LAW, z0, z1, z2, n)
        g = 3
    if has_ang:
        ea0, ea1, ea2 = eta_d[3] - x3, eta_d[4] - x4, eta_d[5] - x5
        ea0 -= TWO_PI * np.rint(ea0 / TWO_PI)  # wrapped to [-pi, pi]
        ea1 -= TWO_PI * np.rint(ea1 / TWO_PI)
        ea2 -= TWO_PI * np.rint(ea2 / TWO_PI)
        ua = deta_d[3] + P[b + g * s] * ea0
        ub = deta_d[4] + P[b + (g + 1) * s] * ea1
        uc = deta_d[5] + P[b + (g + 2) * s] * ea2
        if printed:
            z0, z1, z2 = _body_rates_as_printed(cf, sf, ct, st, ua, ub, uc)
        else:
            z0, z1, z2 = _body_rates(cf, sf, ct, st, ua, ub, uc)  # J2^-1 u_a
        n = _add_times(P, b, s, LAW + 18, z0, z1, z2, n)
    return n, (ep0, ep1, ep2, ea0, ea1, ea2)
