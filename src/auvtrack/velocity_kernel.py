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

import numpy as np
from numpy.typing import ArrayLike

from .actuation import Actuation
from .kinematics import j1_entries

__all__ = ["DynamicLawKernel", "solve_small"]

_TWO_PI = 2.0 * math.pi


def solve_small(a: list[list[float]], b: list[list[float]]) -> list[list[float]]:
    """Solve ``a x = b`` by Gaussian elimination with partial pivoting, on lists.

    Parameters
    ----------
    a : list of k lists of k floats
        Square matrix (copied, not modified).
    b : list of k lists of c floats
        Right-hand sides, one column each.

    Returns
    -------
    list of k lists of c floats

    Raises
    ------
    ZeroDivisionError
        If ``a`` is singular to working precision.
    """
    k = len(a)
    m = [list(a[i]) + list(b[i]) for i in range(k)]
    width = len(m[0]) if k else 0
    for col in range(k):
        piv = max(range(col, k), key=lambda i: abs(m[i][col]))
        if m[piv][col] == 0.0:
            raise ZeroDivisionError("singular matrix")
        if piv != col:
            m[col], m[piv] = m[piv], m[col]
        row = m[col]
        inv = 1.0 / row[col]
        for i in range(col + 1, k):
            r = m[i]
            f = r[col] * inv
            if f != 0.0:
                for j in range(col, width):
                    r[j] -= f * row[j]
    x = [[0.0] * (width - k) for _ in range(k)]
    for i in range(k - 1, -1, -1):
        row = m[i]
        inv = 1.0 / row[i]
        xi = x[i]
        for c in range(width - k):
            acc = row[k + c]
            for j in range(i + 1, k):
                acc -= row[j] * x[j][c]
            xi[c] = acc * inv
    return x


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
            row = P[i]
            wdot.append(ddeta_d[i] + lam * (deta_d[i] - sum(row[j] * nu[j] for j in range(6))))
        rows = [P[i] for i in ctl]
        a_mat = [[row[j] for j in act] for row in rows]
        b_mat = [[row[j] for j in un] for row in rows]
        vu = [nu[j] for j in un]
        rhs = [[wv[i] - sum(b_mat[i][c] * vu[c] for c in range(len(un)))] + [-x for x in b_mat[i]]
               for i in range(len(ctl))]
        sol = solve_small(a_mat, rhs)
        v_adt = [s[0] for s in sol]
        coupling = [s[1:] for s in sol]  # B_u = -A^-1 B
        # d/dt P = (R S(omega), -R S(omega) S(r_E); 0, dJ2/dt).
        ro = [(row[1] * r - row[2] * q, row[2] * p - row[0] * r, row[0] * q - row[1] * p) for row in R]
        ros = [(row[1] * ez - row[2] * ey, row[2] * ex - row[0] * ez, row[0] * ey - row[1] * ex) for row in ro]
        dphi = p + t01 * q + t02 * r
        dth = cf * q - sf * r
        sec2 = ic * ic
        d01 = cf * tt * dphi + sf * sec2 * dth
        d02 = -sf * tt * dphi + cf * sec2 * dth
        d21 = cf * ic * dphi + sf * st * sec2 * dth
        d22 = -sf * ic * dphi + cf * st * sec2 * dth
        pdot = (
            ro[0] + (-ros[0][0], -ros[0][1], -ros[0][2]),
            ro[1] + (-ros[1][0], -ros[1][1], -ros[1][2]),
            ro[2] + (-ros[2][0], -ros[2][1], -ros[2][2]),
            (0.0, 0.0, 0.0, 0.0, d01, d02),
            (0.0, 0.0, 0.0, 0.0, -sf * dphi, -cf * dphi),
            (0.0, 0.0, 0.0, 0.0, d21, d22),
        )
        nu_hat = list(nu)
        for j, val in zip(act, v_adt):
            nu_hat[j] = val
        # nu_c_dot = (-omega x nu_c1 + J1^T dv_c/dt, 0).
        dx, dy, dz = dvc
        ncd = (r * c1 - q * c2 + r00 * dx + r10 * dy + r20 * dz,
               p * c2 - r * c0 + r01 * dx + r11 * dy + r21 * dz,
               q * c0 - p * c1 + r02 * dx + r12 * dy + r22 * dz, 0.0, 0.0, 0.0)
        g = []
        for n, i in enumerate(ctl):
            prow = pdot[i]
            acc = wdot[n] - sum(prow[j] * nu_hat[j] for j in range(6))
            brow = b_mat[n]
            for c, j in enumerate(un):
                acc -= brow[c] * ncd[j]
            g.append(acc)
        # drift = A^-1 g - nu_c_dot[ha]
        ag = solve_small(a_mat, [[x] for x in g])
        drift = [ag[n][0] - ncd[j] for n, j in enumerate(act)]
        v_adr = [v_adt[n] - (nu[j] - nu_r[j]) for n, j in enumerate(act)]
        # (D3): L M^-1 G w_f = drift + K_v (V_adr - nu_r[ha]) + L M^-1 n, L = E_a - B_u E_u.
        k = self.k
        lm = [list(row) for row in self.m_inv_a]
        if un:
            mu = self.m_inv_u
            for n in range(k):
                cn = coupling[n]
                row = lm[n]
                for c in range(len(un)):
                    f = cn[c]
                    if f != 0.0:
                        murow = mu[c]
                        for j in range(6):
                            row[j] -= f * murow[j]
        basis = self.basis
        rhs2 = []
        for n, j in enumerate(act):
            row = lm[n]
            rhs2.append(drift[n] + self.kv[n] * (v_adr[n] - nu_r[j]) + sum(row[i] * bias[i] for i in range(6)))
        if self._fixed is not None:
            fixed = self._fixed
            wf = [sum(fixed[n][i] * rhs2[i] for i in range(k)) for n in range(k)]
        else:
            lmg = [[sum(row[i] * basis[i][c] for i in range(6)) for c in range(k)] for row in lm]
            wf = [x[0] for x in solve_small(lmg, [[x] for x in rhs2])]
        tau = [sum(basis[i][c] * wf[c] for c in range(k)) for i in range(6)]
        return tau, v_adr, err
