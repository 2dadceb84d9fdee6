"""The vehicle with mass: Fossen's 6-DOF model as a :class:`~auvtrack.simulation.blocks.Plant`.

State ``x``: the pose of the body origin O, ``eta = (x, y, z, phi, theta, psi)``
(inertial NED, m and rad), then its velocity relative to the water
``nu_r = (u, v, w, p, q, r)`` (body axes, m/s and rad/s), then, for each
thruster with a time constant T > 0, its thrust f (N)::

    eta_dot  = J(eta) (nu_r + nu_c),   nu_c = (J1^T v_c, 0, 0, 0)          (eq. 10, with the current)
    nu_r_dot = M^-1 (tau - C(nu_r) nu_r - D(nu_r) nu_r - g(eta))           (D0)
    f_dot    = (f_cmd - f) / T                                              (first-order thrusters)
               zeroed where f is at or past a stop and f_dot points out of [lower, upper]
    tau      = B f

Integrating ``nu_r`` rather than ``nu = nu_r + nu_c`` is the same model
(Fossen's relative-velocity form; ``nu_c_dot`` is then implicit), and makes the
columns ``u ... r`` of a run the vehicle's velocities relative to the water
directly. The water may vary in time and space (a depth profile, waves:
:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`): v_c is then the water at O,
and the water's acceleration along the motion, ``dv_c/dt = dv/dt + (dv/dp) p'``,
enters through the relative form itself (for a neutrally buoyant body the
Froude-Krylov force of the accelerating water, rho V a_w, balances the rigid-body
part m a_w, so that nu_r obeys the equation above; a body heavier or lighter
than the water it displaces would feel (rho V - m) a_w more, left out).
The input ``u`` is the thrust command f_cmd (n,), N; for a vehicle
without thrusters it is tau itself (6,), N and N m.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES
from auvtrack.kinematics.products import euler_rates, rotate
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.kinematics.thrusters import configuration_matrix, thrust_limits, time_constants
from auvtrack.ocean.at_vehicle import is_ocean, ocean_columns, ocean_signals
from auvtrack.signals import Signal, signals_for

__all__ = ["DynamicPlant", "FORCE_NAMES", "stopped"]

#: Names of the generalised force entries (SNAME): surge, sway, heave force, roll, pitch, yaw moment.
FORCE_NAMES = ("tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N")


def stopped(state: float, rate: float, lower: float, upper: float) -> float:
    """The rate of an actuator state held by stops: 0 where the state is at or past a stop and the rate points
    out of ``[lower, upper]`` (a projection onto the range), else ``rate``. A lag toward a command beyond a
    stop then halts at the stop; inside, and toward the inside, the rate is unchanged."""
    if (state >= upper and rate > 0.0) or (state <= lower and rate < 0.0):
        return 0.0
    return rate


def force_signals() -> tuple[Signal, ...]:
    """Signals ``tau_X ... tau_N``: the generalised force applied, body axes."""
    return tuple(Signal(n, "N" if i < 3 else "N m", "body", f"generalised force applied, {n[4:]} (tau = B f)", n)
                 for i, n in enumerate(FORCE_NAMES))


class DynamicPlant:
    """Fossen's model of one vehicle, driven by thrust commands (or tau), in a sea current.

    Parameters
    ----------
    model : auvtrack.vehicles.model.VehicleModel
        M, C, D, g of the vehicle (the plant's truth), about its body origin O.
    current : Current
        Sea current over ground, inertial NED, m/s. One that varies in space
        (:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`: a profile, waves) is evaluated at O; its
        rate along the motion is implicit in the relative-velocity form (module notes).
    thrusters : sequence of Thruster, optional
        Thrusters (positions from O); None: the input is tau itself.
    initial_velocity : sequence of 6 float
        nu_r at t = 0, body axes, m/s and rad/s.
    """

    def __init__(self, model, current, thrusters: Sequence | None = None,
                 initial_velocity: Sequence[float] = (0.0,) * 6):
        self.model = model
        self.current = current
        self.thrusters = tuple(thrusters) if thrusters else ()
        self.initial_velocity = tuple(float(v) for v in initial_velocity)
        n = len(self.thrusters)
        self.configuration = configuration_matrix(self.thrusters) if n else np.eye(6)
        lags = time_constants(self.thrusters) if n else np.zeros(0)
        self._lagged = tuple(i for i in range(n) if lags[i] > 0)
        self._inv_lag = tuple(1.0 / lags[i] for i in self._lagged)
        lower, upper = thrust_limits(self.thrusters) if n else (np.zeros(0), np.zeros(0))
        self._stops = tuple((float(lower[i]), float(upper[i])) for i in self._lagged)
        # tau = B f as sparse rows: ((j, B_ij), ...) per row i, zeros left out.
        self._b = tuple(tuple((j, float(v)) for j, v in enumerate(row) if v != 0.0) for row in self.configuration)
        self.thrust_names = tuple(f"thrust_{i + 1}" for i in range(n))
        self.state_names = OUTPUT_NAMES + VELOCITY_NAMES + tuple(self.thrust_names[i] for i in self._lagged)
        self.input_names = tuple(f"{name}_cmd" for name in self.thrust_names) if n else FORCE_NAMES
        thrust = tuple(Signal(name, "N", "body", f"force of thruster {i + 1} along its direction", name)
                       for i, name in enumerate(self.thrust_names))
        self.signals: tuple[Signal, ...] = (signals_for(OUTPUT_NAMES + VELOCITY_NAMES + ("u_c", "v_c", "w_c"))
                                            + force_signals() + thrust)
        self._accel = model.relative_acceleration_list
        self._steady = getattr(current, "velocity", None)
        self._at = getattr(current, "at", None)  # a current that varies in space: at O
        self.signals += ocean_signals(current)

    # ------------------------------------------------------------ protocol
    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """``(pose, initial_velocity, zero thrust of lagged thrusters)``."""
        return [float(v) for v in pose] + list(self.initial_velocity) + [0.0] * len(self._lagged)

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``(eta, nu_r)``: the first twelve states."""
        return x[:6], x[6:12]

    def thrust(self, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """Force of each thruster (N): its state when lagged, held within its limits (a physical stop: the
        integrator's overshoot of a lag toward a command at the limit is never applied), else its command."""
        f = list(u)
        for k, i in enumerate(self._lagged):
            lo, hi = self._stops[k]
            f[i] = min(hi, max(lo, x[12 + k]))
        return f

    def tau(self, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """Generalised force applied, body axes, N and N m: ``B f`` (or ``u`` without thrusters)."""
        if not self.thrusters:
            return list(u)
        f = self.thrust(x, u) if self._lagged else u
        out = []
        for row in self._b:
            acc = 0.0
            for j, b in row:
                acc += b * f[j]
            out.append(acc)
        return out

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """dx/dt for the input ``u``: thrust commands (n,) or tau (6,)."""
        eta, nu_r = x[:6], x[6:12]
        tau = self.tau(x, u)
        acc = self._accel(eta, nu_r, tau)
        phi, th, psi = eta[3], eta[4], eta[5]
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
        R = j1_entries(cf, sf, ct, st, math.cos(psi), math.sin(psi))
        if self._at is not None:
            cx, cy, cz = self._at(t, eta)
        else:
            cx, cy, cz = self._steady or self.current(t)
        uu, v, w, p, q, r = nu_r
        vx, vy, vz = rotate(R, uu, v, w)  # velocity over ground in inertial axes: J1 nu_r1 + v_c (eq. 10)
        out = [vx + cx, vy + cy, vz + cz, *euler_rates(cf, sf, ct, st, p, q, r)]
        out += acc
        for k, (i, inv) in enumerate(zip(self._lagged, self._inv_lag)):
            out.append(stopped(x[12 + k], (u[i] - x[12 + k]) * inv, *self._stops[k]))
        return out

    @property
    def stops(self) -> tuple[tuple[int, float, float], ...]:
        """``(index, lower, upper)`` of each state a physical stop bounds (the lagged thrusts, N): the
        integrators project the state onto them after each step (:func:`auvtrack.simulation.integrate.integrate`)."""
        return tuple((12 + k, lo, hi) for k, (lo, hi) in enumerate(self._stops))

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """Pose, nu_r (states), current in body axes, tau applied and thrusts, shape (n,) each."""
        data = {name: states[:, i] for i, name in enumerate(OUTPUT_NAMES + VELOCITY_NAMES)}
        from auvtrack.kinematics.rotations import j1

        data.update(self.force_columns(t, states, inputs, j1(states[:, 3:6])))
        return data

    def force_columns(self, t: NDArray, states: NDArray, inputs: NDArray, rotations: NDArray) -> dict[str, NDArray]:
        """``u_c v_c w_c`` (the current in body axes), ``tau_*``, the thrusts and the ocean's columns, (n,) each.

        ``rotations`` (n, 3, 3): J1 of each sample, body to NED.
        """
        data = {}
        if self._at is not None:
            vc = np.array([self.current.sample(tk, xk) for tk, xk in zip(t.tolist(), states[:, :3].tolist())],
                          dtype=float).reshape(-1, 3)
        else:
            vc = np.array([self._steady or self.current(tk) for tk in t.tolist()], dtype=float).reshape(-1, 3)
        vcb = np.einsum("nji,nj->ni", np.asarray(rotations).reshape(-1, 3, 3), vc)
        data.update({name: vcb[:, i] for i, name in enumerate(("u_c", "v_c", "w_c"))})
        taus = np.array([self.tau(xk, uk) for xk, uk in zip(states.tolist(), inputs.tolist())]).reshape(-1, 6)
        data.update({name: taus[:, i] for i, name in enumerate(FORCE_NAMES)})
        if self.thrusters:
            f = np.array([self.thrust(xk, uk) for xk, uk in zip(states.tolist(), inputs.tolist())])
            data.update({name: f[:, i] for i, name in enumerate(self.thrust_names)})
        if is_ocean(self.current):
            data.update(ocean_columns(self.current, t, states))
        return data
