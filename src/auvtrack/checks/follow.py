"""References a vehicle cannot follow, found before the run: for ``auvtrack check`` and for loading.

Two kinds, both of the zyx Euler angles (a run with ``simulation.attitude = "quaternion"`` has neither
problem with a tangent's ``lateral`` axis, nor gimbal lock):

* an attitude whose pitch reaches +-90 deg (gimbal lock: J2 is singular
  there, and the run stops with "gimbal lock") while theta is controlled;
* ``attitude = "tangent"`` on a path that goes straight up or down: the
  heading atan2(dy, dx) is undefined without horizontal motion.
"""

from __future__ import annotations

import math

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.references import Tangent

__all__ = ["vertical_tangent", "follow_warnings", "GIMBAL_LIMIT_DEG"]

#: The pitch at which the integration stops (the initial attitude is held to the same bound).
GIMBAL_LIMIT_DEG = 89.9


def _vertical(path, times: np.ndarray, flips: bool = False) -> np.ndarray:
    """Mask of the times at which the path is vertical (no horizontal velocity), shape (n,).

    With ``flips``, also a sample where the horizontal velocity reverses from
    the previous one (it passed through zero in between: the heading jumps by
    180 deg); meant for densely spaced ``times``.
    """
    _, dp, _ = path(times)
    vx, vy, vz = (np.broadcast_to(np.asarray(v, dtype=float), times.shape) for v in dp)
    speed = np.sqrt(vx * vx + vy * vy + vz * vz)
    horizontal = np.hypot(vx, vy)
    out = horizontal <= 1e-12 * np.maximum(speed, 1.0)
    if not flips:
        return out
    dot = vx[:-1] * vx[1:] + vy[:-1] * vy[1:]
    cross = vx[:-1] * vy[1:] - vy[:-1] * vx[1:]
    out[1:] |= (dot < 0) & (np.abs(cross) <= 0.05 * horizontal[:-1] * horizontal[1:])
    return out


def vertical_tangent(reference, times) -> None:
    """Refuse ``tangent`` on a path that is vertical at one of ``times`` (s), unless it has a ``lateral`` axis.

    With ``lateral`` the tangent is a rotation that a quaternion run follows through the vertical, and an
    Euler run stops at gimbal lock there, naming ``simulation.attitude = "quaternion"``.

    Raises
    ------
    ConfigError
        Naming ``reference.attitude`` and the first such time.
    """
    attitude = getattr(reference, "attitude", None)
    if not isinstance(attitude, Tangent) or attitude.lateral is not None:
        return
    times = np.asarray(times, dtype=float)
    vertical = _vertical(reference.path, times)
    if vertical.any():
        raise ConfigError("reference.attitude", f"'tangent' is undefined where the path is vertical: it has no "
                          f"horizontal motion at t = {times[vertical][0]:g} s, so the heading atan2(dy, dx) has "
                          "no value; use attitude = 'fixed' or 'expression' for a vertical path")


def follow_warnings(scenario, n: int = 4001) -> list[str]:
    """Reasons the vehicle cannot follow the reference somewhere in [0, t_final], one line each.

    Parameters
    ----------
    scenario : Scenario
    n : int
        Evenly spaced times at which the reference is evaluated.

    Returns
    -------
    list of str
        Empty when nothing was found.
    """
    out = []
    times = np.linspace(0.0, scenario.simulation.t_final, n)
    reference = scenario.reference
    quaternion = getattr(scenario.simulation, "attitude", "euler") == "quaternion"  # no J2: no gimbal lock
    lateral = isinstance(reference.attitude, Tangent) and reference.attitude.lateral is not None
    if isinstance(reference.attitude, Tangent) and not lateral:  # with lateral: a rotation (or gimbal lock below)
        vertical = _vertical(reference.path, times, flips=True)
        if vertical.any():
            out.append(f"reference.attitude: 'tangent' is undefined where the path is vertical (no horizontal "
                       f"motion at t = {times[vertical][0]:.4g} s): the heading has no value there")
            return out
    theta_controlled = bool(scenario.actuation.he[4])
    if theta_controlled and not quaternion:
        eta, _ = reference.sample(times)
        theta = np.degrees(np.abs(eta[:, 4]))
        over = np.nonzero(~(theta < GIMBAL_LIMIT_DEG))[0]  # NaN counts as over
        if over.size:
            i = over[0]
            key = "reference.fixed[1]" if type(reference.attitude).__name__ == "Fixed" else "reference.theta"
            if type(reference.attitude).__name__ not in ("Fixed", "ExpressionAttitude"):
                key = "reference.attitude"
            value = eta[i, 4]
            shown = f"{math.degrees(value):.4g} deg" if math.isfinite(value) else "not finite"
            out.append(f"{key}: |theta| reaches 90 deg (theta = {shown} at t = {times[i]:.4g} s): the vehicle "
                       "cannot follow it (gimbal lock: J2 is singular at theta = +-90 deg, the run stops there; "
                       'simulation.attitude = "quaternion" has no such singularity)')
    return out
