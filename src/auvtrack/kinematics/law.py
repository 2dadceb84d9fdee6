"""The kinematic control law: V_adt of eq. (37) and V_adr of eq. (38).

Feedback linearisation with feedforward plus proportional feedback (eq. 19-30):
the controlled outputs of E must move with ``u = deta_d + Lambda (eta_d - eta_E)``
(reduced to he), so that the error obeys ``de/dt = -Lambda e`` (eq. 26). The
actuated CG velocities that achieve it, given the drift of the unactuated ones
(the sea current), are (eq. 37)::

    V_adt = Sh^-1 ( J^-1 u - Shu V_u ),   V_adr = V_adt - V_curr   (eq. 38)

with ``J = J[he, he]``, ``V_u`` the unactuated CG velocities over ground (the
current's components in body axes; the vehicle holds them at zero relative to
the water) and ``V_curr = ha .* (u_c, v_c, w_c, 0, 0, 0)``.

Eq. (37) with the reduced ``J[he, he]`` is exact when he takes the position
block and the angle block of eta whole or not at all (every case of the
lecture). For any other he, ``J[he, :]`` has entries outside he and this module
uses the exact general form ``V_adt = (J S)[he, ha]^-1 (u - (J S)[he, hu] V_u)``,
which reduces to eq. (37) in the block case.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.errors import ConfigError, SimulationFailed
from auvtrack.kinematics import velocities
from auvtrack.kinematics.actuation import OUTPUT_NAMES, Actuation
from auvtrack.kinematics.products import point, rotate, rotate_back
from auvtrack.kinematics.rotations import j1, j1_entries, jacobian
from auvtrack.ocean.currents import ConstantCurrent
from auvtrack.references import Reference
from auvtrack.rules import GAIN, within
from auvtrack.signals import signals_for
from auvtrack.simulation.blocks import Current

if TYPE_CHECKING:
    from auvtrack.dynamics.velocity_law import LawRate

__all__ = ["KinematicController", "Command", "water_along"]

_TWO_PI = 2.0 * math.pi
_ZERO6 = (0.0,) * 6


class Command(NamedTuple):
    """What the kinematic law asks of the vehicle at one instant.

    Attributes
    ----------
    v_adt : ndarray, shape (k,)
        Actuated CG velocities over ground, body axes (eq. 37).
    v_adr : ndarray, shape (k,)
        Actuated CG velocities relative to the water (eq. 38): the reference
        for a dynamic control law.
    nu_water : ndarray, shape (6,)
        (u, v, w, p, q, r) relative to the water: V_adr on the actuated
        entries, the plant's own on the unactuated ones (zero for the
        kinematic plant).
    nu_ground : ndarray, shape (6,)
        CG velocities over ground, body axes: ``nu_water + (v_c^B, 0, 0, 0)``.
    error : ndarray, shape (k,)
        ``eta_d - eta_E`` on the controlled outputs (eq. 22); angle errors
        wrapped to [-pi, pi].
    current_body : ndarray, shape (3,)
        The current in body axes, m/s.
    """

    v_adt: NDArray
    v_adr: NDArray
    nu_water: NDArray
    nu_ground: NDArray
    error: NDArray
    current_body: NDArray


def _gives_float_tuples(reference) -> bool:
    """Whether ``reference(t)`` gives two tuples of Python floats (a SymPy constant may give an int)."""
    try:
        values = [reference(t) for t in (0.0, 1.0)]
    except Exception:  # noqa: BLE001  (evaluated again, and refused with its key, by the scenario's checks)
        return False
    return all(type(v) is tuple and all(type(c) is float for c in v) for pair in values for v in pair)


def _gains(gain: float | Sequence[float], k: int) -> tuple[float, ...]:
    try:
        values = np.atleast_1d(np.asarray(gain, dtype=float)).ravel()
    except (TypeError, ValueError):  # a text or a ragged list: said as the file's reader says it
        raise ConfigError("controller.gain", f"each gain must be a finite number > 0, got {gain!r}") from None
    if values.size == 1:
        values = np.repeat(values, k)
    if values.size != k:
        raise ConfigError(
            "controller.gain", f"expected one number or {k} (one per controlled output), got {values.size}"
        )
    if not np.all(np.isfinite(values)) or np.any(values <= 0):
        raise ConfigError("controller.gain", f"each gain must be a finite number > 0, got {values.tolist()}")
    return tuple(within(float(v), "controller.gain", GAIN) for v in values)


class KinematicController:
    """Kinematic tracking law for any masks ha, he (eq. 19-38).

    Parameters
    ----------
    actuation : Actuation
        Masks and control point; realizability is checked on construction.
    gain : float or sequence of float
        Lambda, 1/s: one value for all controlled outputs or one each.
    reference : Reference
        eta_Ed(t) with exact derivatives (the feedforward, eq. 20).
    current : ConstantCurrent, optional
        The sea current, assumed known to the controller (its drift is
        compensated through ``Shu V_u``). One that varies in space
        (:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`) is read at O, the position of the
        pose the law is given (the point where the plants read it: the feedforward is then exact),
        and its rate along O's motion (:meth:`rate`).
    as_printed : bool, optional
        Reproduce the lecture program's ``J'`` in place of ``J^-1`` (errata,
        bug 1). Only for the ``lecture-program`` reproduction.
    """

    def __init__(
        self,
        actuation: Actuation,
        gain: float | Sequence[float],
        reference: Reference,
        current: Current | None = None,
        *,
        as_printed: bool = False,
    ):
        self.actuation = actuation
        self.reference = reference
        self.current = current if current is not None else ConstantCurrent()
        self.as_printed = bool(as_printed)
        self._steady_current = self.current.velocity if isinstance(self.current, ConstantCurrent) else None
        self._at = getattr(self.current, "at", None)  # a current that varies in space: read at O
        a = actuation
        self._ctrl = a.controlled
        self._act = a.actuated
        self._unact = a.unactuated
        self.gain = _gains(gain, len(self._ctrl))
        self._angle = tuple(i >= 3 for i in self._ctrl)
        self._dynamic_law = None  # the compiled law of :meth:`rate`, made on first use
        self._has_pos = a.he[0]
        self._has_ang = a.he[3]
        self._block = a.block_complete
        if as_printed and not self._block:
            raise ConfigError(
                "controller.as_printed", "the lecture program's law needs he = position and/or angle blocks whole"
            )
        # The block case's numbers for the compiled statement of eq. (37) (:mod:`.velocities`).
        self._packed = velocities.pack(a, self.gain) if self._block else None
        self._float_reference = _gives_float_tuples(reference)  # else each call converts (the compiled law's types)
        self._angular_drift = any(j >= 3 for j in self._unact)
        if self._block:  # load (or compile) the statement now, so that no run's wall-time budget pays for it
            zeros, eye = (0.0,) * 6, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
            velocities.block_law(self._packed, 0, 1, eye, 1.0, 0.0, 1.0, 0.0, *zeros, zeros, zeros, *zeros,
                                 self._has_pos, self._has_ang, self.as_printed, self._angular_drift)
        # (index in eta, gain, is an angle) per controlled output: the general form's feedback.
        self._outputs = tuple(zip(self._ctrl, self.gain, self._angle))
        order = self._act + self._unact  # nu[j] = (V_a + V_u)[scatter[j]] in the general form
        self._scatter = tuple(order.index(j) for j in range(6))
        self._r = a.control_point
        self._s = a.s

    #: Entries of the plant's state that make the pose the law reads (x, y, z, phi, theta, psi).
    pose_size = 6

    # ------------------------------------------------------------------ core
    def _law(self, t: float, pose: Sequence[float], nu_r: Sequence[float] = _ZERO6):
        """Scalar core shared by the integrator and :meth:`command`.

        ``nu_r`` holds the CG velocities relative to the water that the plant
        reports (body axes); only its unactuated entries are read: they and the
        current make the drift ``V_u`` of eq. (37).

        Returns ``(nu_ground, error, R, trig, vcb)`` as Python floats/tuples.
        """
        px, py, pz, phi, th, psi = pose  # floats: the loop's x.tolist(), command()'s conversion
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
        R = j1_entries(cf, sf, ct, st, math.cos(psi), math.sin(psi))
        if self._at is not None:
            cx, cy, cz = self._at(t, pose)
        else:
            cx, cy, cz = self._steady_current or self.current(t)
        vcb = rotate_back(R, float(cx), float(cy), float(cz))
        eta_d, deta_d = self.reference(t)
        if self._block:
            nu, e = velocities.block_law(
                self._packed, 0, 1, R, cf, sf, ct, st, px, py, pz, phi, th, psi,
                eta_d if self._float_reference else tuple(map(float, eta_d)),
                deta_d if self._float_reference else tuple(map(float, deta_d)),
                vcb[0] + nu_r[0], vcb[1] + nu_r[1], vcb[2] + nu_r[2], float(nu_r[3]), float(nu_r[4]), float(nu_r[5]),
                self._has_pos, self._has_ang, self.as_printed, self._angular_drift)
            return list(nu), [e[i] for i in self._ctrl], R, (cf, sf, ct, st), vcb
        ex, ey, ez = self._r
        eta_e = point(R, px, py, pz, ex, ey, ez) + (phi, th, psi)
        err = []
        u = []
        for i, lam, is_angle in self._outputs:
            e = eta_d[i] - eta_e[i]
            if is_angle:
                e = math.remainder(e, _TWO_PI)
            err.append(e)
            u.append(deta_d[i] + lam * e)
        # Unactuated CG velocities over ground: the current plus the plant's own velocity relative to the
        # water (zero for the kinematic plant: the lecture's assumption).
        vu = [vcb[j] + nu_r[j] if j < 3 else nu_r[j] for j in self._unact]
        va = self._general(t, pose, u, vu) + vu
        return [va[k] for k in self._scatter], err, R, (cf, sf, ct, st), vcb

    def _general(self, t, pose, u, vu):
        """Exact law for he that splits a block: solve (J S)[he, ha] V_a = u - (J S)[he, hu] V_u."""
        js = jacobian(np.asarray(pose[3:], dtype=float)) @ self._s
        rows = js[list(self._ctrl)]
        ma = rows[:, list(self._act)]
        rhs = np.asarray(u, dtype=float)
        if self._unact:
            rhs = rhs - rows[:, list(self._unact)] @ np.asarray(vu)
        if np.linalg.cond(ma) > 1e12:
            raise SimulationFailed(
                f"not realizable at t = {t:.6g} s: (J S)[he, ha] is singular at attitude "
                f"(phi, theta, psi) = ({pose[3]:.4g}, {pose[4]:.4g}, {pose[5]:.4g}) rad"
            )
        return np.linalg.solve(ma, rhs).tolist()

    # ---------------------------------------------------------------- public
    #: The signals :meth:`outputs` returns.
    signals = signals_for(("xe", "ye", "ze", "xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref")
                          + tuple(f"err_{n}" for n in OUTPUT_NAMES))

    def rate(self, t: float, eta: ArrayLike, nu_r: ArrayLike) -> LawRate:
        """V_adr and its exact time derivative along the motion of a plant at ``(eta, nu_r)``.

        ``dV_adr/dt = rate.drift + rate.coupling @ nu_r_dot[hu]``: the feedforward
        of a velocity controller stage (D2: the compiled statement
        :func:`~auvtrack.dynamics.velocity_law.dynamic_law`), fed with this law's gains, its reference's jet
        (:meth:`~auvtrack.references.Reference.jet`) and its current's rate.

        Parameters
        ----------
        t : float
            Time, s.
        eta : array_like, shape (6,)
            Pose of the body origin, inertial (m, rad).
        nu_r : array_like, shape (6,)
            The plant's actual velocities relative to the water, body axes
            (for the kinematic plant, which moves with V_adr: ``command(t, eta).nu_water``).
        """
        if self.as_printed:
            raise ConfigError("controller.as_printed", "the lecture program's law (J' for J^-1) has no exact rate")
        t = float(t)
        eta_d, deta_d, ddeta_d = self.reference.jet(t)
        pose: list[float] = np.asarray(eta, dtype=float).tolist()
        water: list[float] = np.asarray(nu_r, dtype=float).tolist()
        return self._rate_law().rate(pose, water, eta_d, deta_d, ddeta_d, *water_along(self.current, t, pose, water), t)

    def _rate_law(self):
        """The compiled dynamic law for this law's masks and gains (its rate needs no model: M = I, K_v = 1)."""
        if self._dynamic_law is None:
            from auvtrack.dynamics.velocity_law import DynamicLaw

            k = len(self.actuation.actuated)
            self._dynamic_law = DynamicLaw(self.actuation, self.gain, [1.0] * k, np.eye(6),
                                           np.eye(6)[:, list(self.actuation.actuated)])
        return self._dynamic_law

    def head_position(self, pose: ArrayLike) -> NDArray:
        """Position of E, inertial, for CG poses of shape (..., 6): shape (..., 3) (eq. 5)."""
        pose = np.asarray(pose, dtype=float)
        return pose[..., :3] + j1(pose[..., 3:]) @ np.asarray(self.actuation.control_point)

    def outputs(self, t: NDArray, poses: NDArray) -> dict[str, NDArray]:
        """E, its reference and the errors at samples: ``t`` (n,), ``poses`` (n, 6) -> arrays (n,).

        The reference angles are put on the 2 pi branch nearest the vehicle's,
        the errors ``eta_d - eta_E`` (eq. 22) wrapped to [-pi, pi].
        """
        data = {}
        head = self.head_position(poses)
        data["xe"], data["ye"], data["ze"] = head.T
        eta_d, _ = self.reference.sample(t)
        eta_e = np.column_stack([head, poses[:, 3:]])
        err = eta_d - eta_e
        err[:, 3:] = np.remainder(err[:, 3:] + np.pi, 2 * np.pi) - np.pi
        ref = eta_e + err  # angles on the branch nearest the vehicle's own
        for i, name in enumerate(("xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref")):
            data[name] = ref[:, i]
        for i, name in enumerate(OUTPUT_NAMES):
            data[f"err_{name}"] = err[:, i]
        return data

    def command(self, t: float, pose: ArrayLike, nu_r: ArrayLike | None = None) -> Command:
        """Evaluate the law at time ``t`` for the CG pose ``pose``.

        Parameters
        ----------
        t : float
            Time, s.
        pose : array_like, shape (6,)
            CG pose (x, y, z, phi, theta, psi), inertial, m and rad.
        nu_r : array_like, shape (6,), optional
            CG velocities relative to the water, body axes, as the plant has
            them; the law reads the unactuated entries (the drift of eq. 37).
            Default zeros: the kinematic plant, where the vehicle holds its
            unactuated velocities at zero relative to the water.

        Returns
        -------
        Command
        """
        pose = [float(v) for v in np.asarray(pose, dtype=float).ravel()]
        water = _ZERO6 if nu_r is None else [float(v) for v in np.asarray(nu_r, dtype=float).ravel()]
        nu, err, _, _, vcb = self._law(float(t), pose, water)
        nu_ground = np.asarray(nu)
        nu_water = nu_ground - np.concatenate([vcb, np.zeros(3)])
        unact = list(self._unact)
        nu_water[unact] = 0.0 if nu_r is None else np.asarray(water)[unact]
        act = list(self._act)
        return Command(
            v_adt=nu_ground[act],
            v_adr=nu_water[act],
            nu_water=nu_water,
            nu_ground=nu_ground,
            error=np.asarray(err),
            current_body=np.asarray(vcb),
        )


def water_along(current: Any, t: float, eta: Sequence[float], nu_r: Sequence[float]) -> tuple[tuple, tuple]:
    """``(v_c, dv_c/dt)`` (inertial NED, m/s and m/s^2) the law reads for a vehicle at ``(eta, nu_r)``.

    A current of time alone gives ``(current(t), current.rate(t))``; one that varies in space gives its
    value at O (``eta[:3]``) and its rate along O's motion ``p' = J1(eta) nu_r[:3] + v_c`` (the velocity
    over ground of a plant integrating nu_r, eq. 10): local plus convective.
    """
    along = getattr(current, "along", None)
    if along is None:
        return current(t), current.rate(t)
    cf, sf, ct, st = math.cos(eta[3]), math.sin(eta[3]), math.cos(eta[4]), math.sin(eta[4])
    R = j1_entries(cf, sf, ct, st, math.cos(eta[5]), math.sin(eta[5]))
    gx, gy, gz = rotate(R, float(nu_r[0]), float(nu_r[1]), float(nu_r[2]))
    return current.along_relative(t, eta, (gx, gy, gz))
