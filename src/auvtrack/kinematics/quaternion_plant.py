"""The kinematic plant with a unit quaternion for its attitude (issue 21): eq. (8-10) without gimbal lock.

State ``x`` of shape (7,): the CG position (x, y, z), inertial NED, m, and the attitude
``q = (q0, q1, q2, q3)``, scalar first (Fossen 2021, sec. 2.2.2). Input and assumptions are those
of :class:`~auvtrack.kinematics.plant.KinematicPlant` (V_adt on the actuated entries, the current on
the unactuated linear ones, zero on the unactuated angular ones); the rates are

    p' = R(q) nu_ground[:3],   q' = T(q) omega + (k/2) (1 - q^T q) q

with R and T of :mod:`auvtrack.attitude.quaternion` (the lecture's J1 is R(q)). The norm is held
by Fossen's stabilising term (:func:`~auvtrack.attitude.quaternion.norm_correction`), ``k`` =
:data:`NORM_GAIN`: a deviation of ``q^T q`` from 1 decays as ``exp(-k t)``, so the drift stays at
the integrator's local error (measured: 1.4e-10 on ``exercise1-loop`` at rtol 1e-10, held to 1e-9 in
``tests/test_quaternion_runs.py``; 5e-6 at rtol 1e-6). What the plant reports
(:meth:`QuaternionPlant.measure`, the outputs) is the rotation of ``q / |q|``: a projection onto the
unit sphere, never fed back into the state.

Outputs: ``x y z`` and the Euler angles ``phi theta psi`` derived continuously through
theta = +-90 deg (:class:`EulerTrack`, :func:`auvtrack.attitude.euler.to_euler_near`), then
``q0 .. q3``, the velocities and the current as the Euler plant writes them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.euler import euler_path, from_euler
from auvtrack.attitude.quaternion import norm_correction, normalise, normalise_array, rate, rotation_entries
from auvtrack.kinematics.actuation import VELOCITY_NAMES, Actuation
from auvtrack.kinematics.plant import STATE_NAMES as EULER_NAMES
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.kinematics.products import rotate
from auvtrack.signals import QUATERNION_NAMES, Signal, signals_for
from auvtrack.simulation.blocks import Current

__all__ = ["QuaternionPlant", "EulerTrack", "STATE_NAMES", "NORM_GAIN", "unit_attitude"]

#: The quaternion plant's states: position of the CG (m, NED) and q (scalar first).
STATE_NAMES = ("x", "y", "z") + QUATERNION_NAMES
#: k of the norm's stabilising term, 1/s (of the order of the fastest dynamics: the gains are 0.1 to 10).
NORM_GAIN = 10.0
_ZERO6 = (0.0,) * 6


def unit_attitude(x: Sequence[float]) -> list[float]:
    """The pose ``(x, y, z, q/|q|)`` of a state (7,): the rotation the vehicle has, scalar first."""
    return [float(x[0]), float(x[1]), float(x[2]), *normalise(float(x[3]), float(x[4]), float(x[5]), float(x[6]))]


class EulerTrack:
    """Euler angles of sampled quaternions, continuous from sample to sample (:func:`~.euler_path`).

    The outputs are sampled in consecutive blocks of rows: a block that starts after the last one
    ended goes on from its last angles; any other (the first, or a resampling from t = 0) starts
    from ``start``, the scenario's initial Euler angles (rad).
    """

    def __init__(self, start: Sequence[float]):
        self.start = tuple(float(a) for a in start)
        self._last: tuple[float, tuple[float, ...]] | None = None

    def angles(self, t: NDArray, q: NDArray) -> NDArray:
        """(phi, theta, psi) rad, shape (n, 3), of quaternions (n, 4) at increasing times t (n,), s."""
        if len(t) == 0:
            return np.zeros((0, 3))
        start = self.start
        if self._last is not None and t[0] > self._last[0]:
            start = self._last[1]
        out = euler_path(q, start)
        self._last = (float(t[-1]), tuple(out[-1].tolist()))
        return out


class QuaternionPlant(KinematicPlant):
    """``p' = R(q) v``, ``q' = T(q) omega`` with the actuated velocities as input (eq. 8-10, Fossen 2.2.2).

    Parameters
    ----------
    actuation : Actuation
        Which velocities are inputs (ha).
    current : Current
        The sea current, inertial, m/s (evaluated at O for one that varies in space).
    start : sequence of 3 float
        The initial Euler angles (rad): the branch the continuous Euler outputs start on.
    """

    state_names: tuple[str, ...] = STATE_NAMES

    def __init__(self, actuation: Actuation, current: Current, start: Sequence[float] = (0.0, 0.0, 0.0)):
        super().__init__(actuation, current)
        velocities = VELOCITY_NAMES + ("u_c", "v_c", "w_c")
        self.signals: tuple[Signal, ...] = (signals_for(EULER_NAMES + QUATERNION_NAMES + velocities)
                                            + self.signals[len(EULER_NAMES) + len(velocities):])
        self._track = EulerTrack(start)

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """``(x, y, z, q)`` of a pose (x, y, z m; phi, theta, psi rad), shape (7,), with q0 >= 0."""
        return [float(v) for v in pose[:3]] + list(from_euler(*(float(a) for a in pose[3:6])))

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``((x, y, z, q/|q|), zeros)``: the pose with a unit attitude; no velocity states."""
        return unit_attitude(x), _ZERO6

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """d/dt of ``(x, y, z, q)``, shape (7,), for V_adt ``u`` (k,)."""
        q0, q1, q2, q3 = x[3], x[4], x[5], x[6]
        R = rotation_entries(*normalise(q0, q1, q2, q3))
        (uu, v, w, p, q, r), _ = self._nu_ground(t, u, R, x)
        dq = rate(q0, q1, q2, q3, p, q, r)
        c = norm_correction(q0, q1, q2, q3, NORM_GAIN)
        return [*rotate(R, uu, v, w), dq[0] + c[0], dq[1] + c[1], dq[2] + c[2], dq[3] + c[3]]

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """Position, continuous Euler angles, q (unit), velocities relative to the water and the current, (n,) each."""
        q = normalise_array(states[:, 3:7]) if len(t) else np.zeros((0, 4))
        angles = self._track.angles(t, q)
        data = {name: states[:, i] for i, name in enumerate(EULER_NAMES[:3])}
        data.update({name: angles[:, i] for i, name in enumerate(EULER_NAMES[3:])})
        data.update({name: q[:, i] for i, name in enumerate(QUATERNION_NAMES)})
        data.update(self.velocity_columns(t, states, inputs, [rotation_entries(*row) for row in q.tolist()]))
        return data
