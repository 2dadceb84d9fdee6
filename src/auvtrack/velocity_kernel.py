"""The dynamic law (D1-D3 of :mod:`auvtrack.velocity_control`) on Python floats, for the integrator.

:func:`~auvtrack.velocity_control.kinematic_law_rate` and
:class:`~auvtrack.velocity_control.ComputedTorque` state the law with NumPy;
at this size (matrices of at most 6 x 6) NumPy's per-call overhead dominates,
and the right-hand side of a run calls the law 10^3 to 10^5 times. This kernel
evaluates the same formulas as straight-line arithmetic on floats, with the
masks, gains and the controller's ``M^-1`` and force basis G fixed at
construction. Tests check it against the NumPy statement at random states.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from operator import mul

import numpy as np
from numpy.typing import ArrayLike

from .actuation import Actuation
from .kinematics import j1_entries

__all__ = ["DynamicLawKernel", "invert_small"]

_TWO_PI = 2.0 * math.pi


def _dot(a, b) -> float:
    return sum(map(mul, a, b))


def invert_small(a: list[list[float]]) -> list[list[float]]:
    """Inverse of a k x k matrix given as lists (k <= 6): closed form up to 3 x 3, else Gauss-Jordan.

    Raises
    ------
    ZeroDivisionError
        If ``a`` is singular to working precision.
    """
    k = len(a)
    if k == 1:
        return [[1.0 / a[0][0]]]
    if k == 2:
        (p, q), (r, s) = a
        d = 1.0 / (p * s - q * r)
        return [[s * d, -q * d], [-r * d, p * d]]
    if k == 3:
        (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = a
        m0, m1, m2 = b1 * c2 - b2 * c1, b2 * c0 - b0 * c2, b0 * c1 - b1 * c0
        d = 1.0 / (a0 * m0 + a1 * m1 + a2 * m2)
        return [[m0 * d, (a2 * c1 - a1 * c2) * d, (a1 * b2 - a2 * b1) * d],
                [m1 * d, (a0 * c2 - a2 * c0) * d, (a2 * b0 - a0 * b2) * d],
                [m2 * d, (a1 * c0 - a0 * c1) * d, (a0 * b1 - a1 * b0) * d]]
    m = [list(row) + [1.0 if i == j else 0.0 for j in range(k)] for i, row in enumerate(a)]
    for col in range(k):
        piv = max(range(col, k), key=lambda i: abs(m[i][col]))
        if m[piv][col] == 0.0:
            raise ZeroDivisionError("singular matrix")
        m[col], m[piv] = m[piv], m[col]
        inv = 1.0 / m[col][col]
        row = [x * inv for x in m[col]]
        m[col] = row
        for i in range(k):
            if i != col and m[i][col] != 0.0:
                f = m[i][col]
                m[i] = [x - f * y for x, y in zip(m[i], row)]
    return [row[k:] for row in m]


class DynamicLawKernel:
    """V_adr (eq. 37-38) with its exact rate (D2) and the computed torque tau (D3), on floats.

    Parameters
    ----------
    actuation : Actuation
        Masks ha, he and the control point r_E (body axes, m).
    gain : sequence of float, shape (k,)
        Lambda, 1/s, one per controlled output.
    velocity_gain : sequence of float, shape (k,)
        K_v, 1/s, one per actuated velocity.
    mass_inv : array_like, shape (6, 6)
        Inverse of the controller's mass matrix M.
    basis : array_like, shape (6, k)
        G: the generalised forces available (orthonormal columns).
    """

    def __init__(self, actuation: Actuation, gain: Sequence[float], velocity_gain: Sequence[float],
                 mass_inv: ArrayLike, basis: ArrayLike):
        self.act = tuple(actuation.actuated)
        self.un = tuple(actuation.unactuated)
        self.ctl = tuple(actuation.controlled)
        self.lam = tuple(float(v) for v in gain)
        self.kv = tuple(float(v) for v in velocity_gain)
        self.r_e = tuple(actuation.control_point)
        self.is_angle = tuple(i >= 3 for i in self.ctl)
        m_inv = np.asarray(mass_inv, dtype=float)
        g = np.asarray(basis, dtype=float)
        self.m_inv_a = m_inv[list(self.act)].tolist()
        self.m_inv_u = m_inv[list(self.un)].tolist()
        self.basis = g.tolist()
        self._basis_cols = g.T.tolist()
        self.k = len(self.act)
        # Without unactuated velocities L = I: L M^-1 G is constant, factor it once.
        self._fixed = None
        if not self.un:
            self._fixed = np.linalg.inv(m_inv @ g).tolist()

    def __call__(self, eta: Sequence[float], nu_r: Sequence[float], eta_d: Sequence[float],
                 deta_d: Sequence[float], ddeta_d: Sequence[float], vc: Sequence[float], dvc: Sequence[float],
                 bias: Sequence[float]) -> tuple[list[float], list[float], list[float]]:
        """``(tau, v_adr, error)``: tau (6,) body axes, N and N m; V_adr (k,); eta_d - eta_E (k,).

        Arguments as in :func:`~auvtrack.velocity_control.kinematic_law_rate`,
        plus ``bias = C nu_r + D nu_r + g`` of the controller's model (6,).
        """
        px, py, pz, phi, th, psi = eta
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
        R = j1_entries(cf, sf, ct, st, math.cos(psi), math.sin(psi))
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
        ex, ey, ez = self.r_e
        u, v, w, p, q, r = nu_r
        cx, cy, cz = vc
        c0 = r00 * cx + r10 * cy + r20 * cz  # nu_c1 = J1^T v_c
        c1 = r01 * cx + r11 * cy + r21 * cz
        c2 = r02 * cx + r12 * cy + r22 * cz
        nu = (u + c0, v + c1, w + c2, p, q, r)
        tt, ic = st / ct, 1.0 / ct
        t01, t02, t21, t22 = sf * tt, cf * tt, sf * ic, cf * ic
        # P = J S: rows (R, -R S(r_E)) and (0, J2).
        rs = [(row[1] * ez - row[2] * ey, row[2] * ex - row[0] * ez, row[0] * ey - row[1] * ex) for row in R]  # R S(r)
        P = (
            (r00, r01, r02, -rs[0][0], -rs[0][1], -rs[0][2]),
            (r10, r11, r12, -rs[1][0], -rs[1][1], -rs[1][2]),
            (r20, r21, r22, -rs[2][0], -rs[2][1], -rs[2][2]),
            (0.0, 0.0, 0.0, 1.0, t01, t02),
            (0.0, 0.0, 0.0, 0.0, cf, -sf),
            (0.0, 0.0, 0.0, 0.0, t21, t22),
        )
        # Output of E, error (eq. 22) and the linearised law w (eq. 30).
        eta_e = (px + r00 * ex + r01 * ey + r02 * ez, py + r10 * ex + r11 * ey + r12 * ez,
                 pz + r20 * ex + r21 * ey + r22 * ez, phi, th, psi)
        act, un, ctl = self.act, self.un, self.ctl
        err, wv, wdot = [], [], []
        for i, lam, is_angle in zip(ctl, self.lam, self.is_angle):
            e = eta_d[i] - eta_e[i]
            if is_angle:
                e = math.remainder(e, _TWO_PI)
            err.append(e)
            wv.append(deta_d[i] + lam * e)
            wdot.append(ddeta_d[i] + lam * (deta_d[i] - _dot(P[i], nu)))
        rows = [P[i] for i in ctl]
        a_inv = invert_small([[row[j] for j in act] for row in rows])
        b_mat = [[row[j] for j in un] for row in rows]
        vu = [nu[j] for j in un]
        resid = [wi - _dot(brow, vu) for wi, brow in zip(wv, b_mat)]
        v_adt = [_dot(arow, resid) for arow in a_inv]  # eq. (37)
        # B_u = -A^-1 B, shape (k, m).
        b_cols = list(zip(*b_mat))
        coupling = [[-_dot(arow, bc) for bc in b_cols] for arow in a_inv]
        # d/dt P = (R S(omega), -R S(omega) S(r_E); 0, dJ2/dt).
        ro = [(row[1] * r - row[2] * q, row[2] * p - row[0] * r, row[0] * q - row[1] * p) for row in R]
        ros = [(row[1] * ez - row[2] * ey, row[2] * ex - row[0] * ez, row[0] * ey - row[1] * ex) for row in ro]
        dphi = p + t01 * q + t02 * r
        dth = cf * q - sf * r
        sec2 = ic * ic
        pdot = (
            ro[0] + (-ros[0][0], -ros[0][1], -ros[0][2]),
            ro[1] + (-ros[1][0], -ros[1][1], -ros[1][2]),
            ro[2] + (-ros[2][0], -ros[2][1], -ros[2][2]),
            (0.0, 0.0, 0.0, 0.0, cf * tt * dphi + sf * sec2 * dth, -sf * tt * dphi + cf * sec2 * dth),
            (0.0, 0.0, 0.0, 0.0, -sf * dphi, -cf * dphi),
            (0.0, 0.0, 0.0, 0.0, cf * ic * dphi + sf * st * sec2 * dth, -sf * ic * dphi + cf * st * sec2 * dth),
        )
        nu_hat = list(nu)
        for j, val in zip(act, v_adt):
            nu_hat[j] = val
        # nu_c_dot = (-omega x nu_c1 + J1^T dv_c/dt, 0).
        dx, dy, dz = dvc
        ncd = (r * c1 - q * c2 + r00 * dx + r10 * dy + r20 * dz,
               p * c2 - r * c0 + r01 * dx + r11 * dy + r21 * dz,
               q * c0 - p * c1 + r02 * dx + r12 * dy + r22 * dz, 0.0, 0.0, 0.0)
        ncd_u = [ncd[j] for j in un]
        g = [wd - _dot(pdot[i], nu_hat) - _dot(brow, ncd_u) for wd, i, brow in zip(wdot, ctl, b_mat)]
        drift = [_dot(arow, g) - ncd[j] for arow, j in zip(a_inv, act)]  # (D2)
        v_adr = [va - (nu[j] - nu_r[j]) for va, j in zip(v_adt, act)]  # eq. (38)
        # (D3): L M^-1 G w_f = drift + K_v (V_adr - nu_r[ha]) + L M^-1 n, L = E_a - B_u E_u.
        if un:
            mu_cols = list(zip(*self.m_inv_u))
            lm = [[x - _dot(cn, mc) for x, mc in zip(row, mu_cols)] for row, cn in zip(self.m_inv_a, coupling)]
        else:
            lm = self.m_inv_a
        rhs = [dr + kv * (va - nu_r[j]) + _dot(row, bias)
               for dr, kv, va, j, row in zip(drift, self.kv, v_adr, act, lm)]
        if self._fixed is not None:
            lmg_inv = self._fixed
        else:
            lmg_inv = invert_small([[_dot(row, gc) for gc in self._basis_cols] for row in lm])
        wf = [_dot(row, rhs) for row in lmg_inv]
        tau = [_dot(row, wf) for row in self.basis]
        return tau, v_adr, err
