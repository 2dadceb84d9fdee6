"""The kinematic model of the AUV (eq. 8-10): a :class:`~auvtrack.simulation.blocks.Plant` with six states.

State ``x`` of shape (6,): the CG pose (x, y, z, phi, theta, psi), inertial
NED axes, m and rad. The position of E is not a state: it is
``p_E = p_CG + J1 r_E`` at every instant (the lecture's program integrates it
as three extra states, which carries the same information).

Input ``u`` of shape (k,): V_adt, the actuated CG velocities over ground, body
axes (eq. 37), in the order u, v, w, p, q, r of the actuated ones. The vehicle
follows them exactly and holds its unactuated velocities at zero relative to
the water, so that ``dx/dt = blkdiag(J1, J2) nu_ground`` with ``nu_ground``
the input on the actuated entries, the sea current on the unactuated linear
ones and zero on the unactuated angular ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation
from auvtrack.kinematics.products import euler_rates, rotate, rotate_back
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.ocean.at_vehicle import ocean_columns, ocean_signals
from auvtrack.ocean.currents import ConstantCurrent
from auvtrack.signals import Signal, signals_for
from auvtrack.simulation.blocks import Current

__all__ = ["KinematicPlant", "STATE_NAMES"]

STATE_NAMES = OUTPUT_NAMES
_ZERO6 = (0.0,) * 6


class KinematicPlant:
    """``d eta / dt = J(eta) nu_ground`` with the actuated velocities as input (eq. 8-10).

    Parameters
    ----------
    actuation : Actuation
        Which velocities are inputs (ha).
    current : Current
        The sea current the vehicle drifts with, inertial, m/s; one that varies in space
        (:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`) is evaluated at O, the pose's position
        (as the law evaluates it, so that its feedforward is exact).
    """

    state_names: tuple[str, ...] = STATE_NAMES

    def __init__(self, actuation: Actuation, current: Current):
        self.actuation = actuation
        self.current = current
        self._act = actuation.actuated
        self._unact = actuation.unactuated
        self.input_names = tuple(f"{VELOCITY_NAMES[j]}_adt" for j in self._act)
        velocities = VELOCITY_NAMES + ("u_c", "v_c", "w_c")
        self.signals: tuple[Signal, ...] = signals_for(STATE_NAMES + velocities) + ocean_signals(current)
        self._ocean = bool(ocean_signals(current))
        self._steady = current.velocity if isinstance(current, ConstantCurrent) else None
        self._at = getattr(current, "at", None)  # a current that varies in space: at O

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """The state is the pose itself: shape (6,)."""
        return [float(v) for v in pose]

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``(x, zeros)``: no velocity states, the unactuated ones are zero relative to the water."""
        return x, _ZERO6

    def _nu_ground(self, t: float, u: Sequence[float], R, x: Sequence[float]) \
            -> tuple[list[float], tuple[float, float, float]]:
        if self._at is not None:
            cx, cy, cz = self._at(t, x)
        else:
            cx, cy, cz = self._steady or self.current(t)
        vcb = rotate_back(R, cx, cy, cz)
        nu = [0.0] * 6
        for j in self._unact:
            if j < 3:
                nu[j] = vcb[j]
        for j, value in zip(self._act, u):
            nu[j] = value
        return nu, vcb

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """d/dt of the CG pose, shape (6,), for V_adt ``u`` (k,)."""
        phi, th, psi = x[3], x[4], x[5]
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
        R = j1_entries(cf, sf, ct, st, math.cos(psi), math.sin(psi))
        (uu, v, w, p, q, r), _ = self._nu_ground(t, u, R, x)
        return [*rotate(R, uu, v, w), *euler_rates(cf, sf, ct, st, p, q, r)]  # eq. (10)

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """Pose, velocities relative to the water and the current in body axes, shape (n,) each.

        ``u ... r`` are V_adr = V_adt - v_c^B on the actuated entries (eq. 38)
        and zero on the others.
        """
        data = {name: states[:, i] for i, name in enumerate(STATE_NAMES)}
        rotations = []
        for xk in states.tolist():
            cf, sf, ct, st = math.cos(xk[3]), math.sin(xk[3]), math.cos(xk[4]), math.sin(xk[4])
            rotations.append(j1_entries(cf, sf, ct, st, math.cos(xk[5]), math.sin(xk[5])))
        data.update(self.velocity_columns(t, states, inputs, rotations))
        return data

    def velocity_columns(self, t: NDArray, states: NDArray, inputs: NDArray, rotations: Sequence) -> dict[str, NDArray]:
        """``u ... r`` (V_adr on the actuated entries), ``u_c v_c w_c`` and the ocean's columns, shape (n,) each.

        ``rotations`` holds J1 of each sample (entries as :func:`~auvtrack.kinematics.rotations.j1_entries`).
        """
        nu_r = np.zeros((len(t), 6))
        vcb = np.zeros((len(t), 3))
        for k, (tk, xk, uk, R) in enumerate(zip(t.tolist(), states.tolist(), inputs.tolist(), rotations)):
            nu, vc = self._nu_ground(tk, uk, R, xk)
            vcb[k] = vc
            for j in self._act:
                nu_r[k, j] = nu[j] - (vc[j] if j < 3 else 0.0)
        data = {name: nu_r[:, i] for i, name in enumerate(VELOCITY_NAMES)}
        data.update({name: vcb[:, i] for i, name in enumerate(("u_c", "v_c", "w_c"))})
        if self._ocean:
            data.update(ocean_columns(self.current, t, states))
        return data
