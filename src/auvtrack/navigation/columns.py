"""The columns of a run with navigation in the loop: the estimate, its errors and standard deviations, NEES, NIS.

At each output time t the columns hold the filter's values at the last IMU sample at or before t
(:class:`auvtrack.navigation.in_loop.NavRecord`); ``nis_<sensor>`` holds the NIS of that sensor's
update measured in ``(t - sample, t]`` and is NaN (an empty field of ``trajectory.csv``) in rows
without one: by design, the only columns of such a run that may be NaN under status "ok"
(besides the ``*_cmd`` of unactuated velocities).

Names: ``x_hat ... psi_hat`` (the pose the controller read, NED m, zyx Euler rad), ``u_hat ... r_hat``
(its velocity relative to the water, body axes); ``nav_err_x, _y, _z`` (truth minus estimate, NED m),
``nav_err_vx, _vy, _vz`` (NED m/s), ``nav_err_rx, _ry, _rz`` (the attitude error, a rotation vector in
the estimated body axes, rad: :mod:`auvtrack.navigation.error_state`); ``sd_x ... sd_rz`` the filter's
standard deviations of the same; the true biases ``ba_x, ba_y, ba_z`` (m/s^2), ``bg_x, bg_y, bg_z``
(rad/s), their estimates ``ba_x_hat ... bg_z_hat`` and standard deviations ``sd_ba_x ... sd_bg_z``;
``nees`` (of the 15-state error).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from auvtrack.navigation.sensors import AIDING, SensorSuite
from auvtrack.signals import ANGLES, OUTPUT_NAMES, VELOCITY_NAMES, Signal

__all__ = ["signals", "columns", "ERROR_NAMES", "BIAS_NAMES", "ESTIMATE_NAMES", "NAMES", "NIS_NAMES"]

_AXES = ("x", "y", "z")
#: The 15 error-state components' short names, in :mod:`~auvtrack.navigation.error_state` order.
ERROR_NAMES = (*_AXES, *(f"v{a}" for a in _AXES), *(f"r{a}" for a in _AXES),
               *(f"ba_{a}" for a in _AXES), *(f"bg_{a}" for a in _AXES))
BIAS_NAMES = ERROR_NAMES[9:]
#: The estimated pose and velocity the controller reads.
ESTIMATE_NAMES = tuple(f"{n}_hat" for n in OUTPUT_NAMES + VELOCITY_NAMES)
#: Every navigation column of fixed name (a run with navigation in the loop writes them all), then the NIS columns.
NAMES = (ESTIMATE_NAMES + tuple(f"nav_err_{n}" for n in ERROR_NAMES[:9]) + tuple(f"sd_{n}" for n in ERROR_NAMES[:9])
         + BIAS_NAMES + tuple(f"{n}_hat" for n in BIAS_NAMES) + tuple(f"sd_{n}" for n in BIAS_NAMES) + ("nees",))
NIS_NAMES = tuple(f"nis_{name}" for name in AIDING)
_UNITS = ("m",) * 3 + ("m/s",) * 3 + ("rad",) * 3 + ("m/s^2",) * 3 + ("rad/s",) * 3
_WHAT = ("position, NED",) * 3 + ("velocity over ground, NED",) * 3 + \
    ("attitude error (rotation vector, estimated body axes)",) * 3 + ("accelerometer bias, body",) * 3 + \
    ("gyro bias, body",) * 3


def signals(sensors: SensorSuite) -> tuple[Signal, ...]:
    """The navigation columns of a run with these sensors, in column order (see the module)."""
    out = []
    for n in OUTPUT_NAMES:
        unit, frame = ("rad", "inertial") if n in ANGLES else ("m", "inertial")
        out.append(Signal(f"{n}_hat", unit, frame, f"{n} of the pose the controller read (the filter's estimate)",
                          f"{n} estimated"))
    for i, n in enumerate(VELOCITY_NAMES):
        out.append(Signal(f"{n}_hat", "m/s" if i < 3 else "rad/s", "body",
                          f"{n} relative to the water as the controller read it (estimate)", f"{n} estimated"))
    for name, unit, what in zip(ERROR_NAMES[:9], _UNITS, _WHAT):
        frame = "body" if name.startswith("r") else "inertial"
        out.append(Signal(f"nav_err_{name}", unit, frame, f"navigation error, truth minus estimate: {what}",
                          f"error {name}"))
    for name, unit, what in zip(ERROR_NAMES[:9], _UNITS, _WHAT):
        out.append(Signal(f"sd_{name}", unit, "", f"the filter's standard deviation of the {what} error",
                          f"sd {name}"))
    for name, unit, what in zip(BIAS_NAMES, _UNITS[9:], _WHAT[9:]):
        out.append(Signal(name, unit, "body", f"true {what}", name))
    for name, unit, what in zip(BIAS_NAMES, _UNITS[9:], _WHAT[9:]):
        out.append(Signal(f"{name}_hat", unit, "body", f"estimated {what}", f"{name} estimated"))
    for name, unit, what in zip(BIAS_NAMES, _UNITS[9:], _WHAT[9:]):
        out.append(Signal(f"sd_{name}", unit, "body", f"the filter's standard deviation of the {what}", f"sd {name}"))
    out.append(Signal("nees", "", "", "normalised estimation error squared of the 15-state error (chi-square, 15 dof "
                      "when consistent)", "NEES"))
    for name in sensors.aiding:
        out.append(Signal(f"nis_{name}", "", "", f"NIS of the {name} update measured in the sample interval before "
                          "this row; NaN (empty) in rows without one, by design", f"NIS {name}"))
    return tuple(out)


def columns(record, t: NDArray, sample: float) -> dict[str, NDArray]:
    """The navigation columns at output times t (n,), s, of a :class:`~auvtrack.navigation.in_loop.NavRecord`."""
    i = np.clip(np.searchsorted(record.times, t + 1e-9, side="right") - 1, 0, record.times.size - 1)
    out: dict[str, NDArray] = {name: record.view[i, j] for j, name in enumerate(ESTIMATE_NAMES)}
    out.update({f"nav_err_{name}": record.error[i, j] for j, name in enumerate(ERROR_NAMES[:9])})
    out.update({f"sd_{name}": record.sd[i, j] for j, name in enumerate(ERROR_NAMES[:9])})
    out.update({name: record.bias[i, j] for j, name in enumerate(BIAS_NAMES)})
    out.update({f"{name}_hat": record.estimate[i, 10 + j] for j, name in enumerate(BIAS_NAMES)})
    out.update({f"sd_{name}": record.sd[i, 9 + j] for j, name in enumerate(BIAS_NAMES)})
    out["nees"] = record.nees[i]
    for name, rows in record.innovations.items():
        times = np.array([r.time for r in rows])
        values = np.array([r.nis for r in rows])
        order = np.argsort(times, kind="stable")
        times, values = times[order], values[order]
        j = np.searchsorted(times, t + 1e-9, side="right") - 1
        inside = (j >= 0) & (times[np.maximum(j, 0)] > t - sample + 1e-9) if times.size else np.zeros(t.size, bool)
        out[f"nis_{name}"] = np.where(inside, values[np.maximum(j, 0)] if times.size else np.nan, np.nan)
    return out
