"""Run the filter along a given true trajectory with the sensors: estimates, covariances, NEES and NIS.

Open loop (the truth does not depend on the estimate): the sensors measure the truth
(:func:`auvtrack.navigation.measure.measure`), the filter propagates each IMU interval and takes
each aiding measurement when it *arrives*; a measurement that arrives inside an IMU interval
splits the interval there (the same sample on both parts), and a delayed one (the USBL's) is
applied at its measurement time by the filter's history (:class:`auvtrack.navigation.eskf.Eskf`).
The closed loop will call the same ``propagate`` / ``update`` in the same order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.navigation.consistency import nees
from auvtrack.navigation.error_state import NavState, difference, inject
from auvtrack.navigation.eskf import TIME_TOLERANCE, Eskf, Innovation
from auvtrack.navigation.measure import ImuRecord, Measurement, SensorData, measure
from auvtrack.navigation.sensors import SensorSuite
from auvtrack.navigation.truth import Trajectory

__all__ = ["Replay", "replay", "advance", "true_state", "perturbed"]


@dataclass(frozen=True)
class Replay:
    """A filter's run along the truth, sampled at t0 and after each ``every``-th IMU interval.

    Attributes
    ----------
    times : ndarray, shape (n,)
        s.
    p, v, q, b_a, b_g : ndarray, shapes (n, 3) and (n, 4)
        The estimates (:class:`auvtrack.navigation.error_state.NavState` conventions).
    covariance : ndarray, shape (n, 15, 15)
    error : ndarray, shape (n, 15)
        The true error ``truth (-) estimate`` (:func:`auvtrack.navigation.error_state.difference`).
    nees : ndarray, shape (n,)
    innovations : dict of str to list of Innovation
        Per aiding sensor, every update in order of arrival (its NIS is ``innovation.nis``).
    dropped : int
        Measurements that arrived too late for the filter's history.
    """

    times: NDArray
    p: NDArray
    v: NDArray
    q: NDArray
    b_a: NDArray
    b_g: NDArray
    covariance: NDArray
    error: NDArray
    nees: NDArray
    innovations: dict[str, list[Innovation]] = field(default_factory=dict)
    dropped: int = 0

    def nis(self, sensor: str) -> tuple[NDArray, NDArray]:
        """``(times, nis)`` of a sensor's updates (measurement times, s), shape (m,) each."""
        rows = self.innovations.get(sensor, [])
        return np.array([r.time for r in rows]), np.array([r.nis for r in rows])

    @property
    def sd(self) -> NDArray:
        """The filter's standard deviations, shape (n, 15)."""
        return np.sqrt(np.einsum("kii->ki", self.covariance))


def advance(f: Eskf, sample: NDArray, end: float, queue: Sequence[Measurement], j: int,
            innovations: dict[str, list[Innovation]]) -> int:
    """One IMU interval of the filter: the aiding measurements that arrive by ``end`` (s), then the rest.

    ``queue`` is sorted by arrival and ``queue[j:]`` not yet applied; a measurement arriving inside the
    interval splits it there (the same IMU ``sample`` (6,) on both parts). Each innovation is appended to
    ``innovations[sensor]``. Returns the index of the first measurement left for a later interval.
    """
    while j < len(queue) and queue[j].arrival <= end + TIME_TOLERANCE:
        m = queue[j]
        j += 1
        if m.arrival > f.time + TIME_TOLERANCE:
            f.propagate(sample, m.arrival - f.time)
        innovation = f.update(m)
        if innovation is not None:
            innovations.setdefault(m.sensor, []).append(innovation)
    if end - f.time > TIME_TOLERANCE:
        f.propagate(sample, end - f.time)
    return j


def true_state(truth: Trajectory, record: ImuRecord, t: float, k: int = 0) -> NavState:
    """The true nominal state at time t (s) with the IMU's true biases over its interval k."""
    ts = np.array([t])
    return NavState.of(truth.position(ts)[0], truth.velocity(ts)[0], truth.attitude(ts)[0], record.accel_bias[k],
                       record.gyro_bias[k])


def perturbed(state: NavState, covariance: ArrayLike, rng: np.random.Generator) -> NavState:
    """A state ``x (+) dx`` with dx drawn from N(0, covariance): an initial estimate consistent with P0."""
    dx = rng.multivariate_normal(np.zeros(15), np.asarray(covariance, dtype=float))
    return inject(state, dx)


def replay(truth: Trajectory, sensors: SensorSuite, t_final: float, *, t0: float = 0.0,
           initial: NavState | None = None, covariance: ArrayLike | None = None, process_scale: float = 1.0,
           data: SensorData | None = None, every: int = 1, history: float | None = None) -> Replay:
    """Run :class:`~auvtrack.navigation.eskf.Eskf` along ``truth`` on ``[t0, t_final]``.

    Parameters
    ----------
    truth : Trajectory
    sensors : SensorSuite
        Its specifications generate the measurements and tune the filter.
    t_final, t0 : float
        s.
    initial : NavState, optional
        The initial estimate; by default the true p, v, q at t0 with zero biases (the filter does
        not know the turn-on biases).
    covariance : array_like, shape (15, 15), optional
        P0 (default :func:`auvtrack.navigation.eskf.initial_covariance`).
    process_scale : float
        Multiplies the filter's Q (an over-confident filter: < 1); the sensors keep their noise.
    data : SensorData, optional
        Measurements made beforehand (by default ``measure(sensors, truth, t0, t_final)``).
    every : int
        Record every ``every``-th IMU interval.
    history : float, optional
        The filter's history for delayed fixes, s.

    Returns
    -------
    Replay
    """
    data = measure(sensors, truth, t0, t_final) if data is None else data
    rec = data.imu
    if initial is None:
        exact = true_state(truth, rec, t0)
        initial = NavState(exact.p, exact.v, exact.q, np.zeros(3), np.zeros(3))
    f = Eskf(sensors, initial, t0, covariance, process_scale, history)
    n = rec.times.size
    kept = [0] + [k + 1 for k in range(n) if (k + 1) % every == 0]
    rows: list[tuple] = []
    innovations: dict[str, list[Innovation]] = {name: [] for name in sensors.aiding}

    def keep() -> None:
        s = f.state
        rows.append((f.time, s.p, s.v, s.q, s.b_a, s.b_g, f.covariance))

    keep()
    queue, j = data.aiding, 0
    for k in range(n):
        end = rec.times[k] + rec.dt
        j = advance(f, rec.samples[k], end, queue, j, innovations)
        if (k + 1) % every == 0:
            keep()
    times = np.array([r[0] for r in rows])
    p, v, q, ba, bg, cov = (np.array([r[i] for r in rows]) for i in range(1, 7))
    idx = np.array(kept)
    err = difference(truth.position(times), truth.velocity(times), truth.attitude(times), rec.accel_bias[idx],
                     rec.gyro_bias[idx], p, v, q, ba, bg)
    return Replay(times, p, v, q, ba, bg, cov, err, nees(err, cov), innovations, f.dropped)
