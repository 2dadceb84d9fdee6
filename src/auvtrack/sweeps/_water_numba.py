"""Numba code of the water the dynamic kernels' plants and laws meet at O (issue 20).

A run whose current is not a constant carries its water packed after its other numbers
(:func:`auvtrack.ocean.packed.pack_current`, by :func:`auvtrack.sweeps.kernel.pack_water`): the plant's
at ``ip[PLANT_WATER]``, what the law knows of it (``controller.water``) at ``ip[LAW_WATER]``; an offset of
0 means the constant current ``fp[9:12]`` (no rate), as before. ``ip[SURFACE]`` is 1 when the plant's
water has waves: the run then leaves the kernel's cover once O is above the mean surface (``simulate``
stops it there with its message).

The statements are the library's: :func:`auvtrack.ocean.packed.water_at` (each part's equations) and
:func:`auvtrack.ocean.at_vehicle.rate_along` (the local rate plus the convective one), as
:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle` calls them.
"""

from __future__ import annotations

from numba import njit

from auvtrack.ocean import at_vehicle
from auvtrack.ocean.packed import water_at
from auvtrack.simulation.compiled import statement

rate_along = statement(at_vehicle.rate_along)

PLANT_WATER, LAW_WATER, SURFACE = 37, 38, 39


@njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]  # no reference counting: it makes no array
def water(t, x, ip, fp, slot, w, o, gx, gy, gz, relative):
    """The water at O into ``w[o:o + 3]`` (inertial NED, m/s) and its rate along O's motion into ``w[o + 3:o + 6]``.

    Parameters
    ----------
    t : float
        Time, s.
    x : ndarray
        The state; O's position is ``x[0:3]`` (m, NED).
    ip, fp : ndarray
        The run's packed numbers.
    slot : int
        :data:`PLANT_WATER` or :data:`LAW_WATER`: whose water.
    w : ndarray
        Scratch; ``w[o:o + 6]`` is written.
    gx, gy, gz : float
        O's velocity over ground (``relative`` False: the fin plant's ``J1 nu``) or relative to the water
        (``relative`` True: ``J1 nu_r`` of a plant integrating nu_r, so that ``p' = g + v_c``), m/s.

    Returns
    -------
    bool
        False when the water has waves and O is above the mean surface (z < 0).
    """
    a = ip[slot]
    if a == 0:
        w[o], w[o + 1], w[o + 2] = fp[9], fp[10], fp[11]
        w[o + 3] = w[o + 4] = w[o + 5] = 0.0
        return True
    e = water_at(fp, a, t, x[0], x[1], x[2])
    if relative:
        gx, gy, gz = gx + e[0], gy + e[1], gz + e[2]
    r = rate_along((e[3], e[4], e[5]), ((e[6], e[7], e[8]), (e[9], e[10], e[11]), (e[12], e[13], e[14])), gx, gy, gz)
    w[o], w[o + 1], w[o + 2] = e[0], e[1], e[2]
    w[o + 3], w[o + 4], w[o + 5] = r[0], r[1], r[2]
    return not (ip[SURFACE] != 0 and x[2] < 0.0)
