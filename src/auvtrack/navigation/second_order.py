"""The second-order tilt term of the vertical acceleration, carried by the filter as a consider parameter.

``R = R_hat Exp(dtheta)`` makes the true acceleration ``R_hat (I + [dtheta]x + [dtheta]x^2 / 2) f``; the
filter's error dynamics (Solà 2017, sec. 5.3.3: :mod:`auvtrack.navigation.eskf`) keep the linear term only.
The quadratic term's vertical (NED) part is ``s = dtheta^T M dtheta / 2`` with
``M = (a f^T + f a^T) / 2 - (a . f) I``, ``a = R^T e_z``: level and unaccelerated
``s = g |dtheta_perp|^2 / 2``, dtheta_perp the tilt error, 1.5e-3 m/s^2 for a 1 deg tilt, far above what a
depth sensor resolves of the vertical accelerometer bias within seconds. While the tilt is observed (a DVL,
position fixes) it is negligible; with depth and compass only the tilt keeps most of its initial
uncertainty, and a filter without s credits the accelerometer bias with the vertical acceleration the tilt
error makes (averaged NEES 77 at 10 s and 236 at 60 s with P0's 1 deg of roll and pitch, 15 expected; the
marginals look right, the joint (z, v_z, b_a) does not). The filter carries s as a *consider* parameter c
(the Schmidt-Kalman filter, Schmidt 1966): a constant error of the vertical acceleration, ``dv_z' += c``,
in a 16th row and column of P that no update estimates (its gain row is zero) and that is never injected;
before each interval its variance is set to the second moment of s for ``dtheta ~ N(0, P_th)`` (P_th the
attitude block of P), ``E s^2 = (tr(M P_th) / 2)^2 + tr(M P_th M P_th) / 2`` (:func:`second_order`), its
correlations scaled with its standard deviation. The nominal state is unchanged (the term's mean is not
added: a run without errors stays on the truth), so c carries the mean as well as the spread. It is a
Gaussian surrogate of a quadratic: exact while the tilt error stays put, approximate when the vertical
channel itself slowly observes the tilt (through the horizontal acceleration), as over a minute without a
DVL (see tests/navigation/test_consistency.py). The horizontal part of the quadratic term is left out (of
the order of ``g |dtheta_perp| |dtheta_psi|``, far below the linear tilt term ``g dtheta_perp`` there).

The filter (:class:`auvtrack.navigation.eskf.Eskf`) holds c's variance with :func:`hold_variance` before
each IMU interval.
"""

from __future__ import annotations

from numpy.typing import NDArray

__all__ = ["second_order", "hold_variance"]


def second_order(R: NDArray, f: NDArray, P_th: NDArray) -> tuple[float, float]:
    """The mean and the variance of the quadratic attitude term's vertical part s (see the module).

    Parameters
    ----------
    R : ndarray, shape (3, 3)
        Body to NED (the estimate).
    f : ndarray, shape (3,)
        The specific force, body axes, m/s^2.
    P_th : ndarray, shape (3, 3)
        The attitude error's covariance, rad^2 (local axes).

    Returns
    -------
    mean : float
        ``E s = a^T E [dtheta]x^2 f / 2 = a^T (P_th - tr(P_th) I) f / 2 = tr(M P_th) / 2``, m/s^2, with
        ``a = R^T e_z`` and ``M = (a f^T + f a^T) / 2 - (a . f) I``.
    variance : float
        ``tr(M P_th M P_th) / 2``, (m/s^2)^2 (s is a quadratic form of a Gaussian).
    """
    a0, a1, a2 = R[2].tolist()
    f0, f1, f2 = f.tolist()
    (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = P_th.tolist()
    af = a0 * f0 + a1 * f1 + a2 * f2
    m00, m11, m22 = a0 * f0 - af, a1 * f1 - af, a2 * f2 - af  # M, symmetric
    m01, m02, m12 = 0.5 * (a0 * f1 + f0 * a1), 0.5 * (a0 * f2 + f0 * a2), 0.5 * (a1 * f2 + f1 * a2)
    # Q = M P_th, row by row
    q00, q01, q02 = (m00 * p00 + m01 * p10 + m02 * p20, m00 * p01 + m01 * p11 + m02 * p21,
                     m00 * p02 + m01 * p12 + m02 * p22)
    q10, q11, q12 = (m01 * p00 + m11 * p10 + m12 * p20, m01 * p01 + m11 * p11 + m12 * p21,
                     m01 * p02 + m11 * p12 + m12 * p22)
    q20, q21, q22 = (m02 * p00 + m12 * p10 + m22 * p20, m02 * p01 + m12 * p11 + m22 * p21,
                     m02 * p02 + m12 * p12 + m22 * p22)
    return (0.5 * (q00 + q11 + q22),
            0.5 * (q00 * q00 + q11 * q11 + q22 * q22 + 2.0 * (q01 * q10 + q02 * q20 + q12 * q21)))


def hold_variance(P: NDArray, c: int, variance: float) -> None:
    """Set the variance of the consider parameter at index ``c`` of the covariance ``P`` (square, in place) to
    ``variance``, its correlations scaled with its standard deviation (none while it had no variance)."""
    old = P[c, c]
    if old > 0.0:
        k = (variance / old) ** 0.5
        P[c, :] *= k
        P[:, c] *= k
    else:
        P[c, :] = 0.0
        P[:, c] = 0.0
    P[c, c] = variance
