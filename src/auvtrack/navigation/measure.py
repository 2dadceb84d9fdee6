"""Seeded measurements of the true motion: the IMU's samples and the aiding sensors' measurements.

Each sensor draws its noise from its own stream, ``numpy.random.default_rng`` on
``SeedSequence(seed, spawn_key=(SENSOR_INDEX[name],))`` (:func:`stream`): the same seed gives the same
numbers bit for bit, and adding, removing or changing one sensor changes no other sensor's noise.
Every sample time draws its noise, valid or not, so a DVL losing the seabed does not shift its
stream. The sensors never change the truth.

Timing. The IMU's sample k covers ``[t_k, t_k + dt]`` (``t_k = t0 + k dt``, ``dt = 1/rate``) and
reports the mean specific force and rate over it (``dv/dt`` and ``dtheta/dt`` of a strapdown IMU),
taken as the truth at the interval's midpoint (the midpoint rule, exact to O(dt^2)); the bias
is constant over an interval and walks between them: ``b_{k+1} = b_k + walk sqrt(dt) n_k``, with
the white noise of one sample of standard deviation ``density sqrt(rate)``. An aiding sensor at
``rate`` Hz measures at ``t0 + j / rate``, j = 1, 2, ... (its own times); the USBL's fix arrives
``delay`` s after it is measured.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvtrack.attitude.quaternion import rotation_matrix
from auvtrack.navigation.models import dvl, heading, specific_force, wrap_array
from auvtrack.navigation.sensors import SENSOR_INDEX, ImuSpec, SensorSuite
from auvtrack.navigation.truth import Trajectory

__all__ = ["Measurement", "ImuRecord", "SensorData", "stream", "count", "imu_noise", "imu_truth", "imu_record",
           "aiding_values", "noisy", "aiding_measurements", "measure", "DIMENSION"]


@dataclass(frozen=True)
class Measurement:
    """One aiding measurement: ``sensor`` ("dvl", "depth", "compass", "usbl", "gnss"), its measurement
    ``time`` (s), ``value`` (shape (3,) or (1,), SI: m/s, m, rad, m) and its ``arrival`` (s, >= time)."""

    sensor: str
    time: float
    value: NDArray
    arrival: float


@dataclass(frozen=True)
class ImuRecord:
    """The IMU's samples over a run and the true biases behind them.

    Attributes
    ----------
    times : ndarray, shape (n,)
        Start of each sample's interval, s.
    dt : float
        The interval, s (1 / rate).
    samples : ndarray, shape (n, 6)
        ``(f, w_m)`` per interval: specific force (m/s^2) and angular rate (rad/s), body axes.
    accel_bias, gyro_bias : ndarray, shape (n + 1, 3)
        The true biases over interval k (row k; the last row is the bias after the last interval).
    """

    times: NDArray
    dt: float
    samples: NDArray
    accel_bias: NDArray
    gyro_bias: NDArray


@dataclass(frozen=True)
class SensorData:
    """All the measurements of a run: the IMU's record and the aiding measurements sorted by arrival."""

    imu: ImuRecord
    aiding: list[Measurement]


def stream(seed: int, name: str) -> np.random.Generator:
    """The noise generator of sensor ``name``: ``default_rng(SeedSequence(seed, spawn_key=(index,)))``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(SENSOR_INDEX[name],)))


def count(t0: float, t_final: float, rate: float) -> int:
    """The samples of a sensor at ``rate`` Hz on ``(t0, t_final]`` (its intervals on ``[t0, t_final]``)."""
    return int(math.floor((t_final - t0) * rate + 1e-9))


def imu_noise(spec: ImuSpec, n: int, seed: int) -> tuple[NDArray, NDArray]:
    """The IMU's noise and true biases over n intervals, drawn from its stream (see the module's timing).

    Returns
    -------
    noise : ndarray, shape (n, 6)
        White noise of each sample (accelerometer m/s^2, gyro rad/s), sd ``density sqrt(rate)``.
    bias : ndarray, shape (n + 1, 6)
        ``(b_a, b_g)`` over interval k (row k; the last row is the bias after the last interval).
    """
    dt = 1.0 / spec.rate
    draws = stream(seed, "imu").standard_normal((n, 12))
    walk = np.sqrt(dt) * draws[:, 6:12] * np.concatenate([spec.accel_bias_walk, spec.gyro_bias_walk])
    bias = np.concatenate([spec.accel_bias, spec.gyro_bias]) + np.vstack([np.zeros((1, 6)), np.cumsum(walk, axis=0)])
    noise = draws[:, :6] * (math.sqrt(spec.rate) * np.concatenate([spec.accel_noise, spec.gyro_noise]))
    return noise, bias


def imu_truth(spec: ImuSpec, R: NDArray, a_n: NDArray, omega: NDArray, omega_dot: NDArray) -> NDArray:
    """The noise-free, bias-free IMU samples ``(f, omega)``, shape (n, 6), of the truth at the intervals' midpoints:
    R (n, 3, 3) body to NED, a_n (n, 3) NED m/s^2, omega and omega' (n, 3) body rad/s and rad/s^2."""
    f = specific_force(R, a_n, omega, omega_dot, spec.lever_arm)
    return np.hstack([f, np.asarray(omega, dtype=float)])


def imu_record(spec: ImuSpec, truth: Trajectory, t0: float, t_final: float, seed: int) -> ImuRecord:
    """The IMU's samples on ``[t0, t_final]`` (see the module's timing): ``f = R^T (a - g) + lever terms``
    (:func:`auvtrack.navigation.models.specific_force`) ``+ b_a + w_a`` and ``w_m = omega + b_g + w_g``."""
    dt = 1.0 / spec.rate
    n = count(t0, t_final, spec.rate)
    times = t0 + dt * np.arange(n)
    mid = times + 0.5 * dt
    noise, bias = imu_noise(spec, n, seed)
    R = rotation_matrix(truth.attitude(mid))
    exact = imu_truth(spec, R, truth.acceleration(mid), truth.angular_rate(mid), truth.angular_rate_rate(mid))
    samples = exact + bias[:-1] + noise
    return ImuRecord(times, dt, samples, bias[:, :3], bias[:, 3:])


def aiding_values(name: str, spec: Any, p: NDArray, v: NDArray, R: NDArray | None, omega: NDArray
                  ) -> tuple[NDArray, NDArray, NDArray]:
    """``(value, sd, valid)`` of aiding sensor ``name`` for n true samples, before noise.

    p, v (n, 3) NED m and m/s, R (n, 3, 3) body to NED (read by the DVL and the compass only), omega (n, 3)
    body rad/s. ``value`` (n, m), ``sd`` broadcastable to it, ``valid`` (n,) bool. DVL: ``R^T v + omega x r``
    (:func:`auvtrack.navigation.models.dvl`), valid while the altitude ``0 < seabed_depth - z <= max_altitude``;
    depth: z;
    compass: psi (:func:`~auvtrack.navigation.models.heading`); USBL: p with per-axis sd
    ``sigma_0 + k_r |p - p_t|``; GNSS: p while z < max_depth.
    """
    n = p.shape[0]
    if name in ("dvl", "compass") and R is None:
        raise ValueError(f"the {name} needs the attitude R")
    if name == "dvl":
        value = dvl(R, v, omega, spec.lever_arm)  # type: ignore[arg-type]
        altitude = spec.seabed_depth - p[:, 2]
        return value, np.asarray(spec.noise), (altitude > 0.0) & (altitude <= spec.max_altitude)
    if name == "depth":
        return p[:, 2:3], np.array([spec.noise]), np.ones(n, bool)
    if name == "compass":
        return heading(R)[:, None], np.array([spec.noise]), np.ones(n, bool)  # type: ignore[arg-type]
    if name == "usbl":
        sd = (spec.sigma_0 + spec.k_r * np.linalg.norm(p - np.asarray(spec.transceiver), axis=1))[:, None]
        return p, sd, np.ones(n, bool)
    return p, np.asarray(spec.noise), p[:, 2] < spec.max_depth  # gnss


#: The dimension of each aiding sensor's measurement.
DIMENSION = {"dvl": 3, "depth": 1, "compass": 1, "usbl": 3, "gnss": 3}


def noisy(name: str, value: NDArray, sd: NDArray, draws: NDArray) -> NDArray:
    """The measurement ``value + sd * draws`` (standard normal draws of the sensor's stream), a heading wrapped."""
    out = value + sd * draws
    return wrap_array(out) if name == "compass" else out


def aiding_measurements(suite: SensorSuite, truth: Trajectory, t0: float, t_final: float) -> list[Measurement]:
    """Every aiding sensor's measurements on ``(t0, t_final]`` that arrive by t_final, sorted by arrival
    (:func:`aiding_values` plus each sensor's noise; the USBL's fix arrives ``delay`` after it is measured)."""
    out: list[Measurement] = []
    for name, spec in suite.aiding.items():
        n = count(t0, t_final, spec.rate)
        if n == 0:
            continue
        times = t0 + np.arange(1, n + 1) / spec.rate
        p = np.asarray(truth.position(times), dtype=float)
        R = rotation_matrix(truth.attitude(times)) if name in ("dvl", "compass") else None
        v = np.asarray(truth.velocity(times), dtype=float) if name == "dvl" else p
        w = np.asarray(truth.angular_rate(times), dtype=float) if name == "dvl" else p
        value, sd, valid = aiding_values(name, spec, p, v, R, w)
        measured = noisy(name, value, sd, stream(suite.seed, name).standard_normal(value.shape))
        delay = spec.delay if name == "usbl" else 0.0
        for j in np.flatnonzero(valid):
            arrival = float(times[j]) + delay
            if arrival <= t_final + 1e-9:
                out.append(Measurement(name, float(times[j]), measured[j].copy(), arrival))
    order_of = {name: i for i, name in enumerate(suite.aiding)}
    out.sort(key=lambda m: (m.arrival, order_of[m.sensor]))
    return out


def measure(suite: SensorSuite, truth: Trajectory, t0: float, t_final: float) -> SensorData:
    """The IMU's record and the aiding measurements of a run on ``[t0, t_final]``."""
    return SensorData(imu_record(suite.imu, truth, t0, t_final, suite.seed),
                      aiding_measurements(suite, truth, t0, t_final))
