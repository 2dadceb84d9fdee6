"""PythonVehicleSimulator's default REMUS 100 run, two ways: Fossen's forward Euler and an adaptive integrator.

The run: from rest at the surface, the depth and heading autopilots take the
vehicle to 30 m and 50 deg at 1525 rpm, in a 0.5 m/s current flowing towards
170 deg, for 200 s.

- :func:`euler_run` is Fossen's discretisation, step for step: at 50 Hz the
  autopilot samples the state, the velocities and actuators take a forward-Euler
  step (the actuators from their clipped positions, as published), then the
  pose takes a step with the *new* velocities.
- :func:`adaptive_run` integrates the same vehicle with the autopilot in
  continuous time (:meth:`~auvtrack.autopilots.depth_heading.DepthHeadingAutopilot.continuous`)
  by ``scipy.integrate.solve_ivp``: 22 states (pose, velocity, the three
  actuator positions, the seven controller states).

Both return a :class:`Run`. Pose NED (m, rad), velocities in body axes of O (the
hull centre), actuators (rad, rad, rpm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from auvtrack.autopilots.depth_heading import DepthHeadingAutopilot
from auvtrack.kinematics.products import euler_rates, rotate
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.vehicles.remus.model import Remus100

__all__ = ["Run", "AutopilotLoop", "pose_rate", "published_setup", "euler_run", "adaptive_run"]


@dataclass(frozen=True)
class Run:
    """Samples of one run.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Times, s.
    eta, nu : ndarray, shape (N, 6)
        Pose and velocity of O.
    actuators : ndarray, shape (N, 3)
        Actual rudder (rad), stern planes (rad), propeller (rpm), as clipped for use.
    rhs_calls : int
        Evaluations of the vehicle's accelerations.
    """

    t: NDArray
    eta: NDArray
    nu: NDArray
    actuators: NDArray
    rhs_calls: int


def pose_rate(eta: NDArray, nu: NDArray) -> NDArray:
    """``eta_dot = J(eta) nu`` for one state, in scalar arithmetic (the integrator's hot path), shape (6,)."""
    cf, sf, ct, st = math.cos(eta[3]), math.sin(eta[3]), math.cos(eta[4]), math.sin(eta[4])
    R = j1_entries(cf, sf, ct, st, math.cos(eta[5]), math.sin(eta[5]))
    u, v, w, p, q, r = nu.tolist()
    return np.array([*rotate(R, u, v, w), *euler_rates(cf, sf, ct, st, p, q, r)])  # eq. (10)


class AutopilotLoop:
    """Right-hand side ``f(t, x)`` of the vehicle under the continuous-time autopilot, 22 states.

    ``x = (eta (6), nu (6), actual rudder, stern planes, propeller (3), autopilot states (7))``.

    Parameters
    ----------
    model : Remus100
    autopilot : DepthHeadingAutopilot
    current : ndarray, shape (3,)
        Inertial current, m/s.

    Attributes
    ----------
    calls : int
        Number of evaluations so far.
    """

    def __init__(self, model: Remus100, autopilot: DepthHeadingAutopilot, current: NDArray):
        self.model, self.autopilot, self.current = model, autopilot, np.asarray(current, dtype=float)
        self.calls = 0

    def __call__(self, t: float, x: NDArray) -> NDArray:
        """State derivative, shape (22,)."""
        self.calls += 1
        eta, nu, actual = x[:6], x[6:12], x[12:15]
        command, controller_rates = self.autopilot.continuous(eta, nu, x[15:])
        return np.concatenate([pose_rate(eta, nu), self.model.acceleration(eta, nu, actual, self.current),
                               self.model.actuator_rates(actual, command), controller_rates])


def published_setup() -> tuple[Remus100, DepthHeadingAutopilot, NDArray, float]:
    """The default REMUS 100 run: model, autopilot (30 m, 50 deg, 1525 rpm), current (3,) NED m/s, 200 s."""
    beta = math.radians(170.0)
    current = 0.5 * np.array([math.cos(beta), math.sin(beta), 0.0])
    return Remus100(), DepthHeadingAutopilot(30.0, math.radians(50.0), 1525.0), current, 200.0


def euler_run(model: Remus100, autopilot: DepthHeadingAutopilot, current: NDArray, t_final: float) -> Run:
    """Fossen's forward-Euler run at the autopilot's sampling period, from rest at the origin.

    Parameters
    ----------
    model : Remus100
    autopilot : DepthHeadingAutopilot
        Reset here; its sample time is the step h.
    current : ndarray, shape (3,)
        Inertial current, m/s.
    t_final : float
        Duration, s (rounded to whole steps).

    Returns
    -------
    Run
        Samples at every step, t = 0, h, ..., t_final.
    """
    h = autopilot.sample_time
    steps = round(t_final / h)
    autopilot.reset()
    eta, nu, actual = np.zeros(6), np.zeros(6), np.zeros(3)
    out_eta, out_nu, out_act = np.empty((steps + 1, 6)), np.empty((steps + 1, 6)), np.empty((steps + 1, 3))
    for k in range(steps + 1):
        out_eta[k], out_nu[k], out_act[k] = eta, nu, model.clip_controls(actual)
        if k == steps:
            break
        command = autopilot.step(eta, nu)
        used = model.clip_controls(actual)
        nu = nu + h * model.acceleration(eta, nu, used, current)
        actual = used + h * (command - used) / model.time_constants
        eta = eta + h * pose_rate(eta, nu)
    return Run(h * np.arange(steps + 1), out_eta, out_nu, out_act, steps)


def adaptive_run(model: Remus100, autopilot: DepthHeadingAutopilot, current: NDArray, t_final: float, *,
                 rtol: float = 1e-6, atol: float = 1e-8, method: str = "RK45", samples: int = 1001) -> Run:
    """The same run by ``solve_ivp`` with the autopilot in continuous time, from rest at the origin.

    Parameters
    ----------
    model, autopilot, current, t_final
        As for :func:`euler_run`.
    rtol, atol : float, optional
        Integrator tolerances.
    method : str, optional
        A ``solve_ivp`` method.
    samples : int, optional
        Number of evenly spaced output times.

    Returns
    -------
    Run
    """
    rhs = AutopilotLoop(model, autopilot, current)
    x0 = np.concatenate([np.zeros(15), autopilot.initial_state()])
    t_eval = np.linspace(0.0, t_final, samples)
    sol = solve_ivp(rhs, (0.0, t_final), x0, method=method, rtol=rtol, atol=atol, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(f"integration failed: {sol.message}")
    y = sol.y.T
    return Run(sol.t, y[:, :6], y[:, 6:12], np.clip(y[:, 12:15], -model.limits, model.limits), rhs.calls)
