"""Right-hand-side kernels of :class:`~auvtrack.vehicles.model.VehicleModel`, specialised to its numbers.

The model's matrices are fixed at construction, so the two functions called at
every integrator step are written out once as straight-line Python on floats,
with the constants inlined and the zero entries left out (the same idea as
``sympy.lambdify``), then compiled. That avoids building 6x6 NumPy arrays per
call, whose overhead dominates at this size.

``forces(eta, nu_r)`` returns ``C(nu_r) nu_r + D(nu_r) nu_r + g(eta)`` and
``relative_acceleration(eta, nu_r, tau)`` returns
``M^-1 (tau - forces(eta, nu_r))``, both as lists of 6 floats.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["compile_kernels"]

_NU = ("u", "v", "w", "p", "q", "r")


def _linear(row, names) -> str:
    """``c0*n0 + c1*n1 + ...`` without the zero terms, or ``0.0``."""
    terms = [f"{float(c)!r}*{n}" for c, n in zip(row, names) if c != 0.0]
    return " + ".join(terms) if terms else "0.0"


def _body(m: NDArray, d_lin: NDArray, d_quad: NDArray, dw: float, moments: NDArray) -> list[str]:
    """Source lines that leave C nu + D nu + g in f0 ... f5."""
    lines = ["u, v, w, p, q, r = nu_r", "phi, theta = eta[3], eta[4]"]
    # C(nu) nu from m2c: a = (M nu)[:3], b = (M nu)[3:]; C nu = [omega x a, v x a + omega x b].
    lines += [f"{n} = {_linear(row, _NU)}" for n, row in zip(("a0", "a1", "a2", "b0", "b1", "b2"), m)]
    c = ["q*a2 - r*a1", "r*a0 - p*a2", "p*a1 - q*a0",
         "v*a2 - w*a1 + q*b2 - r*b1", "w*a0 - u*a2 + r*b0 - p*b2", "u*a1 - v*a0 + p*b1 - q*b0"]
    if np.any(d_quad):
        lines.append("su, sv, sw, sp, sq, sr = abs(u)*u, abs(v)*v, abs(w)*w, abs(p)*p, abs(q)*q, abs(r)*r")
    squares = tuple("s" + n for n in _NU)
    gx, gy, gz = (float(x) for x in moments)
    trig = dw != 0.0 or gx != 0.0 or gy != 0.0 or gz != 0.0
    if trig:
        lines.append("sf, cf, st, ct = _sin(phi), _cos(phi), _sin(theta), _cos(theta)")
    g = [f"{dw!r}*st", f"-{dw!r}*ct*sf", f"-{dw!r}*ct*cf",
         f"-{gy!r}*ct*cf + {gz!r}*ct*sf", f"{gz!r}*st + {gx!r}*ct*cf", f"-{gx!r}*ct*sf - {gy!r}*st"]
    for i in range(6):
        parts = [c[i]]
        if np.any(d_lin[i]):
            parts.append(_linear(d_lin[i], _NU))
        if np.any(d_quad[i]):
            parts.append(_linear(d_quad[i], squares))
        if trig:
            parts.append(g[i])
        lines.append(f"f{i} = " + " + ".join(parts))
    return lines


def compile_kernels(m: NDArray, m_inv: NDArray, d_lin: NDArray, d_quad: NDArray, dw: float, moments: NDArray):
    """The two kernels for mass matrix ``m`` (symmetric), its inverse, the damping and restoring numbers.

    Parameters
    ----------
    m, m_inv : ndarray, shape (6, 6)
        M and M^-1.
    d_lin, d_quad : ndarray, shape (6, 6)
        D_lin and D_quad (force ``D_quad (|nu| * nu)``).
    dw : float
        W - B, N.
    moments : ndarray, shape (3,)
        ``W r_g - B r_b``, N m.

    Returns
    -------
    forces, relative_acceleration : callable
    """
    body = _body(m, d_lin, d_quad, dw, moments)
    fs = [f"f{i}" for i in range(6)]
    src = ["def forces(eta, nu_r):", *("    " + line for line in body), f"    return [{', '.join(fs)}]", ""]
    src += ["def relative_acceleration(eta, nu_r, tau):", *("    " + line for line in body)]
    src += [f"    e{i} = tau[{i}] - f{i}" for i in range(6)]
    es = tuple(f"e{i}" for i in range(6))
    src.append("    return [" + ", ".join(_linear(row, es) for row in m_inv) + "]")
    namespace = {"_sin": math.sin, "_cos": math.cos}
    exec(compile("\n".join(src), "<auvtrack.vehicles.kernel>", "exec"), namespace)
    return namespace["forces"], namespace["relative_acceleration"]
