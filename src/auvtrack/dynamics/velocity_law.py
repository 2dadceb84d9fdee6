"""The dynamic law on floats, compiled: V_adr (eq. 37-38), its exact rate (D2) and computed torque (D3).

One statement, :func:`dynamic_law`, for :class:`~auvtrack.dynamics.stages.VelocityStage` (a single
run calls it compiled at every right-hand side) and for the dynamic sweep kernel
(:mod:`auvtrack.sweeps._dynamic_numba`, which inlines it), and through :class:`DynamicLaw` for the law's
rate (:meth:`auvtrack.kinematics.law.KinematicController.rate`) and the check that the thrusters can steer
(:meth:`DynamicLaw.rest_system`). An independent NumPy statement of the same law (``tests/law_oracle.py``)
is what tests hold it to.

With ``P = (J S)[he, :]`` (rows of J1 and -J1 S(r_E) for E's position, of J2 for the angles) and the
velocity over ground ``nu = nu_r + (J1^T v_c, 0)``:

* ``w = deta_d + Lambda e``, ``A = P[:, ha]``, ``B = P[:, hu]``: ``V_adt = A^-1 (w - B nu[hu])`` (eq. 37);
* ``w_dot = ddeta_d + Lambda (deta_d - P nu)``; with ``nu_hat = nu`` but ``V_adt`` on ha,
  ``drift = A^-1 (w_dot - P_dot nu_hat - B nu_c_dot[hu]) - nu_c_dot[ha]`` (D2);
* ``L M^-1 = M^-1[ha] - B_u M^-1[hu]`` with ``B_u = -A^-1 B``; ``(L M^-1 G) w_f = drift + K_v (V_adr - nu_r[ha])
  + L M^-1 n`` and ``tau = G w_f`` (D3), ``n = C nu_r + D nu_r + g`` of the controller's model.

Layout (shared with the dynamic kernel): ``fp`` gains [0:6] (in the order of the controlled outputs),
r_E [6:9], K_v [23:29], the controller's M^-1 at ``MINV`` (36, row-major), the force basis G at
``BASIS`` (6 x 6 row-major, k columns used); ``ip`` k [2], m [3], controlled [6:12], unactuated
[12:18], actuated [28:34]. Scratch ``w`` (``W_SIZE``): inputs eta_d [0:6], deta_d [6:12], ddeta_d
[12:18], n [20:26], v_c [52:55] and dv_c/dt [55:58] (inertial); outputs tau [26:32], V_adr [58:64],
errors [IERR:IERR + 6], the drift of (D2) [DRIFT:DRIFT + 6], B_u [372:408] (k rows of stride 6), L M^-1 G
[336:372] (k rows of stride 6).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from auvtrack.errors import SimulationFailed
from auvtrack.kinematics import products, rotations
from auvtrack.simulation.compiled import called, statement

__all__ = ["DynamicLaw", "LawRate", "dynamic_law", "invert", "pack", "MINV", "BASIS", "W_SIZE", "TAU", "VADR", "IERR",
           "DRIFT", "N_FP", "N_IP"]

TWO_PI = 2.0 * math.pi
#: Offsets in fp: the controller's M^-1 (its model packed at 212, M^-1 36 further), the force basis.
MINV, BASIS = 212 + 36, 360
N_FP, N_IP = 508, 40
W_SIZE = 512
TAU, VADR, IERR, DRIFT = 26, 58, 408, 414
#: Scratch: N [64:100], N_dot [100:136], inverses [136:172], Gauss-Jordan [172:244], law vectors [250:300],
#: L M^-1 [300:336], L M^-1 G [336:372], coupling [372:408].
_N, _ND, _INV, _GJ, _V, _LM, _LMG, _CPL = 64, 100, 136, 172, 250, 300, 336, 372

_rotate_back = statement(products.rotate_back)
_euler_rates = statement(products.euler_rates)
_body_current_rate = statement(products.body_current_rate)
_j2_entries = statement(rotations.j2_entries)
_j2_rate_entries = statement(rotations.j2_rate_entries)


def pack(actuation, gain, velocity_gain, mass_inv: NDArray, basis: NDArray,
         ip: NDArray | None = None, fp: NDArray | None = None) -> tuple[NDArray, NDArray]:
    """``(ip, fp)`` of the law for these masks, gains (k,), K_v (k,), M^-1 (6, 6) and G (6, k); or into given arrays."""
    a = actuation
    ip = np.zeros(N_IP, np.int64) if ip is None else ip
    fp = np.zeros(N_FP) if fp is None else fp
    ctrl, act, unact = a.controlled, a.actuated, a.unactuated
    k, m = len(ctrl), len(unact)
    ip[2], ip[3] = k, m
    ip[6:6 + k] = ctrl
    ip[12:12 + m] = unact
    ip[28:28 + k] = act
    fp[0:k] = gain
    fp[6:9] = a.control_point
    fp[23:23 + k] = velocity_gain
    fp[MINV:MINV + 36] = np.asarray(mass_inv, dtype=float).ravel()
    g = np.zeros((6, 6))
    g[:, :k] = basis
    fp[BASIS:BASIS + 36] = g.ravel()
    return ip, fp


@statement
def invert(w, a, k, inv):
    """Inverse of the k x k matrix at w[a:] (row stride 6) into w[inv:] (stride 6), Gauss-Jordan with pivoting.

    Returns False when it is singular.
    """
    g = _GJ
    for i in range(k):
        for j in range(k):
            w[g + 12 * i + j] = w[a + 6 * i + j]
            w[g + 12 * i + k + j] = 1.0 if i == j else 0.0
    for col in range(k):
        piv, best = col, abs(w[g + 12 * col + col])
        for i in range(col + 1, k):
            if abs(w[g + 12 * i + col]) > best:
                piv, best = i, abs(w[g + 12 * i + col])
        if best == 0.0:
            return False
        if piv != col:
            for j in range(2 * k):
                w[g + 12 * col + j], w[g + 12 * piv + j] = w[g + 12 * piv + j], w[g + 12 * col + j]
        d = 1.0 / w[g + 12 * col + col]
        for j in range(2 * k):
            w[g + 12 * col + j] *= d
        for i in range(k):
            f = w[g + 12 * i + col]
            if i != col and f != 0.0:
                for j in range(2 * k):
                    w[g + 12 * i + j] -= f * w[g + 12 * col + j]
    for i in range(k):
        for j in range(k):
            w[inv + 6 * i + j] = w[g + 12 * i + k + j]
    return True


@called
def dynamic_law(x, R, cf, sf, ct, st, ip, fp, w):
    """tau (body axes, N, N m) into w[TAU:TAU + 6], V_adr into w[VADR:], errors into w[IERR:], for x = (eta, nu_r).

    ``R, cf, sf, ct, st``: J1 of the pose and cos/sin of phi, theta (the caller's). Returns False when A
    or L M^-1 G is singular.
    """
    p, q, r = x[9], x[10], x[11]
    ex, ey, ez = fp[6], fp[7], fp[8]
    V = _V
    c0, c1, c2 = _rotate_back(R, w[52], w[53], w[54])  # nu_c1 = J1^T v_c [V:V+3]
    a0, a1, a2 = _rotate_back(R, w[55], w[56], w[57])
    w[V], w[V + 1], w[V + 2] = c0, c1, c2
    for j in range(6):  # nu over ground [V+3:V+9]
        w[V + 3 + j] = x[6 + j] + (w[V + j] if j < 3 else 0.0)
    w[V + 9], w[V + 10], w[V + 11] = _body_current_rate(p, q, r, c0, c1, c2, a0, a1, a2)  # nu_c_dot [V+9:V+12]
    dphi, dth, _ = _euler_rates(cf, sf, ct, st, p, q, r)
    J2 = _j2_entries(cf, sf, ct, st)
    dJ2 = _j2_rate_entries(cf, sf, ct, st, dphi, dth)
    k, m = ip[2], ip[3]
    for n in range(k):
        i = ip[6 + n]
        if i < 3:
            r0, r1, r2 = R[i]
            # row i of P = J S: (R, -R S(r_E)); of P_dot: (R S(omega), -R S(omega) S(r_E))
            o0, o1, o2 = r1 * r - r2 * q, r2 * p - r0 * r, r0 * q - r1 * p
            row = (r0, r1, r2, -(r1 * ez - r2 * ey), -(r2 * ex - r0 * ez), -(r0 * ey - r1 * ex))
            drow = (o0, o1, o2, -(o1 * ez - o2 * ey), -(o2 * ex - o0 * ez), -(o0 * ey - o1 * ex))
            e = w[i] - (x[i] + r0 * ex + r1 * ey + r2 * ez)
        else:
            j0, j1, j2 = J2[i - 3]
            d0, d1, d2 = dJ2[i - 3]
            row = (0.0, 0.0, 0.0, j0, j1, j2)
            drow = (0.0, 0.0, 0.0, d0, d1, d2)
            e = w[i] - x[i]
            e -= TWO_PI * np.rint(e / TWO_PI)  # wrapped to [-pi, pi]
        pn = 0.0
        for j in range(6):
            w[_N + 6 * n + j] = row[j]
            w[_ND + 6 * n + j] = drow[j]
            pn += row[j] * w[V + 3 + j]
        w[IERR + n] = e
        lam = fp[n]
        w[V + 12 + n] = w[6 + i] + lam * e  # w of eq. (37)
        w[V + 18 + n] = w[12 + i] + lam * (w[6 + i] - pn)  # its rate
        for a in range(k):
            w[_LMG + 6 * n + a] = row[ip[28 + a]]  # A, held in the L M^-1 G block for now
    if not invert(w, _LMG, k, _INV):
        return False
    # resid = w - B V_u; V_adt = A^-1 resid; nu_hat; B_u = -A^-1 B
    for n in range(k):
        s = w[V + 12 + n]
        for b in range(m):
            s -= w[_N + 6 * n + ip[12 + b]] * w[V + 3 + ip[12 + b]]
        w[V + 24 + n] = s
    for n in range(k):
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 24 + a]
        w[V + 30 + n] = s  # V_adt
        for b in range(m):
            s2 = 0.0
            for a in range(k):
                s2 += w[_INV + 6 * n + a] * w[_N + 6 * a + ip[12 + b]]
            w[_CPL + 6 * n + b] = -s2
    for j in range(6):
        w[V + 36 + j] = w[V + 3 + j]
    for n in range(k):
        w[V + 36 + ip[28 + n]] = w[V + 30 + n]
    # drift a = A^-1 (w_dot - N_dot nu_hat - B nu_c_dot[hu]) - nu_c_dot[ha]; rhs of (D3)
    for n in range(k):
        s = w[V + 18 + n]
        for j in range(6):
            s -= w[_ND + 6 * n + j] * w[V + 36 + j]
        for b in range(m):
            jb = ip[12 + b]
            s -= w[_N + 6 * n + jb] * (w[V + 9 + jb] if jb < 3 else 0.0)
        w[V + 24 + n] = s
    for n in range(k):
        ja = ip[28 + n]
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 24 + a]
        drift = s - (w[V + 9 + ja] if ja < 3 else 0.0)
        v_adr = w[V + 30 + n] - (w[V + ja] if ja < 3 else 0.0)
        w[VADR + n] = v_adr
        w[DRIFT + n] = drift
        total = drift + fp[23 + n] * (v_adr - x[6 + ja])
        for i in range(6):  # L M^-1 = M^-1[ha] - B_u M^-1[hu] (controller's model)
            lm = fp[MINV + 6 * ja + i]
            for b in range(m):
                lm -= w[_CPL + 6 * n + b] * fp[MINV + 6 * ip[12 + b] + i]
            w[_LM + 6 * n + i] = lm
            total += lm * w[20 + i]
        w[V + 42 + n] = total
    for n in range(k):
        for a in range(k):
            s = 0.0
            for i in range(6):
                s += w[_LM + 6 * n + i] * fp[BASIS + 6 * i + a]
            w[_LMG + 6 * n + a] = s
    if not invert(w, _LMG, k, _INV):
        return False
    for n in range(k):
        s = 0.0
        for a in range(k):
            s += w[_INV + 6 * n + a] * w[V + 42 + a]
        w[V + 30 + n] = s  # w_f
    for i in range(6):
        s = 0.0
        for a in range(k):
            s += fp[BASIS + 6 * i + a] * w[V + 30 + a]
        w[TAU + i] = s
    return True


class LawRate(NamedTuple):
    """The kinematic law and its total time derivative at one instant (eq. 37-38, D2).

    Attributes
    ----------
    v_adr : ndarray, shape (k,)
        Actuated velocities of O relative to the water, body axes (eq. 38).
    drift : ndarray, shape (k,)
        ``a(t, x)``: the part of dV_adr/dt that does not depend on the
        unactuated accelerations, m/s^2 and rad/s^2.
    coupling : ndarray, shape (k, 6 - k)
        ``B_u = -A^-1 B``: dV_adr/dt = drift + coupling @ nu_r_dot[hu].
    error : ndarray, shape (k,)
        ``eta_d - eta_E`` on the controlled outputs (eq. 22), angles wrapped.
    """

    v_adr: NDArray
    drift: NDArray
    coupling: NDArray
    error: NDArray


class DynamicLaw:
    """The compiled statement :func:`dynamic_law` for one law's numbers: ``(tau, v_adr, error)`` from the state.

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

    def __init__(self, actuation, gain: Sequence[float], velocity_gain: Sequence[float], mass_inv, basis):
        self.ip, self.fp = pack(actuation, gain, velocity_gain, mass_inv, basis)
        self.k = len(actuation.actuated)
        self.m = len(actuation.unactuated)
        self._w = np.zeros(W_SIZE)
        self._x = np.zeros(12)
        # Load (or compile) the statement now, so that no run's wall-time budget pays for it.
        dynamic_law(self._x, rotations.j1_entries(1.0, 0.0, 1.0, 0.0, 1.0, 0.0), 1.0, 0.0, 1.0, 0.0, self.ip, self.fp,
                    self._w)

    def __call__(self, eta: Sequence[float], nu_r: Sequence[float], eta_d: Sequence[float],
                 deta_d: Sequence[float], ddeta_d: Sequence[float], vc: Sequence[float], dvc: Sequence[float],
                 bias: Sequence[float], t: float = math.nan,
                 rotation=None) -> tuple[list[float], list[float], list[float]]:
        """``(tau, v_adr, error)``: tau (6,) body axes, N and N m; V_adr (k,); eta_d - eta_E (k,).

        ``eta`` and ``nu_r`` (6 each): pose (NED, m, rad) and velocity relative to the water (body axes);
        the reference ``eta_d`` and its first two derivatives (6 each); the current ``vc`` and its rate
        ``dvc`` (inertial, 3 each); ``bias = C nu_r + D nu_r + g`` of the controller's model (6). ``t``
        (s) only names the time in the error raised when the law is singular there. ``rotation``: J1 given
        as entries (a quaternion plant's R(q), :mod:`auvtrack.dynamics.quaternion`; valid when no angle is
        controlled, the J2 rows being the angles'), else J1 of ``eta``'s angles.
        """
        w, xs = self._w, self._x
        w[0:6], w[6:12], w[12:18], w[20:26], w[52:55], w[55:58] = eta_d, deta_d, ddeta_d, bias, vc, dvc
        xs[0:6], xs[6:12] = eta[:6], nu_r[:6]
        phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        R = rotations.j1_entries(cf, sf, ct, st, math.cos(psi), math.sin(psi)) if rotation is None else rotation
        if not dynamic_law(xs, R, cf, sf, ct, st, self.ip, self.fp, w):
            raise SimulationFailed(f"the dynamic law is singular at t = {t:.6g} s: (J S)[he, ha] or L M^-1 G cannot "
                                   f"be inverted at (phi, theta) = ({phi:.4g}, {theta:.4g}) rad")
        k = self.k
        return w[TAU:TAU + 6].tolist(), w[VADR:VADR + k].tolist(), w[IERR:IERR + k].tolist()

    def rate(self, eta: Sequence[float], nu_r: Sequence[float], eta_d: Sequence[float], deta_d: Sequence[float],
             ddeta_d: Sequence[float], vc: Sequence[float], dvc: Sequence[float], t: float = math.nan) -> LawRate:
        """V_adr (eq. 38), the drift of its rate and B_u (D2), and the errors, at one instant.

        Arguments as for :meth:`__call__` (the bias does not enter the rate). Raises SimulationFailed when
        (J S)[he, ha] is singular there.
        """
        self(eta, nu_r, eta_d, deta_d, ddeta_d, vc, dvc, (0.0,) * 6, t)
        w, k, m = self._w, self.k, self.m
        coupling = w[_CPL:_CPL + 6 * k].reshape(k, 6)[:, :m].copy() if k else np.zeros((0, m))
        return LawRate(w[VADR:VADR + k].copy(), w[DRIFT:DRIFT + k].copy(), coupling, w[IERR:IERR + k].copy())

    def rest_system(self) -> NDArray | None:
        """``L M^-1 G`` of (D3) at rest (zero pose and velocities), shape (k, k); None when the law's A,
        (J S)[he, ha], is singular there (then nothing is solvable)."""
        w, xs, k = self._w, self._x, self.k
        w[:] = 0.0
        xs[:] = 0.0
        identity = rotations.j1_entries(1.0, 0.0, 1.0, 0.0, 1.0, 0.0)
        solved = dynamic_law(xs, identity, 1.0, 0.0, 1.0, 0.0, self.ip, self.fp, w)
        # L M^-1 (full row rank when formed) is zero only if the law stopped at A, before forming it
        if not solved and not np.any(w[_LM:_LM + 6 * k]):
            return None
        return w[_LMG:_LMG + 6 * k].reshape(k, 6)[:, :k].copy() if k else np.zeros((0, 0))
