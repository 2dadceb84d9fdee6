"""The kinematic law on a quaternion pose (issue 21): E's position as in eq. (21-37), the attitude by q_e.

The pose is ``(x, y, z, q0, q1, q2, q3)`` (:mod:`auvtrack.kinematics.quaternion_plant`). The position
part of the law is the lecture's block law (:func:`auvtrack.kinematics.velocities.block_law`, eq.
22-37) with ``J1 = R(q)``: the same statement, called without its angle block. A controlled
attitude replaces ``J2^-1 (deta_d + Lambda e)`` by the body rates of the quaternion attitude law
(:func:`auvtrack.attitude.error.command`, rotation-vector form, spec ``quaternion.md``)::

    omega_c = R_e^T omega_d - k theta_e n_e,    q_e = q_d^* (x) q

whose error angle decays as ``exp(-k t)`` along the shortest rotation; ``omega_c`` enters eq. (37)
where the Euler law's ``J2^-1 u_a`` does (through ``Sh^-1`` and the scatter of
:func:`~auvtrack.kinematics.velocities.pack`). The reference attitude is a rotation R_d with its exact
omega_d (:func:`auvtrack.attitude.references.frame_of`), never Euler rates: no singularity where the
frame is smooth. Under-actuated masks keep the lecture's reduced form for E's position; the
uncontrolled attitude is the plant's, integrated without singularity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.error import command as attitude_command
from auvtrack.attitude.error import error_angle_array, error_quaternion, to_rotation_vector
from auvtrack.attitude.euler import body_rates_rate, from_euler, to_euler_near
from auvtrack.attitude.quaternion import from_matrix, rotation_entries, rotation_matrix
from auvtrack.attitude.references import frame_of
from auvtrack.errors import ConfigError
from auvtrack.kinematics import velocities
from auvtrack.kinematics.actuation import OUTPUT_NAMES, Actuation
from auvtrack.kinematics.law import _ZERO6, KinematicController
from auvtrack.kinematics.products import body_rates, rotate_back
from auvtrack.kinematics.quaternion_plant import EulerTrack
from auvtrack.references import Reference, Tangent
from auvtrack.signals import signals_for
from auvtrack.simulation.blocks import Current

__all__ = ["QuaternionController"]

class QuaternionController(KinematicController):
    """The kinematic tracking law on a pose ``(x, y, z, q)``: eq. (21-37) for E, the quaternion law for the angles.

    Parameters
    ----------
    actuation : Actuation
        Masks and control point; he must take E's position and the angles whole or not at all
        (the block case of eq. 37, every case of the lecture).
    gain : float or sequence of float
        Lambda, 1/s, as for :class:`~auvtrack.kinematics.law.KinematicController`; the three angle
        gains must be equal (the attitude error is one rotation: it decays at one rate).
    reference : Reference
        E's path and its attitude rule, taken as a rotation (:func:`~auvtrack.attitude.references.frame_of`).
    current : Current, optional
        The sea current the law assumes known.
    start : sequence of 3 float
        The initial Euler angles, rad: the branch of the continuous Euler outputs.
    """

    #: Entries of the plant's state that make the pose the law reads: position and q.
    pose_size = 7

    def __init__(self, actuation: Actuation, gain: float | Sequence[float], reference: Reference,
                 current: Current | None = None, start: Sequence[float] = (0.0, 0.0, 0.0)):
        super().__init__(actuation, gain, reference, current)
        if not self._block:
            raise ConfigError("simulation.attitude", "quaternion needs he taking E's position and the angles whole "
                              "or not at all (the block case of eq. 37)")
        angle_gains = [g for i, g in zip(self._ctrl, self.gain) if i >= 3]
        if angle_gains and max(angle_gains) != min(angle_gains):
            raise ConfigError("controller.gain", f"with simulation.attitude = \"quaternion\" the three angle gains "
                              f"must be equal (one rotation error, one rate), got {angle_gains}")
        self._k = angle_gains[0] if angle_gains else 0.0
        attitude = reference.attitude
        self._frame = frame_of(attitude) if self._has_ang else None
        self._euler_rule = not (isinstance(attitude, Tangent) and attitude.lateral is not None)
        self._track = EulerTrack(start)
        self._prepared: dict[float, tuple] = {}  # the reference at the samples being output (:meth:`prepare`)
        m = self._packed[velocities.LAW + 18:velocities.LAW + 36] if self._packed is not None else np.zeros(18)
        self._from_rates = tuple(tuple(float(v) for v in m[3 * j:3 * j + 3]) for j in range(6))  # Sh^-1 columns

    signals = KinematicController.signals + signals_for(("err_rot",))

    def rate(self, t, eta, nu_r):
        """Not the Euler law's: the rate of V_adr on a quaternion pose is
        :meth:`auvtrack.dynamics.quaternion.QuaternionVelocityStage.rate` (fully actuated) or the compiled law
        with J1 = R(q) (E's position alone)."""
        raise ConfigError("simulation.attitude", "the quaternion law's rate is QuaternionVelocityStage.rate "
                          "(auvtrack.dynamics.quaternion), not the Euler law's KinematicController.rate")

    def attitude_reference(self, t: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """``(q_d, omega_d)`` at time t: the reference rotation and its angular velocity, rad/s, in its own axes."""
        return self._reference(t)[2:]

    def attitude_jet(self, t: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """``(q_d, omega_d, omega_d')`` at time t: the reference rotation, its angular velocity (rad/s) and
        acceleration (rad/s^2) in its own axes, exact; the feedforward of the computed torque (D2).

        As :meth:`_reference`: an Euler rule through ``omega_d = J2^-1 eta'`` and
        ``omega_d' = (d/dt J2^-1) eta' + J2^-1 eta''`` (:func:`~auvtrack.attitude.euler.body_rates_rate`; the
        reference's exact jet; neither singular at theta = +-90 deg), a tangent with ``lateral`` through its
        frame (:class:`~auvtrack.attitude.references.TangentFrame`).
        """
        assert self._frame is not None
        if not self._euler_rule:
            r, w, dw = self._frame(t, self.reference.path.jet(t, 3))
            return from_matrix(*r.ravel().tolist()), tuple(w.tolist()), tuple(dw.tolist())
        eta_d, deta_d, ddeta_d = self.reference.jet(t)
        phi, th, psi = (float(a) for a in eta_d[3:])
        trig = (math.cos(phi), math.sin(phi), math.cos(th), math.sin(th))
        rates = tuple(float(v) for v in deta_d[3:])
        omega_d = body_rates(*trig, *rates)
        turn = body_rates_rate(*trig, rates[0], rates[1], *rates)  # (d/dt J2^-1) eta'
        accel = body_rates(*trig, *(float(a) for a in ddeta_d[3:]))  # J2^-1 eta''
        return from_euler(phi, th, psi), omega_d, (turn[0] + accel[0], turn[1] + accel[1], turn[2] + accel[2])

    def prepare(self, times: NDArray) -> None:
        """Evaluate the reference at the sample times ``times`` (s) at once, for the commands that follow.

        The outputs (:meth:`auvtrack.simulation.loop.ClosedLoop.outputs`) evaluate the law at every sample;
        a frame (a tangent with ``lateral``) is then taken for all of them in one vectorised call instead
        of one call per sample (about 0.8 ms each). The same numbers as :meth:`_reference` gives, kept
        for those times only (the last block of samples).
        """
        self._prepared = {}
        if self._frame is None or self._euler_rule or len(times) == 0:
            return
        t = np.asarray(times, dtype=float)
        jet = self.reference.path.jet(t, 3)
        r, w, _ = self._frame(t, jet)
        r = np.broadcast_to(r, (len(t), 3, 3))
        w = np.broadcast_to(w, (len(t), 3))
        p = np.stack(np.broadcast_arrays(t, *jet[0])[1:], axis=-1)
        dp = np.stack(np.broadcast_arrays(t, *jet[1])[1:], axis=-1)
        for k, tk in enumerate(t.tolist()):
            self._prepared[tk] = (tuple(p[k].tolist()), tuple(dp[k].tolist()), from_matrix(*r[k].ravel().tolist()),
                                  tuple(w[k].tolist()))

    def _reference(self, t: float):
        """``(p_d, dp_d, q_d, omega_d)``: E's reference position (m) and velocity (m/s), then its attitude.

        An attitude rule whose Euler description is regular (look-at, fixed, expression, a tangent without
        ``lateral``) gives ``q_d = from_euler(angles)`` and ``omega_d = J2^-1 (rates)``: the same rotation and
        angular velocity as its frame (:mod:`auvtrack.attitude.references` states and tests the equality),
        in a few microseconds. A tangent with ``lateral`` is the frame itself (its R_d and exact omega_d,
        NumPy, about 0.8 ms a call): smooth through the vertical, where the Euler angles are not.
        """
        if t in self._prepared:
            return self._prepared[t]
        if self._frame is None or not self._euler_rule:
            p, dp, _ = self.reference.path(t)
            if self._frame is None:
                return p, dp, None, None
            r, w, _ = self._frame(t, self.reference.path.jet(t, 3))
            return p, dp, from_matrix(*r.ravel().tolist()), tuple(w.tolist())
        eta_d, deta_d = self.reference(t)
        phi, th, psi = (float(a) for a in eta_d[3:])
        q_d = from_euler(phi, th, psi)
        omega_d = body_rates(math.cos(phi), math.sin(phi), math.cos(th), math.sin(th), *(float(v) for v in deta_d[3:]))
        return eta_d[:3], deta_d[:3], q_d, omega_d

    def _law(self, t: float, pose: Sequence[float], nu_r: Sequence[float] = _ZERO6):
        """``(nu_ground, error, R, None, vcb)`` as the Euler law's core gives them; error holds E's position
        errors (m) and the error's rotation vector ``theta_e n_e`` (rad, vehicle's body axes) on the angles."""
        px, py, pz, q0, q1, q2, q3 = pose
        R = rotation_entries(q0, q1, q2, q3)
        if self._at is not None:
            cx, cy, cz = self._at(t, pose)
        else:
            cx, cy, cz = self._steady_current or self.current(t)
        vcb = rotate_back(R, float(cx), float(cy), float(cz))
        p, dp, q_d, omega_d = self._reference(t)
        eta_d = (float(p[0]), float(p[1]), float(p[2]), 0.0, 0.0, 0.0)
        deta_d = (float(dp[0]), float(dp[1]), float(dp[2]), 0.0, 0.0, 0.0)
        nu, e = velocities.block_law(
            self._packed, 0, 1, R, 1.0, 0.0, 1.0, 0.0, px, py, pz, 0.0, 0.0, 0.0, eta_d, deta_d,
            vcb[0] + nu_r[0], vcb[1] + nu_r[1], vcb[2] + nu_r[2], float(nu_r[3]), float(nu_r[4]), float(nu_r[5]),
            self._has_pos, False, False, self._angular_drift)
        nu = list(nu)
        err = list(e)
        if q_d is not None and self._has_ang:
            q = (q0, q1, q2, q3)
            w = attitude_command(q_d, q, omega_d, self._k)  # omega_c (spec quaternion.md: the law)
            m = self._from_rates
            for j in range(6):
                nu[j] += m[j][0] * w[0] + m[j][1] * w[1] + m[j][2] * w[2]
            err[3:6] = to_rotation_vector(*error_quaternion(q_d, q))
        return nu, [err[i] for i in self._ctrl], R, None, vcb

    def head_position(self, pose) -> NDArray:
        """Position of E, inertial, for poses of shape (..., 7) (position, q): shape (..., 3) (eq. 5, J1 = R(q))."""
        pose = np.asarray(pose, dtype=float)
        rotations = rotation_matrix(pose[..., 3:7])
        return pose[..., :3] + rotations @ np.asarray(self.actuation.control_point)

    def outputs(self, t: NDArray, poses: NDArray) -> dict[str, NDArray]:
        """E, its reference, the errors and ``err_rot`` at samples: ``t`` (n,), ``poses`` (n, 7) -> arrays (n,).

        The reference angles are the rule's own Euler angles when it has them (look-at, fixed, expression, a
        tangent without ``lateral``: the columns an Euler run writes), else the Euler triple of R_d nearest the
        vehicle's own continuous triple (:func:`~auvtrack.attitude.euler.to_euler_near`); the errors
        ``eta_d - eta_E`` (eq. 22) wrapped to [-pi, pi]; ``err_rot`` is the rotation angle of q_e (rad), with an
        uncontrolled attitude that of the attitude rule's rotation all the same (how far the free attitude is
        from it).
        """
        t = np.asarray(t, dtype=float)
        q = poses[:, 3:7] / np.linalg.norm(poses[:, 3:7], axis=1)[:, None] if len(t) else np.zeros((0, 4))
        head = self.head_position(np.column_stack([poses[:, :3], q]))
        angles = self._track.angles(t, q)
        frame = self._frame or frame_of(self.reference.attitude)
        path_jet = self.reference.path.jet(t, 3)
        r_d = np.broadcast_to(frame.matrix_jet(t, path_jet)[0], (len(t), 3, 3))
        q_d = np.array([from_matrix(*m.ravel().tolist()) for m in r_d]).reshape(len(t), 4)
        if self._euler_rule:  # a rule with Euler angles of its own: those, as an Euler run writes them
            own = self.reference.attitude.jet(t, path_jet)[0]
            ref_angles = np.column_stack([np.broadcast_to(np.asarray(a, dtype=float), t.shape) for a in own])
        else:  # a frame (a tangent with lateral): the triple of R_d nearest the vehicle's
            ref_angles = np.array([to_euler_near(*qd, *a) for qd, a in zip(q_d.tolist(), angles.tolist())])
        p = np.stack(np.broadcast_arrays(t, *path_jet[0])[1:], axis=-1)
        eta_d = np.column_stack([p, ref_angles.reshape(len(t), 3)])
        eta_e = np.column_stack([head, angles])
        err = eta_d - eta_e
        err[:, 3:] = np.remainder(err[:, 3:] + np.pi, 2 * np.pi) - np.pi
        ref = eta_e + err
        data = {"xe": head[:, 0], "ye": head[:, 1], "ze": head[:, 2]}
        for i, name in enumerate(("xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref")):
            data[name] = ref[:, i]
        for i, name in enumerate(OUTPUT_NAMES):
            data[f"err_{name}"] = err[:, i]
        data["err_rot"] = error_angle_array(q_d, q) if len(t) else np.zeros(0)
        return data
