"""The dynamic law (D1-D3 of :mod:`auvtrack.dynamics.computed_torque`) on Python floats, for the integrator.

:func:`auvtrack.dynamics.computed_torque.kinematic_law_rate` and
:class:`~auvtrack.dynamics.computed_torque.ComputedTorque` state the law with NumPy;
at this size (matrices of at most 6 x 6) NumPy's per-call overhead dominates,
and the right-hand side of a run calls the law 10^3 to 10^5 times. This kernel
evaluates the same formulas as straight-line arithmetic on floats: at
construction it writes the source of one function specialised to the masks,
E's position, the gains, the controller's ``M^-1`` and the force basis G
(constants inlined, products with known zeros left out, 3 x 3 inverses in closed
form), and compiles it.
Tests check it against the NumPy statement at random states.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from auvtrack.kinematics.actuation import Actuation
from auvtrack.kinematics.rotations import j1_entries

__all__ = ["DynamicLawKernel", "invert_small", "generate"]

_TWO_PI = 2.0 * math.pi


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


def _s(x) -> str:
    return repr(x) if isinstance(x, float) else x


def _mul(a, b):
    """Product of two symbols (floats known now, or names/expressions known at run time)."""
    if isinstance(a, float) and isinstance(b, float):
        return a * b
    if (isinstance(a, float) and a == 0.0) or (isinstance(b, float) and b == 0.0):
        return 0.0
    if isinstance(a, float) and a == 1.0:
        return b
    if isinstance(b, float) and b == 1.0:
        return a
    return f"{_s(a)}*{_s(b)}"


def _sum(terms):
    """Sum of symbols, constants folded and zeros left out; a compound sum is parenthesised."""
    const = sum(t for t in terms if isinstance(t, float))
    rest = [t for t in terms if not isinstance(t, float)]
    if not rest:
        return float(const)
    if const != 0.0:
        rest.append(repr(const))
    return rest[0] if len(rest) == 1 else "(" + " + ".join(rest) + ")"


def _neg(a):
    return -a if isinstance(a, float) else f"(-{a})"


def _dot(a, b):
    return _sum([_mul(x, y) for x, y in zip(a, b)])


class _Source:
    """Straight-line source being written: temporaries for every compound value."""

    def __init__(self):
        self.lines: list[str] = []
        self.count = 0

    def let(self, expr, name: str | None = None):
        """Bind ``expr`` to a fresh local (or ``name``); a constant stays a constant."""
        if isinstance(expr, float) and name is None:
            return expr
        name = name or f"_{self.count}"
        self.count += 1
        self.lines.append(f"{name} = {_s(expr)}")
        return name

    def matvec(self, m, v):
        return [self.let(_dot(row, v)) for row in m]

    def inverse(self, a):
        """Symbols of ``a^-1``: closed form up to 3 x 3, else a run-time Gauss-Jordan."""
        k = len(a)
        if k == 1:
            return [[self.let(f"1.0 / {_s(a[0][0])}")]]
        if k == 2:
            (p, q), (r, s) = a
            d = self.let(f"1.0 / {_s(_sum([_mul(p, s), _neg(_mul(q, r))]))}")
            return [[self.let(_mul(s, d)), self.let(_neg(_mul(q, d)))],
                    [self.let(_neg(_mul(r, d))), self.let(_mul(p, d))]]
        if k == 3:
            (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = a
            def minor(x, y, z, w):
                return self.let(_sum([_mul(x, y), _neg(_mul(z, w))]))
            m = [[minor(b1, c2, b2, c1), minor(a2, c1, a1, c2), minor(a1, b2, a2, b1)],
                 [minor(b2, c0, b0, c2), minor(a0, c2, a2, c0), minor(a2, b0, a0, b2)],
                 [minor(b0, c1, b1, c0), minor(a1, c0, a0, c1), minor(a0, b1, a1, b0)]]
            d = self.let(f"1.0 / {_s(_sum([_mul(a0, m[0][0]), _mul(a1, m[1][0]), _mul(a2, m[2][0])]))}")
            return [[self.let(_mul(x, d)) for x in row] for row in m]
        name = self.let("invert_small([" + ", ".join("[" + ", ".join(_s(x) for x in row) + "]" for row in a) + "])")
        return [[f"{name}[{i}][{j}]" for j in range(k)] for i in range(k)]


def generate(act, un, ctl, r_e, lam, kv, m_inv, basis, fixed) -> str:
    """Source of ``law(eta, nu_r, eta_d, deta_d, ddeta_d, vc, dvc, bias) -> (tau, v_adr, err)``."""
    src = _Source()
    L = src.lines
    L += ["px, py, pz, phi, th, psi = eta", "u, v, w, p, q, r = nu_r", "cx, cy, cz = vc", "dx, dy, dz = dvc",
          "b0, b1, b2, b3, b4, b5 = bias", "cf, sf, ct, st = cos(phi), sin(phi), cos(th), sin(th)",
          "(r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = j1_entries(cf, sf, ct, st, cos(psi), sin(psi))",
          "tt = st / ct", "ic = 1.0 / ct", "sec2 = ic * ic", "t01 = sf * tt", "t02 = cf * tt", "t21 = sf * ic",
          "t22 = cf * ic", "dphi = p + t01 * q + t02 * r", "dth = cf * q - sf * r"]
    nu_r = ["u", "v", "w", "p", "q", "r"]
    bias = [f"b{i}" for i in range(6)]
    R = [[f"r{i}{j}" for j in range(3)] for i in range(3)]
    ex, ey, ez = (float(c) for c in r_e)
    S = [[0.0, -ez, ey], [ez, 0.0, -ex], [-ey, ex, 0.0]]
    cols = [[R[0][j], R[1][j], R[2][j]] for j in range(3)]  # rows of J1^T
    c = [src.let(_dot(col, ["cx", "cy", "cz"])) for col in cols]  # nu_c1 = J1^T v_c
    nu = [src.let(_sum([nu_r[j], c[j]])) for j in range(3)] + nu_r[3:]
    rs = [[src.let(_dot(R[i], [S[0][j], S[1][j], S[2][j]])) for j in range(3)] for i in range(3)]
    P = [R[i] + [_neg(x) for x in rs[i]] for i in range(3)]
    P += [[0.0, 0.0, 0.0, 1.0, "t01", "t02"], [0.0, 0.0, 0.0, 0.0, "cf", "(-sf)"], [0.0, 0.0, 0.0, 0.0, "t21", "t22"]]
    pos = ["px", "py", "pz"]
    ang = ["phi", "th", "psi"]
    err, wv, wdot = [], [], []
    for n, (i, gain) in enumerate(zip(ctl, lam)):
        e_expr = _sum([f"eta_d[{i}]", _neg(_sum([pos[i]] + [_mul(R[i][j], float(r_e[j])) for j in range(3)]))]) \
            if i < 3 else f"(eta_d[{i}] - {ang[i - 3]})"
        e = src.let(e_expr, f"e{n}")
        if i >= 3:
            L.append(f"e{n} = remainder(e{n}, TWO_PI)")
        err.append(e)
        wv.append(src.let(_sum([f"deta_d[{i}]", _mul(float(gain), e)])))
        wdot.append(src.let(_sum([f"ddeta_d[{i}]", _mul(float(gain), _sum([f"deta_d[{i}]", _neg(_dot(P[i], nu))]))])))
    a_mat = [[P[i][j] for j in act] for i in ctl]
    b_mat = [[P[i][j] for j in un] for i in ctl]
    a_inv = src.inverse(a_mat)
    vu = [nu[j] for j in un]
    resid = [src.let(_sum([wv[n], _neg(_dot(b_mat[n], vu))])) for n in range(len(ctl))]
    v_adt = src.matvec(a_inv, resid)  # eq. (37)
    b_cols = [[row[cidx] for row in b_mat] for cidx in range(len(un))]
    coupling = [[src.let(_neg(_dot(arow, bc))) for bc in b_cols] for arow in a_inv]  # B_u = -A^-1 B
    # d/dt P = (R S(omega), -R S(omega) S(r_E); 0, dJ2/dt).
    ro = [[src.let(_sum([_mul(R[i][1], "r"), _neg(_mul(R[i][2], "q"))])),
           src.let(_sum([_mul(R[i][2], "p"), _neg(_mul(R[i][0], "r"))])),
           src.let(_sum([_mul(R[i][0], "q"), _neg(_mul(R[i][1], "p"))]))] for i in range(3)]
    ros = [[src.let(_dot(ro[i], [S[0][j], S[1][j], S[2][j]])) for j in range(3)] for i in range(3)]
    pdot = [ro[i] + [_neg(x) for x in ros[i]] for i in range(3)]
    pdot += [[0.0, 0.0, 0.0, 0.0, "(cf * tt * dphi + sf * sec2 * dth)", "(-sf * tt * dphi + cf * sec2 * dth)"],
             [0.0, 0.0, 0.0, 0.0, "(-sf * dphi)", "(-cf * dphi)"],
             [0.0, 0.0, 0.0, 0.0, "(cf * ic * dphi + sf * st * sec2 * dth)",
              "(-sf * ic * dphi + cf * st * sec2 * dth)"]]
    nu_hat = list(nu)
    for j, val in zip(act, v_adt):
        nu_hat[j] = val
    ncd = [src.let(_sum([_mul("r", c[1]), _neg(_mul("q", c[2])), _dot(cols[0], ["dx", "dy", "dz"])])),
           src.let(_sum([_mul("p", c[2]), _neg(_mul("r", c[0])), _dot(cols[1], ["dx", "dy", "dz"])])),
           src.let(_sum([_mul("q", c[0]), _neg(_mul("p", c[1])), _dot(cols[2], ["dx", "dy", "dz"])])), 0.0, 0.0, 0.0]
    ncd_u = [ncd[j] for j in un]
    gv = [src.let(_sum([wdot[n], _neg(_dot(pdot[i], nu_hat)), _neg(_dot(b_mat[n], ncd_u))])) for n, i in enumerate(ctl)]
    drift = [src.let(_sum([_dot(arow, gv), _neg(ncd[j])])) for arow, j in zip(a_inv, act)]  # (D2)
    v_adr = [src.let(_sum([va, _neg(c[j])]) if j < 3 else va) for va, j in zip(v_adt, act)]  # eq. (38)
    m_a = [[float(x) for x in m_inv[j]] for j in act]
    m_u = [[float(x) for x in m_inv[j]] for j in un]
    lm = [[src.let(_sum([m_a[n][i], _neg(_dot(coupling[n], [row[i] for row in m_u]))])) for i in range(6)]
          for n in range(len(act))]  # L M^-1, L = E_a - B_u E_u
    rhs = [src.let(_sum([drift[n], _mul(float(kv[n]), _sum([v_adr[n], _neg(nu_r[j])])), _dot(lm[n], bias)]))
           for n, j in enumerate(act)]
    g = [[float(x) for x in row] for row in basis]
    if fixed is not None:
        lmg_inv = [[float(x) for x in row] for row in fixed]
    else:
        g_cols = [[row[cidx] for row in g] for cidx in range(len(act))]
        lmg_inv = src.inverse([[src.let(_dot(lm[n], gc)) for gc in g_cols] for n in range(len(act))])
    wf = src.matvec(lmg_inv, rhs)
    tau = [_s(_dot(row, wf)) for row in g]
    body = "\n    ".join(L)
    return (f"def law(eta, nu_r, eta_d, deta_d, ddeta_d, vc, dvc, bias):\n    {body}\n"
            f"    return [{', '.join(tau)}], [{', '.join(_s(x) for x in v_adr)}], [{', '.join(err)}]\n")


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
        act = tuple(actuation.actuated)
        self.act = act
        self.un = tuple(actuation.unactuated)
        self.ctl = tuple(actuation.controlled)
        self.lam = tuple(float(v) for v in gain)
        self.kv = tuple(float(v) for v in velocity_gain)
        self.r_e = tuple(actuation.control_point)
        self.is_angle = tuple(i >= 3 for i in self.ctl)
        m_inv = np.asarray(mass_inv, dtype=float)
        g = np.asarray(basis, dtype=float)
        # Without unactuated velocities L = I: L M^-1 G is constant, invert it once.
        fixed = np.linalg.inv(m_inv @ g) if not self.un else None
        self.source = generate(act, self.un, self.ctl, self.r_e, self.lam, self.kv, m_inv, g, fixed)
        namespace: dict[str, Any] = {"cos": math.cos, "sin": math.sin, "remainder": math.remainder, "TWO_PI": _TWO_PI,
                     "j1_entries": j1_entries, "invert_small": invert_small}
        exec(compile(self.source, "<auvtrack.dynamics.law_floats>", "exec"), namespace)  # our own generated code
        self._law: Callable[..., tuple[list[float], list[float], list[float]]] = namespace["law"]

    def __call__(self, eta: Sequence[float], nu_r: Sequence[float], eta_d: Sequence[float],
                 deta_d: Sequence[float], ddeta_d: Sequence[float], vc: Sequence[float], dvc: Sequence[float],
                 bias: Sequence[float]) -> tuple[list[float], list[float], list[float]]:
        """``(tau, v_adr, error)``: tau (6,) body axes, N and N m; V_adr (k,); eta_d - eta_E (k,).

        Arguments as in :func:`auvtrack.dynamics.computed_torque.kinematic_law_rate`: pose ``eta`` and
        ``nu_r`` (6 each), the reference ``eta_d`` and its first two derivatives
        (6 each), the current ``vc`` and its rate ``dvc`` (inertial, 3 each), plus
        ``bias = C nu_r + D nu_r + g`` of the controller's model (6).
        """
        return self._law(eta, nu_r, eta_d, deta_d, ddeta_d, vc, dvc, bias)

