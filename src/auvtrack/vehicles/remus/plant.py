"""The REMUS 100 as a :class:`~auvtrack.simulation.blocks.Plant`: Fossen's published model with its actuator lags.

State ``x`` (15 floats)::

    eta   = x[0:6]    pose of O = CO (the hull centre), inertial NED, zyx Euler; m, rad
    nu    = x[6:12]   velocity of O over ground, body axes (the published model's state); m/s, rad/s
    delta_r, delta_s, n = x[12:15]   actual rudder angle (rad), stern-plane angle (rad), propeller speed (rpm)

Input ``u`` (3 floats): the commanded ``(delta_r, delta_s, n)``, clipped to the
limits (15 deg, 15 deg, 1525 rpm) inside. The right-hand side::

    eta_dot      = J(eta) nu                                        (eq. 10)
    nu_dot       = model.acceleration(eta, nu, actual, v_c(t), dv_c/dt)
    actual_dot   = (clip(command) - actual) / T,   T = (0.1, 0.1, 1) s
                   zeroed where actual is at or past a stop and its rate points out of the range

Velocities relative to the water ``nu_r = nu - (nu_c1, 0, 0, 0)`` take the
current into body axes in the model's ``current_axes`` convention (published
``"yaw"``: by the heading; ``"full"``: ``J1(eta)^T v_c``). :meth:`measure` and
:meth:`relative` give them; the cascade's velocity stage works on them.

Columns (:meth:`outputs`): ``u ... r`` are **relative to the water**, as those
of :class:`~auvtrack.dynamics.plant.DynamicPlant`, so plots and summaries read
both plants alike; ``u_g, v_g, w_g`` are the published model's velocities over
ground; ``u_c, v_c, w_c`` the current in body axes, with
``nu = (u + u_c, v + v_c, w + w_c, p, q, r)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.dynamics.plant import FORCE_NAMES, stopped
from auvtrack.kinematics.actuation import OUTPUT_NAMES, VELOCITY_NAMES
from auvtrack.kinematics.products import euler_rates, rotate
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.ocean.at_vehicle import is_ocean, ocean_columns, ocean_signals
from auvtrack.signals import ACTUATOR_NAMES, Signal, signals_for

__all__ = ["Remus100Plant"]

_CURRENT_NAMES = ("u_c", "v_c", "w_c")
_GROUND_NAMES = ("u_g", "v_g", "w_g")


def _signals(current_axes: str) -> tuple[Signal, ...]:
    axes = "J1(eta)^T v_c" if current_axes == "full" else "turned by the heading only, as published"
    velocity = tuple(Signal(n, "m/s" if i < 3 else "rad/s", "body",
                            f"{n}: velocity of O (the hull centre) relative to the water", n)
                     for i, n in enumerate(VELOCITY_NAMES))
    ground = tuple(Signal(n, "m/s", "body", f"{n[0]}: velocity of O over ground (the published model's nu)", n)
                   for n in _GROUND_NAMES)
    current = tuple(Signal(n, "m/s", "body", f"sea current in body axes ({n[0]}), {axes}", n) for n in _CURRENT_NAMES)
    forces = tuple(Signal(n, "N" if i < 3 else "N m", "body",
                          f"generalised force of the fins and propeller about O, {n[4:]}", n)
                   for i, n in enumerate(FORCE_NAMES))
    return signals_for(OUTPUT_NAMES) + velocity + ground + current + forces + signals_for(ACTUATOR_NAMES)


class Remus100Plant:
    """The REMUS 100 (Fossen 2021, section 8.4.2) in a sea current, driven by actuator commands.

    Parameters
    ----------
    model : Remus100
        The published model (its ``current_axes`` sets how the current enters).
    current : Current
        Sea current over ground, inertial NED, m/s (with its ``rate``). One that varies in space
        (:class:`~auvtrack.ocean.at_vehicle.WaterAtVehicle`: a profile, waves) is evaluated at O with its
        rate along O's motion, ``dv_c/dt = dv/dt + (dv/dp) J1(eta) nu`` (the water acceleration the
        model's ``nu_c_dot`` takes).
    initial_velocity : sequence of 6 float
        nu at t = 0: velocity of O **over ground**, body axes, m/s and rad/s.
    initial_actuators : sequence of 3 float
        Actual (delta_r rad, delta_s rad, n rpm) at t = 0.
    """

    input_names = ("delta_r_cmd", "delta_s_cmd", "n_rpm_cmd")

    def __init__(self, model, current, initial_velocity: Sequence[float] = (0.0,) * 6,
                 initial_actuators: Sequence[float] = (0.0, 0.0, 0.0)):
        self.model = model
        self.current = current
        self.initial_velocity = tuple(float(v) for v in initial_velocity)
        self.initial_actuators = tuple(float(v) for v in initial_actuators)
        if len(self.initial_velocity) != 6 or len(self.initial_actuators) != 3:
            raise ValueError("initial_velocity needs 6 numbers and initial_actuators 3")
        self.state_names = OUTPUT_NAMES + VELOCITY_NAMES + ("delta_r", "delta_s", "n_rpm")
        self.signals = _signals(model.current_axes) + ocean_signals(current)
        self._steady = getattr(current, "velocity", None)
        self._along = getattr(current, "along", None)  # a current that varies in space
        self._accel = model.acceleration_list
        self._current = model._current
        self._limits = tuple(float(v) for v in model.limits)
        self._inv_lag = tuple(1.0 / float(v) for v in model.time_constants)

    # ------------------------------------------------------------ protocol
    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """``(pose, initial_velocity, initial_actuators)``, 15 floats."""
        return [float(v) for v in pose] + list(self.initial_velocity) + list(self.initial_actuators)

    def water(self, t: float, x: Sequence[float] | None = None) -> tuple[tuple[float, ...], tuple[float, ...] | None]:
        """The inertial current at ``t`` (at O of the state ``x``) and its rate along O's motion (None for a
        steady current), m/s and m/s^2. A current that varies in space needs ``x``."""
        if self._steady is not None:
            return self._steady, None
        if self._along is not None:
            if x is None:
                raise ValueError("a current that varies in space is evaluated at a state x")
            cf, sf, ct, st = math.cos(x[3]), math.sin(x[3]), math.cos(x[4]), math.sin(x[4])
            R = j1_entries(cf, sf, ct, st, math.cos(x[5]), math.sin(x[5]))
            return self._along(t, x, rotate(R, x[6], x[7], x[8]))
        return tuple(self.current(t)), tuple(self.current.rate(t))

    def relative(self, t: float, x: Sequence[float]) -> list[float]:
        """The state with nu replaced by ``nu_r = nu - nu_c`` (15 floats): what a velocity law reads."""
        vc, _ = self.water(t, x)
        (uc, vcb, wc), _ = self._current(x[:6], x[6:12], vc)
        out = list(x)
        out[6] -= uc
        out[7] -= vcb
        out[8] -= wc
        return out

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``(eta, nu_r)`` in a steady current (a current that changes in time: at t = 0; see :meth:`measure_at`)."""
        return self.measure_at(0.0, x)

    def measure_at(self, t: float, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``(eta, nu_r)`` at time ``t``: pose (6,) and velocity relative to the water (6,), body axes."""
        rel = self.relative(t, x)
        return rel[:6], rel[6:12]

    def actual(self, x: Sequence[float]) -> list[float]:
        """The actuators as they act: the lag states (rudder, stern planes rad, propeller rpm) held within their
        limits, a physical stop (the integrator's overshoot of a lag toward a command at the limit, 4.5e-7 rad
        at loose tolerances, is never applied)."""
        lim = self._limits
        return [min(lim[k], max(-lim[k], x[12 + k])) for k in range(3)]

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """dx/dt (15 floats) for the commands ``u = (delta_r, delta_s, n)`` (rad, rad, rpm)."""
        eta, nu = x[:6], x[6:12]
        vc, dvc = self.water(t, x)
        acc = self._accel(eta, nu, self.actual(x), vc, dvc)
        cf, sf, ct, st = math.cos(eta[3]), math.sin(eta[3]), math.cos(eta[4]), math.sin(eta[4])
        R = j1_entries(cf, sf, ct, st, math.cos(eta[5]), math.sin(eta[5]))
        uu, v, w, p, q, r = nu
        out = [*rotate(R, uu, v, w), *euler_rates(cf, sf, ct, st, p, q, r)]  # eq. (10)
        out += acc
        for k in range(3):
            lim = self._limits[k]
            out.append(stopped(x[12 + k], (min(lim, max(-lim, u[k])) - x[12 + k]) * self._inv_lag[k], -lim, lim))
        return out

    @property
    def stops(self) -> tuple[tuple[int, float, float], ...]:
        """``(index, lower, upper)`` of the actuator states (rudder, stern planes rad, propeller rpm): physical
        stops, onto which the integrators project the state after each step."""
        return tuple((12 + k, -lim, lim) for k, lim in enumerate(self._limits))

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """Pose, nu_r, nu over ground, current (body), actuator forces, actuators actual and commanded; (n,) each."""
        states = np.asarray(states, dtype=float).reshape(len(t), -1)
        inputs = np.asarray(inputs, dtype=float).reshape(len(t), -1)
        model = self.model
        data = {name: states[:, i] for i, name in enumerate(OUTPUT_NAMES)}
        rel, taus = [], []
        for tk, xk in zip(np.asarray(t, dtype=float).tolist(), states.tolist()):
            r = self.relative(tk, xk)
            rel.append(r)
            taus.append(model._actuator_tau(xk[6:9], r[6:9], self.actual(xk)))
        nu_r = np.array(rel, dtype=float).reshape(len(t), -1)[:, 6:12]
        data.update({name: nu_r[:, i] for i, name in enumerate(VELOCITY_NAMES)})
        data.update({name: states[:, 6 + i] for i, name in enumerate(_GROUND_NAMES)})
        data.update({name: states[:, 6 + i] - nu_r[:, i] for i, name in enumerate(_CURRENT_NAMES)})
        tau = np.array(taus, dtype=float).reshape(len(t), 6)
        data.update({name: tau[:, i] for i, name in enumerate(FORCE_NAMES)})
        limits = np.asarray(self._limits)
        actual = np.clip(states[:, 12:15], -limits, limits)  # as applied: within the stops (see actual)
        data.update({name: actual[:, i] for i, name in enumerate(ACTUATOR_NAMES[:3])})
        commanded = np.clip(inputs[:, :3], -limits, limits)
        data.update({name: commanded[:, i] for i, name in enumerate(ACTUATOR_NAMES[3:])})
        if is_ocean(self.current):
            data.update(ocean_columns(self.current, t, states))
        return data
