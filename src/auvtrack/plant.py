"""The kinematic model of the AUV in closed loop with the kinematic law (eq. 8-10).

State ``x`` of shape (6,): the CG pose (x, y, z, phi, theta, psi), inertial
NED axes, m and rad. The position of E is not a state: it is
``p_E = p_CG + J1 r_E`` at every instant (the lecture's program integrates it
as three extra states, which carries the same information).

``dx/dt = blkdiag(J1, J2) nu_ground``, where ``nu_ground`` is the CG velocity
over ground in body axes: the commanded V_adt on the actuated entries, the sea
current on the unactuated linear ones, zero on the unactuated angular ones.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .control import KinematicController
from .kinematics import j1

__all__ = ["ClosedLoop", "STATE_NAMES"]

STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi")


class ClosedLoop:
    """``f(t, x)`` of the kinematic model driven by a :class:`KinematicController`.

    Parameters
    ----------
    controller : KinematicController
        The law; it also holds the reference and the current.
    """

    def __init__(self, controller: KinematicController):
        self.controller = controller
        self._law = controller._law

    def __call__(self, t: float, x: NDArray) -> list[float]:
        """Right-hand side: d/dt of the CG pose, shape (6,)."""
        nu, _, R, (cf, sf, ct, st), _ = self._law(t, x.tolist())
        u, v, w, p, q, r = nu
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R
        a = sf * q + cf * r
        return [
            r00 * u + r01 * v + r02 * w,
            r10 * u + r11 * v + r12 * w,
            r20 * u + r21 * v + r22 * w,
            p + a * st / ct,
            cf * q - sf * r,
            a / ct,
        ]

    def head_position(self, x: ArrayLike) -> NDArray:
        """Position of E, inertial, for states of shape (..., 6): shape (..., 3)."""
        x = np.asarray(x, dtype=float)
        return x[..., :3] + j1(x[..., 3:]) @ np.asarray(self.controller.actuation.control_point)
