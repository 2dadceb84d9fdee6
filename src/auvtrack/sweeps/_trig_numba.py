"""Sine and cosine of one angle together, in straight-line Numba code, for the compiled kernels.

``math.sin`` and ``math.cos`` are calls into the C library, which stop the vectoriser.
:func:`sincos_small` computes both from one range reduction and two short polynomials,
branch-free, for the kinematic block's vectorised loop: musl's (and FreeBSD's fdlibm)
``__rem_pio2`` medium-size reduction and the kernels ``__sin`` / ``__cos`` on [-pi/4, pi/4],
whose error is below one unit in the last place, for |x| < 1e5 rad (the block checks that;
everything else takes the C library's, as Python does).

Tests hold it to ``math.sin`` / ``math.cos`` to 2e-16 on random angles.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from auvtrack.simulation.compiled import into_vectorised

_TOINT = 1.5 / 2.220446049250313e-16
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e+00  # first 33 bits of pi/2
_PIO2_1T = 6.07710050650619224932e-11  # pi/2 - _PIO2_1
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@njit(cache=True, error_model="numpy", inline=into_vectorised)
def sincos_small(x):
    """``(sin(x), cos(x))`` of an angle x (rad, |x| < 1e5), each within one unit in the last place, without a
    branch: loops over it vectorise."""
    fn = x * _INVPIO2 + _TOINT - _TOINT  # nearest integer to x / (pi/2)
    r = x - fn * _PIO2_1
    w = fn * _PIO2_1T
    y0 = r - w
    y1 = (r - y0) - w  # tail of the reduced argument y0 + y1, |y0| <= pi/4
    z = y0 * y0
    zz = z * z
    # __sin(y0, y1, 1)
    rs = _S2 + z * (_S3 + z * _S4) + z * zz * (_S5 + z * _S6)
    v = z * y0
    s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * _S1)
    # __cos(y0, y1)
    rc = z * (_C1 + z * (_C2 + z * _C3)) + zz * zz * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    wc = 1.0 - hz
    c = wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1))
    # quadrant q = fn mod 4: (s, c), (c, -s), (-s, -c), (-c, s); in floating point (no call to int()
    # is left in a loop for the vectoriser to trip on)
    q = fn - 4.0 * np.floor(fn * 0.25)
    swap = q == 1.0 or q == 3.0
    sin_sign = -1.0 if q >= 2.0 else 1.0
    cos_sign = -1.0 if (q - 0.5) * (q - 2.5) < 0.0 else 1.0  # q in {1, 2}
    return sin_sign * (c if swap else s), cos_sign * (s if swap else c)
