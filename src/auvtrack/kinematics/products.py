"""The kinematic products on floats: J1 v, J1^T v, J2 w, J2^-1 w, and E's position (lecture eq. 5, 8-10).

Each is one statement, written once, as plain arithmetic on floats and tuples of floats, so that
the same function serves both paths:

* Python calls it as it is (the right-hand sides the SciPy integrator calls, the law of a single run);
* the compiled kernels compile it with Numba (:func:`auvtrack.simulation.compiled.statement`), so the
  kernel holds the same arithmetic (inlined into the vectorised kinematic loop, called elsewhere).

A statement calls no other statement (Numba can only call compiled functions, Python should not pay
for them): composites such as eta_dot = J(eta) nu (eq. 10) are two calls at the caller,
``rotate`` for the position part and ``euler_rates`` for the angles.

``R`` is J1 as :func:`~auvtrack.kinematics.rotations.j1_entries` gives it: three rows of three
entries, body to inertial (NED). ``cf, sf, ct, st`` are cos and sin of phi and theta.
"""

from __future__ import annotations

__all__ = ["rotate", "rotate_back", "euler_rates", "body_rates", "body_rates_as_printed", "point", "body_current_rate"]


def rotate(R, x, y, z):
    """``J1 (x, y, z)``: a body-axes vector in inertial axes (eq. 8), a 3-tuple."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    return (r00 * x + r01 * y + r02 * z, r10 * x + r11 * y + r12 * z, r20 * x + r21 * y + r22 * z)


def rotate_back(R, x, y, z):
    """``J1^T (x, y, z)``: an inertial vector in body axes (the current's ``v_c^B``), a 3-tuple."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    return (r00 * x + r10 * y + r20 * z, r01 * x + r11 * y + r21 * z, r02 * x + r12 * y + r22 * z)


def euler_rates(cf, sf, ct, st, p, q, r):
    """``J2 (p, q, r)``: body rates (rad/s) to zyx Euler-angle rates (eq. 9), a 3-tuple; singular at ct = 0."""
    a = sf * q + cf * r
    return (p + a * st / ct, cf * q - sf * r, a / ct)


def body_rates(cf, sf, ct, st, a, b, c):
    """``J2^-1 (a, b, c)``: Euler-angle rates to body rates (closed form), a 3-tuple."""
    return (a - st * c, cf * b + sf * ct * c, -sf * b + cf * ct * c)


def body_rates_as_printed(cf, sf, ct, st, a, b, c):
    """``J2^T (a, b, c)``: the lecture program's stand-in for J2^-1 (errata, bug 1), a 3-tuple."""
    return (a, sf * st / ct * a + cf * b + sf / ct * c, cf * st / ct * a - sf * b + cf / ct * c)


def point(R, x, y, z, ex, ey, ez):
    """``(x, y, z) + J1 r_E``: the inertial position of the body point r_E = (ex, ey, ez) (eq. 5), a 3-tuple."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
    return (x + r00 * ex + r01 * ey + r02 * ez, y + r10 * ex + r11 * ey + r12 * ez, z + r20 * ex + r21 * ey + r22 * ez)


def body_current_rate(p, q, r, c0, c1, c2, a0, a1, a2):
    """``d/dt (J1^T v_c) = -omega x nu_c1 + J1^T dv_c/dt`` (as ``d/dt J1^T = -S(omega) J1^T``), a 3-tuple.

    ``(p, q, r)`` body rates, rad/s; ``(c0, c1, c2) = nu_c1 = J1^T v_c``, m/s; ``(a0, a1, a2) = J1^T dv_c/dt``, m/s^2.
    """
    return (r * c1 - q * c2 + a0, p * c2 - r * c0 + a1, q * c0 - p * c1 + a2)
