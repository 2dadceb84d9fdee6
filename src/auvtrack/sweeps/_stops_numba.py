"""Physical stops in the compiled integrator: a lagged actuator's state held within its range, as ``integrate``.

:func:`auvtrack.simulation.integrate.integrate` takes a plant's ``stops``, ``(index, lower, upper)`` of each
bounded state (the REMUS 100's rudder, stern planes and propeller; a thruster's lagged force). A step
that ends past a stop is projected onto it and the solver restarts there (:func:`project`), and the
dense output holds the bounded states within their stops (:func:`clip`, ``Projected``), so every sample
is within them. The kernels pack the same table (:func:`auvtrack.sweeps.kernel.pack_stops`):
``ip[STOPS]`` stops, their ``(index, lower, upper)`` from ``fp[ip[STOPS + 1]]`` on.
"""

from __future__ import annotations

from numba import njit

#: ip[STOPS]: the number of stops; ip[STOPS + 1]: where their (index, lower, upper) start in fp.
STOPS = 40


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def clip(y, ip, fp):
    """``Projected``: the bounded states of y (nx,) clipped to their stops, in place (``np.clip``)."""
    at = ip[STOPS + 1]
    for k in range(ip[STOPS]):
        i = int(fp[at + 3 * k])
        y[i] = min(max(y[i], fp[at + 3 * k + 1]), fp[at + 3 * k + 2])


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def project(Y, b, ip, fp):
    """``integrate.project`` of run b's state Y[:, b]: its bounded states onto their stops, in place; True when
    one was past a stop (the solver then restarts from there)."""
    at = ip[STOPS + 1]
    moved = False
    for k in range(ip[STOPS]):
        i, lo, hi = int(fp[at + 3 * k]), fp[at + 3 * k + 1], fp[at + 3 * k + 2]
        if not lo <= Y[i, b] <= hi:
            Y[i, b] = min(hi, max(lo, Y[i, b]))
            moved = True
    return moved
