"""The error-state Kalman filter: strapdown INS mechanisation driven by the IMU, corrected by the aiding sensors.

Solà 2017 (arXiv 1711.02508) sec. 5 (kinematics, local angular error: sec. 5.3.3 continuous,
5.4.3 discrete), sec. 6 (update, injection, reset); Fossen, *Handbook of Marine Craft
Hydrodynamics and Motion Control*, 2nd ed. (2021), ch. 14 (aided INS); MSS ``INS/ins_mekf.m``.
The error state and its convention are those of :mod:`auvtrack.navigation.error_state`
(``q = q_hat (x) Exp(dtheta)``, dtheta local).

Mechanisation over one IMU interval dt with the sample ``(f_m, w_m)`` (the interval's mean, see
:mod:`auvtrack.navigation.measure`), ``f = f_m - b_a - lever terms``, ``w = w_m - b_g``:

    q_mid = q (x) Exp(w dt / 2),  a = R(q_mid) f + g_n
    p <- p + v dt + a dt^2 / 2,   v <- v + a dt,   q <- q (x) Exp(w dt)   (exact rotation over the step)

(the rotation at the midpoint makes the scheme second order: the error of a noise-free run
falls as dt^2). With an IMU lever arm r the lever terms ``omega' x r + omega x (omega x r)`` use
w and omega' from the last three samples' w (the three-point backward difference, second order; an
approximation, not in the covariance).

Error dynamics (Solà sec. 5.3.3, local error, gravity known, R = R(q_mid)):

    dp' = dv,  dv' = -R [f]x dtheta - R db_a - R w_a,  dtheta' = -[w]x dtheta - db_g - w_g,
    db_a' = w_ba,  db_g' = w_bg

Second order in the attitude error: the quadratic part of the tilt error's effect on the vertical
acceleration is carried as a consider parameter c (Schmidt), ``dv_z' += c``, in a 16th row and
column of P that no update estimates and that is never injected (:mod:`auvtrack.navigation.second_order`:
without it a filter aided by depth and compass only is overconfident). :attr:`Eskf.covariance` is
the 15 states' block.

The linear part is discretised as ``Phi = I + A dt + (A dt)^2 / 2`` and ``P <- Phi P Phi^T + Q`` with Q the exact
effect of one interval's discrete noise (sample sd = density sqrt(rate)): velocity
``R N_a R^T dt`` (position ``dt^2 / 4`` and cross ``dt / 2`` of it), attitude ``N_g dt``,
biases ``N_walk dt`` (N: the diagonal of the squared densities), times ``process_scale``.

Update (Solà sec. 6.1-6.3): residual nu = y - h(x_hat), ``S = H P H^T + R``, ``K = P H^T S^-1``,
Joseph form ``P = (I - K H) P (I - K H)^T + K R K^T`` (exact with the consider row of K zeroed),
injection ``x_hat (+) K nu``, reset
``P <- G P G^T`` (:func:`auvtrack.navigation.error_state.reset_jacobian`), NIS ``nu^T S^-1 nu``.

Delayed fixes (the USBL's): the filter keeps a short history (each event and the state before
it, ``history`` s); a measurement whose time is earlier than the filter's is applied *at its
measurement time*: the filter goes back to the state then (splitting the IMU interval it falls
in), applies it, and replays the IMU samples and updates since (exact re-filtering, not an
approximation). A measurement older than the history is dropped (counted in ``dropped``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.attitude.quaternion import from_rotation_vector, normalise, product, rotation_entries
from auvtrack.navigation import models
from auvtrack.navigation.error_state import BA, BG, TH, N, NavState, P, V, inject, reset_jacobian, skew
from auvtrack.navigation.measure import Measurement
from auvtrack.navigation.second_order import hold_variance, second_order
from auvtrack.navigation.sensors import DEG, SensorSuite

__all__ = ["Eskf", "Innovation", "initial_covariance", "process_noise", "TIME_TOLERANCE", "R_FLOOR"]

TIME_TOLERANCE = 1e-9  #: s: measurement and filter times closer than this are the same time
R_FLOOR = 1e-12  #: added to every measurement variance (noise-free sensors in tests)
_C = N  #: the consider parameter's index in the filter's internal P (the vertical acceleration error, m/s^2)
_NC = N + 1  #: the internal P's dimension
_I = np.eye(_NC)
_I3 = np.eye(3)


@dataclass(frozen=True)
class Innovation:
    """One update's innovation: ``residual`` (m,), its covariance ``S`` (m, m) and ``nis = nu^T S^-1 nu``."""

    sensor: str
    time: float
    residual: NDArray
    S: NDArray
    nis: float


def initial_covariance(sensors: SensorSuite, position_sd: float | None = None, velocity_sd: float | None = None,
                       attitude_sd: ArrayLike | None = None) -> NDArray:
    """A diagonal initial covariance, shape (15, 15), from the sensor specifications.

    Position: the most accurate position aid present (the GNSS's largest noise, the USBL's sigma_0; an aid
    that never fixes, a GNSS on a deep survey, does not widen it), else 1 m; velocity: the
    DVL noise, else 0.1 m/s; attitude (local axes): 1 deg roll and pitch, the compass noise (else
    2 deg) in heading; biases: the IMU's ``accel_bias_sd`` and ``gyro_bias_sd``. Each overridable.
    """
    if position_sd is None:
        fixes = ([float(max(sensors.gnss.noise))] if sensors.gnss else []) + \
            ([sensors.usbl.sigma_0] if sensors.usbl and sensors.usbl.sigma_0 > 0 else [])
        position_sd = min(fixes) if fixes else 1.0
    vel = (np.asarray(sensors.dvl.noise) if sensors.dvl and min(sensors.dvl.noise) > 0 else np.full(3, 0.1)) \
        if velocity_sd is None else np.full(3, velocity_sd)
    att = (np.array([DEG, DEG, sensors.compass.noise if sensors.compass and sensors.compass.noise > 0 else 2 * DEG])
           if attitude_sd is None else np.broadcast_to(np.asarray(attitude_sd, dtype=float), (3,)))
    sd = np.concatenate([np.full(3, position_sd), vel, att, sensors.imu.accel_bias_sd, sensors.imu.gyro_bias_sd])
    return np.diag(sd**2)


def process_noise(sensors: SensorSuite, R: NDArray, dt: float) -> NDArray:
    """Q of one IMU interval dt (s), shape (15, 15), from the IMU's densities (see the module).

    R is the rotation body to NED over the interval (the velocity part is ``R N_a R^T dt``).
    :meth:`Eskf.propagate` adds the same blocks in place.
    """
    imu = sensors.imu
    qa = (R * np.square(imu.accel_noise)) @ R.T * dt
    q = np.zeros((N, N))
    q[V, V] = qa
    q[P, P] = qa * (0.25 * dt * dt)
    q[P, V] = q[V, P] = qa * (0.5 * dt)
    q[TH, TH] = np.diag(np.square(imu.gyro_noise)) * dt
    q[BA, BA] = np.diag(np.square(imu.accel_bias_walk)) * dt
    q[BG, BG] = np.diag(np.square(imu.gyro_bias_walk)) * dt
    return q


@dataclass
class _Event:
    t: float
    snapshot: tuple
    kind: str  # "imu" or "update"
    sample: NDArray | None = None
    dt: float = 0.0
    measurement: Measurement | None = None


class Eskf:
    """The 15-state error-state Kalman filter (see the module).

    Parameters
    ----------
    sensors : SensorSuite
        The IMU's densities (process noise) and the aiding sensors' noises (measurement noise).
    state : NavState
        The initial estimate at ``t0``.
    t0 : float
        s.
    covariance : array_like, shape (15, 15), optional
        The initial P (default :func:`initial_covariance`).
    process_scale : float
        Multiplies Q (1: the IMU's specification; < 1 an over-confident filter).
    history : float, optional
        Seconds of history kept for delayed measurements (default: the USBL's delay plus 1 s, or 0
        without a USBL).
    """

    def __init__(self, sensors: SensorSuite, state: NavState, t0: float = 0.0, covariance: ArrayLike | None = None,
                 process_scale: float = 1.0, history: float | None = None):
        self.sensors = sensors
        self._p, self._v, self._ba, self._bg = (np.array(x, dtype=float) for x in (state.p, state.v, state.b_a,
                                                                                    state.b_g))
        self._q = normalise(*np.asarray(state.q, dtype=float).tolist())
        P0 = np.array(initial_covariance(sensors) if covariance is None else covariance, dtype=float)
        if P0.shape != (N, N):
            raise ValueError(f"covariance must be of shape (15, 15), got {P0.shape}")
        self._P = np.zeros((_NC, _NC))  # the 15 states and the consider parameter (set at the first interval)
        self._P[:N, :N] = P0
        self._t = float(t0)
        self._w_m = np.zeros(3)  # the last angular-rate sample (raw)
        self._w_prev = np.zeros(3)  # the sample before it, for omega' at a lever arm
        self._w_prev2 = np.zeros(3)  # and the one before that
        self._dw = np.zeros(3)  # omega' at the last sample's instant (three-point backward difference), rad/s^2
        self._t_sample = float(t0)  # that instant: the middle of its interval, s
        self.process_scale = float(process_scale)
        self.history = (sensors.usbl.delay + 1.0 if sensors.usbl else 0.0) if history is None else float(history)
        self._log: list[_Event] = []
        self.dropped = 0
        self._A = np.zeros((_NC, _NC))
        self._A[P, V] = _I3
        self._A[TH, BG] = -_I3
        self._A[V.stop - 1, _C] = 1.0  # dv_z' += c
        self._accel_var = np.square(sensors.imu.accel_noise)
        self._q_diag = np.zeros((_NC, _NC))  # Q without the velocity part
        self._q_diag[:N, :N] = self.process_scale * process_noise(sensors, np.zeros((3, 3)), 1.0)

    # ----- the state -----
    @property
    def time(self) -> float:
        """The time of the estimate, s."""
        return self._t

    @property
    def state(self) -> NavState:
        """The nominal estimate (copies)."""
        return NavState(self._p.copy(), self._v.copy(), np.array(self._q), self._ba.copy(), self._bg.copy())

    @property
    def angular_rate(self) -> NDArray:
        """The estimated body rates ``w_m - b_g`` of the last IMU sample, rad/s, body axes, shape (3,)."""
        return self._w_m - self._bg

    @property
    def covariance(self) -> NDArray:
        """P of the error state, shape (15, 15) (a copy; without the consider parameter, see the module)."""
        return self._P[:N, :N].copy()

    def _snapshot(self) -> tuple:
        return (self._t, self._p.copy(), self._v.copy(), self._q, self._ba.copy(), self._bg.copy(), self._P.copy(),
                self._w_m.copy(), self._w_prev.copy(), self._w_prev2.copy(), self._dw.copy(), self._t_sample)

    def _restore(self, s: tuple) -> None:
        self._t, p, v, self._q, ba, bg, P_, w_m, w_prev, w_prev2, dw, self._t_sample = s
        self._dw = dw.copy()
        self._p, self._v, self._ba, self._bg, self._P = p.copy(), v.copy(), ba.copy(), bg.copy(), P_.copy()
        self._w_m, self._w_prev, self._w_prev2 = w_m.copy(), w_prev.copy(), w_prev2.copy()

    def _record(self, event: _Event) -> None:
        if self.history <= 0.0:
            return
        self._log.append(event)
        while self._log and self._log[0].t < self._t - self.history:
            self._log.pop(0)

    def read_rate(self, w_m: ArrayLike) -> None:
        """Take a gyro reading ``w_m`` (3,), rad/s, body axes, before the first interval: the rate
        :attr:`angular_rate` gives until the first :meth:`propagate` (zero otherwise)."""
        self._w_m = np.array(w_m, dtype=float)
        self._w_prev = self._w_m.copy()
        self._w_prev2 = self._w_m.copy()

    # ----- propagation -----
    def propagate(self, imu_sample: ArrayLike, dt: float) -> None:
        """Advance the estimate and P by dt (s) with one IMU sample ``(f_m, w_m)``, shape (6,), body axes, SI."""
        sample = np.asarray(imu_sample, dtype=float)
        if self.history > 0.0:
            self._record(_Event(self._t, self._snapshot(), "imu", sample.copy(), dt))
        if not np.array_equal(sample[3:], self._w_m):  # a new sample (not the second part of a split interval)
            self._w_prev2, self._w_prev, self._w_m = self._w_prev, self._w_m, sample[3:].copy()
            rate = self.sensors.imu.rate  # omega' at the sample's instant: second order (the two-point
            self._dw = (1.5 * self._w_m - 2.0 * self._w_prev + 0.5 * self._w_prev2) * rate  # one lags dt / 2)
            self._t_sample = self._t + 0.5 / rate
        w = sample[3:] - self._bg
        f = sample[:3] - self._ba
        lever = self.sensors.imu.lever_arm
        if any(lever):
            f = f - models.lever_acceleration(w, self._dw, lever)
        wl = w.tolist()
        half = product(*self._q, *from_rotation_vector(*(0.5 * dt * c for c in wl)))
        R = np.array(rotation_entries(*half))
        mean, var = second_order(R, f, self._P[TH, TH])
        hold_variance(self._P, _C, var + mean * mean)  # its second moment: the mean is not in the nominal state
        a = R @ f + models.GRAVITY
        self._p = self._p + self._v * dt + a * (0.5 * dt * dt)
        self._v = self._v + a * dt
        self._q = normalise(*product(*self._q, *from_rotation_vector(*(dt * c for c in wl))))
        A = self._A  # the constant blocks (dp' = dv, dtheta' = ... - db_g) are set once
        A[V, TH] = -R @ skew(f)
        A[V, BA] = -R
        A[TH, TH] = -skew(w)
        Ad = A * dt
        phi = _I + Ad + 0.5 * (Ad @ Ad)
        P_ = phi @ self._P @ phi.T
        qa = (R * self._accel_var) @ R.T * (self.process_scale * dt)
        P_[V, V] += qa
        P_[P, P] += qa * (0.25 * dt * dt)
        P_[P, V] += qa * (0.5 * dt)
        P_[V, P] += qa * (0.5 * dt)
        P_ += self._q_diag * dt
        self._P = 0.5 * (P_ + P_.T)
        self._t += dt

    # ----- updates -----
    def update(self, measurement: Measurement) -> Innovation | None:
        """Correct with any aiding measurement (dispatch on ``measurement.sensor``); its Innovation, or None
        when it came too late for the history (then ``dropped`` grows)."""
        if measurement.time < self._t - TIME_TOLERANCE:
            return self._retrodict(measurement)
        return self._apply(measurement)

    def update_dvl(self, measurement: Measurement) -> Innovation | None:
        """Velocity over ground in body axes, m/s, shape (3,) (:func:`auvtrack.navigation.models.dvl`)."""
        return self.update(_check(measurement, "dvl"))

    def update_depth(self, measurement: Measurement) -> Innovation | None:
        """Depth z, m, shape (1,)."""
        return self.update(_check(measurement, "depth"))

    def update_compass(self, measurement: Measurement) -> Innovation | None:
        """Heading psi, rad, shape (1,) (residual wrapped to [-pi, pi))."""
        return self.update(_check(measurement, "compass"))

    def update_usbl(self, measurement: Measurement) -> Innovation | None:
        """Position fix, NED m, shape (3,), applied at its measurement time (see the module)."""
        return self.update(_check(measurement, "usbl"))

    def update_gnss(self, measurement: Measurement) -> Innovation | None:
        """Position fix, NED m, shape (3,)."""
        return self.update(_check(measurement, "gnss"))

    def _model(self, m: Measurement) -> tuple[NDArray, NDArray, NDArray]:
        """``(residual, H, R)`` of a measurement at the current estimate."""
        s = self.sensors
        y = np.asarray(m.value, dtype=float)
        Rq = np.array(rotation_entries(*self._q))
        if m.sensor == "dvl" and s.dvl is not None:  # omega at the measurement's time, for omega x r
            w = self._w_m - self._bg + self._dw * (self._t - self._t_sample)
            pred = models.dvl(Rq, self._v, w, s.dvl.lever_arm)
            return y - pred, models.dvl_jacobian(Rq, self._v, s.dvl.lever_arm), np.diag(np.square(s.dvl.noise))
        if m.sensor == "depth" and s.depth is not None:
            return y - self._p[2:3], models.depth_jacobian(), np.array([[s.depth.noise**2]])
        if m.sensor == "compass" and s.compass is not None:
            nu = np.array([models.wrap(float(y[0] - models.heading(Rq)))])
            return nu, models.heading_jacobian(Rq), np.array([[s.compass.noise**2]])
        if m.sensor == "usbl" and s.usbl is not None:
            sd = s.usbl.sigma_0 + s.usbl.k_r * float(np.linalg.norm(self._p - np.asarray(s.usbl.transceiver)))
            return y - self._p, models.position_jacobian(), np.eye(3) * sd**2
        if m.sensor == "gnss" and s.gnss is not None:
            return y - self._p, models.position_jacobian(), np.diag(np.square(s.gnss.noise))
        raise ValueError(f"no {m.sensor!r} sensor in this filter's SensorSuite")

    def _apply(self, m: Measurement) -> Innovation:
        if self.history > 0.0:
            self._record(_Event(self._t, self._snapshot(), "update", measurement=m))
        nu, H15, Rm = self._model(m)
        Rm = Rm + R_FLOOR * np.eye(Rm.shape[0])
        H = np.zeros((H15.shape[0], _NC))
        H[:, :N] = H15
        PHt = self._P @ H.T
        S = H @ PHt + Rm
        S = 0.5 * (S + S.T)
        S_inv = np.linalg.inv(S)
        K = PHt @ S_inv
        K[_C] = 0.0  # Schmidt: the consider parameter is not estimated
        dx = K[:N] @ nu
        ikh = _I - K @ H
        P_ = ikh @ self._P @ ikh.T + K @ Rm @ K.T
        st = inject(NavState(self._p, self._v, np.array(self._q), self._ba, self._bg), dx)
        self._p, self._v, self._ba, self._bg = st.p, st.v, st.b_a, st.b_g
        self._q = (float(st.q[0]), float(st.q[1]), float(st.q[2]), float(st.q[3]))
        G = np.eye(_NC)
        G[:N, :N] = reset_jacobian(dx)
        P_ = G @ P_ @ G.T
        self._P = 0.5 * (P_ + P_.T)
        return Innovation(m.sensor, m.time, nu, S, float(nu @ S_inv @ nu))

    def _retrodict(self, m: Measurement) -> Innovation | None:
        """Apply a measurement older than the estimate at its own time, then replay what followed."""
        log = self._log
        if not log or log[0].t > m.time + TIME_TOLERANCE:
            self.dropped += 1
            return None
        # after the updates measured at the same time (their order is that of a prompt fix), before the IMU
        j = next((i for i, e in enumerate(log) if e.t > m.time + TIME_TOLERANCE
                  or (e.kind == "imu" and e.t >= m.time - TIME_TOLERANCE)), len(log))
        prev = log[j - 1] if j > 0 else None
        split = prev is not None and prev.kind == "imu" and prev.t + prev.dt > m.time + TIME_TOLERANCE
        start = j - 1 if split else j
        if start >= len(log):
            return self._apply(m)
        tail = log[start:]
        self._restore(tail[0].snapshot)
        del log[start:]
        if split:
            first = tail.pop(0)
            assert first.sample is not None
            self.propagate(first.sample, m.time - first.t)
            innovation = self._apply(m)
            self.propagate(first.sample, first.t + first.dt - m.time)
        else:
            innovation = self._apply(m)
        for e in tail:
            if e.kind == "imu":
                assert e.sample is not None
                self.propagate(e.sample, e.dt)
            else:
                assert e.measurement is not None
                self._apply(e.measurement)
        return innovation


def _check(m: Any, sensor: str) -> Measurement:
    if not isinstance(m, Measurement) or m.sensor != sensor:
        raise ValueError(f"expected a {sensor!r} Measurement, got {m!r}")
    return m
