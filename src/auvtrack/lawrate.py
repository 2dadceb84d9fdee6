"""The exact time derivative of V_adr along the closed loop: the feedforward of a velocity controller.

The kinematic law (eq. 37, general form) makes the actuated CG velocities over
ground ``V_a`` satisfy ``M_a V_a + M_u V_u = w`` at every instant, with
``M = (J(eta) S(r_E))[he, :]``, ``w = deta_d + Lambda (eta_d - eta_E)`` on he,
and ``V_u`` the unactuated velocities over ground (current plus the plant's
own). Differentiating that identity along the motion gives::

    M_a dV_a/dt = dw/dt - dM_a/dt V_a - dM_u/dt V_u - M_u dV_u/dt
    dw/dt       = dd eta_d + Lambda (deta_d - d eta_E/dt),   d eta_E/dt = J S nu
    dV_u/dt     = d nu_c/dt [hu] + d nu_r/dt [hu],   d nu_c/dt = (-omega x nu_c1 + J1^T dv_c/dt, 0)

and ``V_adr = V_a - nu_c[ha]`` (eq. 38). Everything is known from the state
except ``d nu_r/dt`` on the unactuated DOFs, which a dynamic plant's forces
produce; it enters linearly, so the result is the affine map
``dV_adr/dt = a + B (d nu_r/dt)[hu]``, and a computed-torque law solves one
linear system for the forces and those accelerations together (see
docs/architecture.md). Exact: reference jets (SymPy or closed forms), no finite
differences.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .control import Command, KinematicController
from .errors import ConfigError
from .kinematics import j1, jacobian, jacobian_dot, skew

__all__ = ["Rate", "v_adr_rate"]


class Rate(NamedTuple):
    """``dV_adr/dt = a + B @ nu_r_dot[hu]`` at one instant.

    Attributes
    ----------
    command : Command
        The law's values at that instant (V_adt, V_adr, ...).
    a : ndarray, shape (k,)
        dV_adr/dt when the unactuated velocities relative to the water do not
        change, m/s^2 and rad/s^2, body axes.
    b : ndarray, shape (k, 6 - k)
        Its sensitivity to ``(d nu_r / dt)`` on the unactuated DOFs.
    """

    command: Command
    a: NDArray
    b: NDArray

    def value(self, nu_r_dot_unactuated: ArrayLike | None = None) -> NDArray:
        """dV_adr/dt for given unactuated accelerations (default zero), shape (k,)."""
        if nu_r_dot_unactuated is None or self.b.shape[1] == 0:
            return self.a
        return self.a + self.b @ np.asarray(nu_r_dot_unactuated, dtype=float)


def v_adr_rate(law: KinematicController, t: float, eta: ArrayLike, nu_r: ArrayLike) -> Rate:
    """The time derivative of V_adr along the motion of a plant at ``(eta, nu_r)``.

    Parameters
    ----------
    law : KinematicController
        Its reference must give second derivatives (:meth:`Reference.jet`).
    t : float
        Time, s.
    eta : array_like, shape (6,)
        CG pose, inertial (m, rad).
    nu_r : array_like, shape (6,)
        The plant's actual CG velocities relative to the water, body axes. For
        the kinematic plant: ``command.nu_water`` (it moves with V_adr).

    Returns
    -------
    Rate
    """
    if law.as_printed:
        raise ConfigError("as_printed", "the lecture program's law (J' for J^-1) has no exact rate")
    eta = np.asarray(eta, dtype=float)
    nu_r = np.asarray(nu_r, dtype=float)
    act, unact, ctrl = list(law.actuation.actuated), list(law.actuation.unactuated), list(law.actuation.controlled)
    command = law.command(t, eta, nu_r)
    att = eta[3:]
    r1 = j1(att)
    vcb = r1.T @ np.asarray(law.current(float(t)), dtype=float)
    nu_c = np.concatenate([vcb, np.zeros(3)])
    nu = nu_r + nu_c  # the actual velocity over ground: it moves the pose, J and E
    omega = nu[3:]
    s = law.actuation.s
    js, js_dot = jacobian(att) @ s, jacobian_dot(att, omega) @ s
    m, m_dot = js[ctrl], js_dot[ctrl]
    _, deta_d, dd_eta_d = law.reference.jet(float(t))
    e_dot = np.asarray(deta_d)[ctrl] - (js @ nu)[ctrl]
    w_dot = np.asarray(dd_eta_d)[ctrl] + np.asarray(law.gain) * e_dot
    nu_c_dot = np.concatenate([-skew(omega) @ vcb + r1.T @ np.asarray(law.current.rate(float(t)), dtype=float),
                               np.zeros(3)])
    v_a, v_u = command.v_adt, nu[unact]  # the identity holds for the law's V_a and the actual V_u
    rhs = w_dot - m_dot[:, act] @ v_a - m_dot[:, unact] @ v_u - m[:, unact] @ nu_c_dot[unact]
    ma = m[:, act]
    a = np.linalg.solve(ma, rhs) - nu_c_dot[act]
    b = -np.linalg.solve(ma, m[:, unact]) if unact else np.zeros((len(act), 0))
    return Rate(command, a, b)
