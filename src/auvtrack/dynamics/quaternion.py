"""Fossen's 6-DOF plant and the computed-torque stage with a unit quaternion for the attitude (issue 21).

State of :class:`QuaternionDynamicPlant`: O's position (x, y, z), NED, m; ``q = (q0, q1, q2, q3)``, scalar
first; ``nu_r`` (6), body axes; then the lagged thrusts (N), as :class:`~auvtrack.dynamics.plant.DynamicPlant`
without its Euler angles::

    p' = R(q) nu_r[:3] + v_c,   q' = T(q) omega + (k/2)(1 - q^T q) q,   nu_r' = M^-1 (tau - C nu_r - D nu_r - g)

g depends on the rotation alone (through R's third row); the model's statement takes it as cos and sin
of phi and theta, given here by the principal Euler angles of q, which are the same rotation at every
attitude, the vertical included (:func:`auvtrack.attitude.euler.to_euler`: atan2 only).

:class:`QuaternionVelocityStage`: the computed torque (D3) on the quaternion law. For E's position alone
(he = x, y, z, any ha: Exercise 3) the compiled :func:`~auvtrack.dynamics.velocity_law.dynamic_law` is
exact with J1 = R(q) (its J2 rows belong to controlled angles only). For a fully actuated vehicle with all
six outputs (he = ha = all) the stage is plain Python: V_adr of the quaternion law and its exact rate
(:func:`auvtrack.attitude.error.command_rate` for the attitude, the product rule on R(q)^T u_p for E's
position), then ``(M^-1 G) w_f = V_adr' + K_v (V_adr - nu_r) + M^-1 n`` and ``tau = G w_f`` (D3 with L = I).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.error import command_rate
from auvtrack.attitude.euler import to_euler
from auvtrack.attitude.quaternion import norm_correction, rate, rotation_entries, rotation_matrix
from auvtrack.dynamics.plant import DynamicPlant, stopped
from auvtrack.dynamics.stages import VelocityCommand
from auvtrack.errors import ConfigError, SimulationFailed
from auvtrack.kinematics.actuation import VELOCITY_NAMES
from auvtrack.kinematics.law import water_along
from auvtrack.kinematics.plant import STATE_NAMES as EULER_NAMES
from auvtrack.kinematics.products import point, rotate, rotate_back
from auvtrack.kinematics.quaternion_plant import NORM_GAIN, EulerTrack, unit_attitude
from auvtrack.signals import QUATERNION_NAMES, signals_for

__all__ = ["QuaternionDynamicPlant", "QuaternionVelocityStage", "euler_pose"]

_POSE = ("x", "y", "z") + QUATERNION_NAMES


def euler_pose(pose: Sequence[float]) -> list[float]:
    """``(x, y, z, phi, theta, psi)`` of a pose ``(x, y, z, q)``: the principal Euler angles of q (rad), the same
    rotation (what the model's g(eta) and a current's lookup read)."""
    return [float(pose[0]), float(pose[1]), float(pose[2]), *to_euler(*(float(v) for v in pose[3:7]))]


def _cross(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


class QuaternionDynamicPlant(DynamicPlant):
    """:class:`~auvtrack.dynamics.plant.DynamicPlant` with ``(x, y, z, q)`` for its pose: no gimbal lock.

    Parameters as for :class:`~auvtrack.dynamics.plant.DynamicPlant`, and ``start`` (3,), rad: the initial
    Euler angles, the branch the continuous Euler outputs start on.
    """

    def __init__(self, model, current, thrusters: Sequence | None = None,
                 initial_velocity: Sequence[float] = (0.0,) * 6, start: Sequence[float] = (0.0, 0.0, 0.0)):
        super().__init__(model, current, thrusters, initial_velocity)
        self.state_names = _POSE + VELOCITY_NAMES + tuple(self.thrust_names[i] for i in self._lagged)
        self.signals = signals_for(EULER_NAMES + QUATERNION_NAMES) + self.signals[len(EULER_NAMES):]
        self._track = EulerTrack(start)

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """``(x, y, z, q, initial_velocity, zero lagged thrusts)`` for a pose (x, y, z m; phi, theta, psi rad)."""
        from auvtrack.attitude.euler import from_euler

        return ([float(v) for v in pose[:3]] + list(from_euler(*(float(a) for a in pose[3:6])))
                + list(self.initial_velocity) + [0.0] * len(self._lagged))

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``((x, y, z, q/|q|), nu_r)``."""
        return unit_attitude(x), x[7:13]

    def thrust(self, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """As :meth:`DynamicPlant.thrust`, the lagged thrusts after the 13 pose and velocity states."""
        return super().thrust(list(x[:12]) + list(x[13:]), u) if self._lagged else list(u)

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """dx/dt for thrust commands (n,) or tau (6,)."""
        pose, nu_r = unit_attitude(x), x[7:13]
        tau = self.tau(x, u)
        acc = self._accel(euler_pose(pose), nu_r, tau)
        R = rotation_entries(*pose[3:7])
        if self._at is not None:
            cx, cy, cz = self._at(t, pose)
        else:
            cx, cy, cz = self._steady or self.current(t)
        vx, vy, vz = rotate(R, nu_r[0], nu_r[1], nu_r[2])
        q0, q1, q2, q3 = x[3], x[4], x[5], x[6]
        dq = rate(q0, q1, q2, q3, nu_r[3], nu_r[4], nu_r[5])
        c = norm_correction(q0, q1, q2, q3, NORM_GAIN)
        out = [vx + cx, vy + cy, vz + cz, dq[0] + c[0], dq[1] + c[1], dq[2] + c[2], dq[3] + c[3], *acc]
        for k, (i, inv) in enumerate(zip(self._lagged, self._inv_lag)):
            out.append(stopped(x[13 + k], (u[i] - x[13 + k]) * inv, *self._stops[k]))
        return out

    @property
    def stops(self) -> tuple[tuple[int, float, float], ...]:
        """``(index, lower, upper)`` of the lagged thrusts (N), after the 13 pose and velocity states."""
        return tuple((13 + k, lo, hi) for k, (lo, hi) in enumerate(self._stops))

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """As :meth:`DynamicPlant.outputs`, with continuous Euler angles and ``q0 .. q3`` (unit)."""
        q = states[:, 3:7] / np.linalg.norm(states[:, 3:7], axis=1)[:, None] if len(t) else np.zeros((0, 4))
        angles = self._track.angles(t, q)
        data = {name: states[:, i] for i, name in enumerate(EULER_NAMES[:3])}
        data.update({name: angles[:, i] for i, name in enumerate(EULER_NAMES[3:])})
        data.update({name: states[:, 7 + i] for i, name in enumerate(VELOCITY_NAMES)})
        data.update({name: q[:, i] for i, name in enumerate(QUATERNION_NAMES)})
        data.update(self.force_columns(t, states, inputs, rotation_matrix(q) if len(t) else np.zeros((0, 3, 3))))
        return data


class QuaternionVelocityStage:
    """Computed torque (D1-D3) on the quaternion law; the stage of a :class:`QuaternionDynamicPlant`.

    Parameters
    ----------
    inner : VelocityStage
        The Euler stage of the same law, model, K_v and thrusters (its compiled law, model and signals).

    The reference attitude, its angular velocity and acceleration come from the law
    (:meth:`~auvtrack.kinematics.quaternion_law.QuaternionController.attitude_jet`), exact.
    """

    reads_command = False

    def __init__(self, inner: Any):
        self.inner = inner
        self.law = inner.law
        self.signals = inner.signals
        a = self.law.actuation
        self._position_only = a.he[:3] == (True,) * 3 and not any(a.he[3:])
        self._full = all(a.he) and all(a.ha)
        if not (self._position_only or self._full):
            raise ConfigError("simulation.attitude", "quaternion with dynamics needs he = x, y, z (any actuation) "
                              "or all six outputs on a fully actuated vehicle")
        law = self.law
        packed = law._packed
        from auvtrack.kinematics.velocities import LAW

        self._mp = np.asarray(packed[LAW:LAW + 18]).reshape(6, 3)
        self._ma = np.asarray(packed[LAW + 18:LAW + 36]).reshape(6, 3)
        self._lam = np.asarray(law.gain[:3])
        self._k = law._k
        self._kv = np.asarray(inner.velocity_gain)
        minv = np.asarray(inner.model.mass_matrix_inv, dtype=float)
        self._minv = minv
        self._system = minv @ inner.basis  # M^-1 G (L = I: no unactuated velocity)
        self._basis = inner.basis

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        """``u_cmd ... r_cmd`` as :meth:`VelocityStage.outputs`."""
        return self.inner.outputs(t, states, values)

    def __call__(self, t: float, x: Sequence[float], upstream: Any = None) -> VelocityCommand:
        """tau and V_adr at ``t`` (s) for the plant state ``x`` ((x, y, z, q), nu_r, ...)."""
        pose, nu_r = unit_attitude(x), [float(v) for v in x[7:13]]
        eta = euler_pose(pose)
        bias = self.inner._forces(eta, nu_r)
        current = self.law.current
        if getattr(current, "velocity", None) is not None:
            vc, dvc = current.velocity, (0.0, 0.0, 0.0)
        else:
            vc, dvc = water_along(current, t, eta, nu_r)
        if self._position_only:
            p, dp, ddp = self.law.reference.path.jet(t, 2)
            zero = (0.0, 0.0, 0.0)
            tau, v_adr, _ = self.inner._law(list(pose[:3]) + [0.0, 0.0, 0.0], nu_r, tuple(p) + zero,
                                            tuple(dp) + zero, tuple(ddp) + zero, vc, dvc, bias, t,
                                            rotation=rotation_entries(*pose[3:7]))
            return VelocityCommand(tau, v_adr)
        v_adr, drift = self.rate(t, pose, nu_r, vc, dvc)
        rhs = drift + self._kv * (v_adr - np.asarray(nu_r)) + self._minv @ np.asarray(bias)
        try:
            wf = np.linalg.solve(self._system, rhs)
        except np.linalg.LinAlgError:
            raise SimulationFailed(f"the dynamic law is singular at t = {t:.6g} s: M^-1 G cannot be inverted") from None
        return VelocityCommand((self._basis @ wf).tolist(), v_adr.tolist())

    def rate(self, t: float, pose: Sequence[float], nu_r: Sequence[float], vc: Sequence[float],
             dvc: Sequence[float]) -> tuple[NDArray, NDArray]:
        """``(V_adr, dV_adr/dt)``, shape (6,) each, of a fully actuated vehicle at ``(pose, nu_r)`` (D2, exact).

        Position of E: ``z_p = R^T u_p`` with ``u_p = dp_d + Lambda (p_d - p_E)`` (eq. 22-26), ``z_p' = -omega x
        z_p + R^T (ddp_d + Lambda (dp_d - p_E'))``, ``p_E' = R (v + omega x r_E)`` over ground; attitude:
        omega_c and omega_c' (:func:`~auvtrack.attitude.error.command_rate`); ``V_adt = M_p z_p + M_a omega_c``
        (eq. 37, the law's own matrices) and its rate alike; ``V_adr = V_adt - (R^T v_c, 0)`` (eq. 38).
        """
        law = self.law
        q = tuple(pose[3:7])
        R = rotation_entries(*q)
        omega = nu_r[3:6]
        vcb = rotate_back(R, *(float(c) for c in vc))
        v_ground = [nu_r[i] + vcb[i] for i in range(3)]
        p, dp, ddp = law.reference.path.jet(t, 2)
        ex, ey, ez = law.actuation.control_point
        p_e = point(R, pose[0], pose[1], pose[2], ex, ey, ez)
        lam = self._lam
        u_p = [float(dp[i]) + lam[i] * (float(p[i]) - p_e[i]) for i in range(3)]
        spin = _cross(omega, (ex, ey, ez))
        dp_e = rotate(R, *(v_ground[i] + spin[i] for i in range(3)))
        du_p = [float(ddp[i]) + lam[i] * (float(dp[i]) - dp_e[i]) for i in range(3)]
        z_p = rotate_back(R, *u_p)
        turn = _cross(omega, z_p)
        dz_p = [b - a for a, b in zip(turn, rotate_back(R, *du_p))]
        q_d, w_d, dw_d = law.attitude_jet(t)
        from auvtrack.attitude.error import command

        w_c = command(q_d, q, w_d, self._k)
        dw_c = command_rate(q_d, q, w_d, dw_d, omega, self._k)
        dvcb = [b - a for a, b in zip(_cross(omega, vcb), rotate_back(R, *(float(c) for c in dvc)))]
        v_adr = self._mp @ np.asarray(z_p) + self._ma @ np.asarray(w_c) - np.concatenate([vcb, np.zeros(3)])
        drift = self._mp @ np.asarray(dz_p) + self._ma @ np.asarray(dw_c) - np.concatenate([dvcb, np.zeros(3)])
        return v_adr, drift
