"""Navigation in the closed loop: the plant integrates the truth, the sensors measure it, the controller reads
the estimate.

With ``[navigation] estimator = "eskf"`` a dynamic scenario's :class:`~auvtrack.simulation.loop.ClosedLoop`
gets a :class:`Navigator` (:func:`navigated`; driver ``"navigated"``) and is integrated by
:func:`solve_navigated`. Over each IMU interval ``[t_k, t_k + dt]`` (``dt = 1 / sensors.imu.rate``):

1. the plant integrates the truth with the held command: one classical RK4 step
   (:func:`auvtrack.simulation.held.rk4_steps`, as a held loop), the state inside it (the midpoint, the
   aids' measurement times) its cubic Hermite interpolant (:func:`hermite`);
2. the IMU sample of the interval is the truth at its midpoint (:mod:`auvtrack.navigation.measure`'s
   timing): the true acceleration of the body origin from the plant's right-hand side,
   ``a_n = J1 (nu_r1' + omega x nu_r1) + dv_c/dt`` (the water's rate along the motion,
   :func:`auvtrack.kinematics.law.water_along`), the body rates and their rate ``omega' = nu_r2'``
   (the lever arm's terms), plus the seeded noise and bias (:func:`~auvtrack.navigation.measure.imu_noise`);
   each aiding sensor measures the true state at its own times (:func:`~auvtrack.navigation.measure.aiding_values`,
   the same noise streams as the open-loop :func:`~auvtrack.navigation.measure.measure`);
3. the filter takes the measurements that have arrived, then the IMU sample
   (:func:`auvtrack.navigation.replay.advance`, the same order as the open-loop replay); the USBL's fix,
   delivered ``delay`` s after it is measured, is applied *at its measurement time* by the filter's
   history (:class:`auvtrack.navigation.eskf.Eskf`: back to the state then, the fix, the IMU samples replayed);
4. at each controller instant (every IMU sample, or ``controller.rate`` when it divides the IMU's rate)
   the chain (kinematic law, computed torque, allocation; or a sampled autopilot's stage: depth and
   heading, LOS guidance, a manoeuvre) is evaluated on the **estimate** (:func:`controller_view`) and
   its command held until the next.

Sensors never change the truth; the plant's states, the tracking errors and the metrics are the truth's,
so the tracking error is the control error (estimate to reference) plus the navigation error (truth to
estimate). The navigation columns are those of :mod:`auvtrack.navigation.columns`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.euler import from_euler, to_euler_near
from auvtrack.attitude.quaternion import rotation_entries
from auvtrack.errors import SimulationFailed
from auvtrack.kinematics.law import water_along
from auvtrack.kinematics.products import rotate, rotate_back
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.navigation.config import Navigation
from auvtrack.navigation.consistency import nees
from auvtrack.navigation.error_state import NavState, difference, inject
from auvtrack.navigation.eskf import TIME_TOLERANCE, Eskf, Innovation
from auvtrack.navigation.measure import (
    DIMENSION,
    Measurement,
    aiding_values,
    count,
    imu_noise,
    imu_truth,
    noisy,
    stream,
)
from auvtrack.navigation.replay import advance
from auvtrack.signals import Signal
from auvtrack.simulation.core import Trajectory, sample_times
from auvtrack.simulation.guard import Guard
from auvtrack.simulation.held import Nodes, fastest_rate, rk4_steps, substeps
from auvtrack.simulation.loop import ClosedLoop

__all__ = ["Navigator", "navigated", "NavRecord", "solve_navigated", "controller_view", "true_acceleration",
           "hermite", "over_ground"]


@dataclass
class NavRecord:
    """The filter along a run, at t = 0 and the end of each IMU interval (m + 1 rows).

    Attributes
    ----------
    times : ndarray, shape (m + 1,)
        s.
    estimate : ndarray, shape (m + 1, 16)
        ``(p, v, q, b_a, b_g)`` of the estimate (NED m, m/s; q scalar first; body m/s^2, rad/s).
    view : ndarray, shape (m + 1, 12)
        ``(eta_hat, nu_r_hat)``: the pose and velocity relative to the water the controller reads (the plant's
        ``measure`` of the state it was given).
    sd : ndarray, shape (m + 1, 15)
        The filter's standard deviations of the error state.
    error : ndarray, shape (m + 1, 15)
        The true error, truth (-) estimate (:func:`auvtrack.navigation.error_state.difference`).
    nees : ndarray, shape (m + 1,)
    bias : ndarray, shape (m + 1, 6)
        The true biases ``(b_a, b_g)``.
    innovations : dict of str to list of Innovation
        Per aiding sensor, every update (its ``time`` the measurement's).
    """

    times: NDArray
    estimate: NDArray
    view: NDArray
    sd: NDArray
    error: NDArray
    nees: NDArray
    bias: NDArray
    innovations: dict[str, list[Innovation]] = field(default_factory=dict)
    dropped: int = 0


class Navigator:
    """The navigation part of a closed loop whose controller reads the filter's estimate: what
    :func:`solve_navigated` needs and leaves (the loop's ``navigator``: :class:`~auvtrack.simulation.loop.ClosedLoop`).

    Parameters
    ----------
    navigation : Navigation
        Sensors, initial estimate and tuning.
    sample : float
        The output interval, s (a ``nis_<sensor>`` row holds the update measured in the interval before it).
    every : int
        IMU samples per controller sample.

    Attributes
    ----------
    record : NavRecord or None
        The filter's run, once :func:`solve_navigated` has made it.
    """

    def __init__(self, navigation: Navigation, sample: float, every: int = 1):
        from auvtrack.navigation.columns import signals

        self.navigation = navigation
        self.sample = float(sample)
        self.every = int(every)
        self.record: NavRecord | None = None
        self.signals: tuple[Signal, ...] = signals(navigation.sensors)

    def columns(self, t: NDArray) -> dict[str, NDArray]:
        """The navigation columns at times t (n,), s (:func:`auvtrack.navigation.columns.columns`); none before the
        run."""
        from auvtrack.navigation.columns import columns

        return {} if self.record is None else columns(self.record, np.asarray(t, dtype=float), self.sample)


def navigated(loop: ClosedLoop, navigation: Navigation, sample: float) -> ClosedLoop:
    """The closed loop ``loop`` (law, plant, stages on the truth) with its controller on the filter's estimate.

    The chain is evaluated every IMU sample, or at ``controller.rate`` (a divisor of the IMU's rate); a stage
    holding its own output (the sampled autopilots) keeps its own record of what it applied. The loop's
    driver is then ``"navigated"`` (:func:`solve_navigated`).
    """
    imu_rate = navigation.sensors.imu.rate
    held = loop.driver == "held"
    every = max(1, round(imu_rate / (loop.hold_rate or imu_rate)))
    return ClosedLoop(loop.controller, loop.plant, loop.stages, None if held else (loop.rate or imu_rate),
                      navigator=Navigator(navigation, sample, every))


def over_ground(plant: Any) -> bool:
    """True when the plant's velocity states ``x[6:12]`` are over ground (the REMUS 100's published state, which
    offers ``measure_at``: :mod:`auvtrack.simulation.blocks`), False when relative to the water (the
    :class:`~auvtrack.dynamics.plant.DynamicPlant`)."""
    return hasattr(plant, "measure_at")


def true_acceleration(plant: Any, t: float, x: Sequence[float], rate: Sequence[float]) -> tuple[NDArray, NDArray]:
    """``(a_n, omega')`` of the body origin for a plant integrating ``(eta, nu)``: NED m/s^2, body rad/s^2.

    ``rate`` is the plant's dx/dt at ``(t, x)``. With ``nu_1 = x[6:9]`` over ground, ``p' = J1 nu_1`` gives
    ``a_n = J1 (nu_1' + omega x nu_1)``; relative to the water (``p' = J1 nu_r1 + v_c``) the water's rate along
    the motion is added, ``dv_c/dt`` of :func:`auvtrack.kinematics.law.water_along` (zero for a steady current).
    """
    eta, nu = x[:6], x[6:12]
    R = _rotation(eta)
    u, v, w, p, q, r = nu
    a = rotate(R, rate[6] + q * w - r * v, rate[7] + r * u - p * w, rate[8] + p * v - q * u)  # nu_1' + omega x nu_1
    if not over_ground(plant) and getattr(plant.current, "velocity", None) is None:
        dvc = water_along(plant.current, t, eta, nu)[1]
        a = (a[0] + dvc[0], a[1] + dvc[1], a[2] + dvc[2])
    return np.array(a), np.array(rate[9:12], dtype=float)


def controller_view(filter_: Eskf, current: Any, t: float, previous: Sequence[float],
                    x: Sequence[float]) -> list[float]:
    """The plant state as the controller believes it: ``(eta_hat, nu_hat, the actuators' states x[12:])``.

    ``eta_hat``: the estimated position and the zyx Euler angles of q_hat nearest ``previous`` (6,)
    (:func:`auvtrack.attitude.euler.to_euler_near`: continuous along the run); ``nu_hat``: the body rates
    ``w_m - b_g_hat`` of the last IMU sample and the linear velocity ``R_hat^T (v_hat - v_c)`` relative to the
    water ``current`` as the controller knows it (at p_hat), or ``R_hat^T v_hat`` over ground when ``current``
    is None (a plant whose state is over ground: :func:`over_ground`; its stages take the water off
    themselves). The actuators' states are not estimated (x[12:] as is).
    """
    s = filter_.state
    q = s.q.tolist()
    angles = to_euler_near(*q, *previous[3:6])
    vc: Any = (0.0, 0.0, 0.0)
    if current is not None:
        at = getattr(current, "at", None)
        vc = at(t, s.p.tolist() + list(angles)) if at is not None else current(t)
    R = rotation_entries(*q)
    rel = rotate_back(R, *(float(a - b) for a, b in zip(s.v.tolist(), vc)))
    return s.p.tolist() + list(angles) + list(rel) + filter_.angular_rate.tolist() + list(x[12:])


def hermite(step: tuple, t: float) -> list[float]:
    """The state at t inside an RK4 step ``(a, b, x_a, f_a, x_b, f_b)`` (times s, states and their rates at both
    ends): the cubic Hermite interpolant, of fourth order as the step (Hairer, Norsett & Wanner, *Solving
    Ordinary Differential Equations I*, 2nd ed., sec. II.6, dense output)."""
    a, b, xa, fa, xb, fb = step
    h = b - a
    s = (t - a) / h
    h00, h10, h01, h11 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2, s * s * (3 - 2 * s), s * s * (s - 1)
    return [h00 * p + h10 * h * dp + h01 * q + h11 * h * dq for p, dp, q, dq in zip(xa, fa, xb, fb)]


def _rotation(eta: Sequence[float]) -> tuple:
    """J1 of the pose (6,), the entries :mod:`auvtrack.kinematics.products` takes."""
    return j1_entries(math.cos(eta[3]), math.sin(eta[3]), math.cos(eta[4]), math.sin(eta[4]), math.cos(eta[5]),
                      math.sin(eta[5]))




def _start(navigation: Navigation, x0: Sequence[float], v0: Sequence[float], bias: NDArray) -> NavState:
    """The filter's initial estimate (``navigation.initial``) for the true state x0 and ground velocity v0."""
    truth = NavState.of(x0[:3], v0, from_euler(*x0[3:6]), bias[:3], bias[3:])
    if navigation.initial == "exact":
        return truth
    if navigation.initial == "truth":
        return NavState(truth.p, truth.v, truth.q, np.zeros(3), np.zeros(3))
    dx = navigation.initial_rng().multivariate_normal(np.zeros(15), navigation.covariance())
    return inject(truth, -dx)  # truth = estimate (+) dx to first order: dx ~ N(0, P0)


def _record(rows: list[tuple], innovations: dict[str, list[Innovation]], dropped: int) -> NavRecord:
    """The :class:`NavRecord` of the rows kept along a run: errors and NEES computed on all rows at once."""
    times, est, view, P, true, bias = (np.array([r[i] for r in rows]) for i in range(6))
    err = difference(true[:, :3], true[:, 3:6], true[:, 6:10], bias[:, :3], bias[:, 3:], est[:, :3], est[:, 3:6],
                     est[:, 6:10], est[:, 10:13], est[:, 13:16])
    sd = np.sqrt(np.einsum("kii->ki", P))
    return NavRecord(times, est, view, sd, err, nees(err, P), bias, innovations, dropped)


def solve_navigated(loop: ClosedLoop, x0: Any, t_final: float, sample: float, *, max_wall_time: float = math.inf,
                    pitch_limit: float = math.radians(89.9), progress: Callable[[float], None] | None = None,
                    stops: Sequence[tuple[int, float, float]] = (), **_ignored: Any) -> Trajectory:
    """Integrate a closed loop with a :class:`Navigator` IMU interval by IMU interval (see the module).

    Parameters
    ----------
    loop : ClosedLoop
        With a :class:`Navigator` (:func:`navigated`).
    x0 : array_like, shape (nx,)
        The true initial state.
    t_final, sample : float
        End time and output interval, s.
    max_wall_time, pitch_limit, progress, stops
        As :func:`auvtrack.simulation.held.solve_held`.

    Returns
    -------
    Trajectory
        The truth (linear between IMU samples); ``loop.navigator.record`` holds the filter's run and
        ``loop.dense`` the states the controller read at its instants.
    """
    navigator = loop.navigator
    if not isinstance(navigator, Navigator):
        raise TypeError("solve_navigated integrates a loop with a Navigator (auvtrack.navigation.in_loop.navigated)")
    nav = navigator.navigation
    suite, imu = nav.sensors, nav.sensors.imu
    dt = 1.0 / imu.rate
    n = max(1, math.ceil(t_final / dt - 1e-9))
    noise, bias = imu_noise(imu, n, suite.seed)
    aids = suite.aiding
    draws = {name: stream(suite.seed, name).standard_normal((count(0.0, t_final, spec.rate), DIMENSION[name]))
             for name, spec in aids.items()}
    nexts = dict.fromkeys(aids, 1)
    order = {name: i for i, name in enumerate(aids)}
    rhs = loop.plant.rhs
    measure_at = getattr(loop.plant, "measure_at", None)
    current = None if over_ground(loop.plant) or loop.controller is None else loop.controller.current
    x = [float(v) for v in np.asarray(x0, dtype=float)]
    f = Eskf(suite, _start(nav, x, rhs(0.0, x, [0.0] * len(loop.plant.input_names))[:3], bias[0]), 0.0,
             nav.covariance(), nav.process_scale)
    f.read_rate(np.array(x[9:12]) + bias[0, 3:])  # the gyro at t = 0 (its bias, no white noise): the first rates
    view = controller_view(f, current, 0.0, x, x)
    u = loop.control(0.0, view)
    ts, xs, views, view_times = [0.0], [x], [view], [0.0]
    rows: list[tuple] = []
    innovations: dict[str, list[Innovation]] = {name: [] for name in aids}
    pending: list[Measurement] = []

    def keep(t: float, xk: list[float], k: int) -> None:
        s = f.state
        eta, nu_r = measure_at(t, view) if measure_at is not None else loop.plant.measure(view)  # as the law reads it
        rows.append((t, np.concatenate([s.p, s.v, s.q, s.b_a, s.b_g]), list(eta) + list(nu_r), f.covariance,
                     np.concatenate([xk[:3], rhs(t, xk, u)[:3], from_euler(*xk[3:6])]), bias[k]))

    ratio = sample / dt
    every = max(1, round(ratio)) if abs(ratio - round(ratio)) < 1e-9 * max(1.0, ratio) else 1  # rows on output rows
    keep(0.0, x, 0)
    guard = Guard(max_wall_time, pitch_limit=pitch_limit, progress=progress)
    m, nfev, fa = 1, 0, None
    with guard.watching():
        for k in range(n):
            a, b = k * dt, min((k + 1) * dt, t_final)
            if k == 0:
                m = substeps(dt, fastest_rate(rhs, a, x, u))
                nfev += len(x) + 1
            if fa is None:
                fa = rhs(a, x, u)
                nfev += 1
            xb = rk4_steps(rhs, a, b, x, u, m)
            for i, lo, hi in stops:
                xb[i] = min(hi, max(lo, xb[i]))
            fb = rhs(b, xb, u)
            nfev += 4 * m + 2
            if not math.isfinite(sum(xb)):
                raise SimulationFailed(f"the state is not finite at t = {b:.6g} s")
            step = (a, b, x, fa, xb, fb)
            xm = hermite(step, 0.5 * (a + b))
            acc, wdot = true_acceleration(loop.plant, 0.5 * (a + b), xm, rhs(0.5 * (a + b), xm, u))
            exact = imu_truth(imu, np.array([_rotation(xm)]), acc[None], np.array([xm[9:12]]), wdot[None])[0]
            for name, spec in aids.items():  # each aid at its own times in (a, b]: the truth there
                while nexts[name] <= draws[name].shape[0] and nexts[name] / spec.rate <= b + TIME_TOLERANCE:
                    te, row = nexts[name] / spec.rate, nexts[name] - 1
                    nexts[name] += 1
                    xe, fe = (xb, fb) if b - te <= TIME_TOLERANCE else (hermite(step, te), None)
                    if fe is None:
                        fe = rhs(te, xe, u)
                        nfev += 1
                    value, sd, valid = aiding_values(name, spec, np.array([xe[:3]]), np.array([fe[:3]]),
                                                     np.array([_rotation(xe)]), np.array([xe[9:12]]))
                    if valid[0]:
                        y = noisy(name, value, sd, draws[name][row])
                        pending.append(Measurement(name, te, y[0], te + (spec.delay if name == "usbl" else 0.0)))
            x, fa = xb, fb
            pending.sort(key=lambda e: (e.arrival, order[e.sensor]))
            used = advance(f, exact + bias[k] + noise[k], b, pending, 0, innovations)
            del pending[:used]
            if (k + 1) % navigator.every == 0:
                view = controller_view(f, current, b, view, x)
                views.append(view)
                view_times.append(b)
                u, fa = loop.control(b, view), None  # a new command: the state's rate at b changes
            if (k + 1) % every == 0 or k + 1 == n:
                keep(b, x, k + 1)
            ts.append(b)
            xs.append(x)
            if guard.gimbal_lock(x[4], b) or not guard.go_on(b, k + 1, more=k + 1 < n, what="IMU samples"):
                break
    navigator.record = _record(rows, innovations, f.dropped)
    loop.dense = Nodes(np.array(view_times), np.array(views))
    dense = Nodes(np.array(ts), np.array(xs))
    t_end = ts[-1]
    out = sample_times(t_end, sample)
    return Trajectory(out, dense(out).T, dense, t_end, guard.status, guard.message, nfev, len(ts) - 1,
                      guard.wall_time)
