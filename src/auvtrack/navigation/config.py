"""The ``[navigation]`` table: which state the controllers read, and the filter's initial estimate and tuning.

``estimator = "truth"`` (the default, and the meaning of a scenario without the table) feeds the
controllers the true state, as every run did before navigation existed; ``"eskf"`` feeds them the
estimate of :class:`auvtrack.navigation.eskf.Eskf` driven by the ``[sensors]`` of the scenario
(:class:`auvtrack.navigation.sensors.SensorSuite`; without a ``[sensors]`` table, its defaults: IMU,
DVL, depth and compass). Keys (all optional):

* ``estimator``: ``"truth"`` or ``"eskf"``;
* ``initial``: the filter's initial estimate. ``"drawn"`` (the default): the true state at t = 0
  perturbed by one draw from the initial covariance P0 (its own seeded stream, so that the NEES of
  a Monte Carlo over ``sensors.seed`` is chi-square from the start); ``"truth"``: the true p, v, q
  with zero biases (the filter does not know the turn-on biases); ``"exact"``: the true state
  including the biases (noise-free checks);
* ``position_sd`` (m), ``velocity_sd`` (m/s), ``attitude_sd`` (rad, one or three: roll, pitch,
  heading in local axes): P0's standard deviations, overriding
  :func:`auvtrack.navigation.eskf.initial_covariance`'s defaults from the sensor specifications;
* ``process_scale``: multiplies the filter's process noise Q (1: the IMU's specification).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvtrack.errors import ConfigError
from auvtrack.navigation.sensors import SensorSuite
from auvtrack.rules import is_number, number, vector

__all__ = ["Navigation", "check_navigation", "check_autopilot", "check_divides", "ESTIMATORS", "INITIAL", "KEYS",
           "INITIAL_STREAM"]

ESTIMATORS = ("truth", "eskf")
INITIAL = ("drawn", "truth", "exact")
KEYS = ("estimator", "initial", "position_sd", "velocity_sd", "attitude_sd", "process_scale")
#: The spawn key of the initial estimate's draw (after the sensors' 0-5,
#: :data:`~auvtrack.navigation.sensors.SENSOR_INDEX`).
INITIAL_STREAM = 6


@dataclass(frozen=True)
class Navigation:
    """The navigation settings of a scenario, validated when built (each refusal names its dotted key).

    Attributes
    ----------
    estimator : {"truth", "eskf"}
    sensors : SensorSuite
    initial : {"drawn", "truth", "exact"}
    position_sd, velocity_sd : float or None
        P0's standard deviations of position (m) and velocity (m/s), > 0; None: from the sensors.
    attitude_sd : tuple of 3 float or None
        rad, > 0 (roll, pitch, heading; local axes).
    process_scale : float
        > 0.
    """

    estimator: str = "truth"
    sensors: SensorSuite = field(default_factory=SensorSuite)
    initial: str = "drawn"
    position_sd: float | None = None
    velocity_sd: float | None = None
    attitude_sd: Any = None
    process_scale: float = 1.0

    def __post_init__(self) -> None:
        if self.estimator not in ESTIMATORS:
            raise ConfigError("navigation.estimator",
                              f"expected one of {', '.join(ESTIMATORS)}, got {self.estimator!r}")
        if self.initial not in INITIAL:
            raise ConfigError("navigation.initial", f"expected one of {', '.join(INITIAL)}, got {self.initial!r}")
        if not isinstance(self.sensors, SensorSuite):
            raise ConfigError("sensors", f"expected a SensorSuite, got {self.sensors!r}")
        for name in ("position_sd", "velocity_sd"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, number(getattr(self, name), f"navigation.{name}", positive=True))
        if self.attitude_sd is not None:
            key = "navigation.attitude_sd"
            sd = (number(self.attitude_sd, key, positive=True),) * 3 if is_number(self.attitude_sd) else \
                vector(self.attitude_sd, 3, key)
            for i, v in enumerate(sd):
                if v <= 0.0:
                    raise ConfigError(f"{key}[{i}]", f"must be > 0, got {v:g}")
            object.__setattr__(self, "attitude_sd", tuple(sd))
        scale = number(self.process_scale, "navigation.process_scale", positive=True)
        if not math.isfinite(scale) or scale > 1e6:
            raise ConfigError("navigation.process_scale", f"must be within (0, 1e6], got {scale:g}")
        object.__setattr__(self, "process_scale", scale)

    @property
    def estimated(self) -> bool:
        """True when the controllers read the filter's estimate."""
        return self.estimator == "eskf"

    def covariance(self) -> NDArray:
        """P0, shape (15, 15) (:func:`auvtrack.navigation.eskf.initial_covariance` with the overrides)."""
        from auvtrack.navigation.eskf import initial_covariance

        return initial_covariance(self.sensors, self.position_sd, self.velocity_sd, self.attitude_sd)

    def initial_rng(self) -> np.random.Generator:
        """The stream of the initial estimate's draw: ``SeedSequence(sensors.seed, spawn_key=(6,))``."""
        return np.random.default_rng(np.random.SeedSequence(self.sensors.seed, spawn_key=(INITIAL_STREAM,)))

    def describe(self) -> dict:
        """For the summary's settings."""
        s = self.sensors
        return {"estimator": self.estimator, "initial": self.initial, "seed": s.seed, "imu_rate_hz": s.imu.rate,
                "aiding": {name: spec.rate for name, spec in s.aiding.items()}, "process_scale": self.process_scale}

    def describe_line(self) -> str:
        """What ``auvtrack check`` prints: the estimator, the sensors and their rates."""
        s = self.sensors
        aids = ", ".join(f"{name} {spec.rate:g} Hz" for name, spec in s.aiding.items()) or "no aiding sensor"
        if not self.estimated:
            return f"navigation: the controllers read the true state (estimator = 'truth'; sensors unused: {aids})"
        return (f"navigation: the controllers read the ESKF's estimate (truth RK4-integrated per IMU sample): IMU "
                f"{s.imu.rate:g} Hz, {aids}; seed {s.seed}, initial estimate {self.initial}")

    @classmethod
    def from_document(cls, document: Mapping[str, Any]) -> Navigation | None:
        """The settings of a document's ``[navigation]`` and ``[sensors]`` tables; None when it has neither."""
        nav, sensors = document.get("navigation"), document.get("sensors")
        if nav is None and sensors is None:
            return None
        if nav is None:
            nav = {}
        if not isinstance(nav, Mapping):
            raise ConfigError("navigation", f"expected a table, got {nav!r}")
        for key in nav:
            if key not in KEYS:
                raise ConfigError(f"navigation.{key}", f"unknown key (expected one of {', '.join(KEYS)})")
        suite = SensorSuite() if sensors is None else SensorSuite.from_mapping(sensors)  # no table: the defaults
        return cls(sensors=suite, **dict(nav))


def check_navigation(navigation: Navigation, dynamics: Any) -> None:
    """Refuse an estimator the lecture's law cannot close its loop on: ``"eskf"`` needs ``[vehicle.dynamics]``
    (a dynamic plant, thrusters or fins, gives the IMU its true acceleration), and a ``controller.rate`` that
    divides ``sensors.imu.rate`` (the controller acts on IMU samples)."""
    if not navigation.estimated:
        return
    if dynamics is None:
        raise ConfigError("navigation.estimator", "'eskf' needs [vehicle.dynamics]: the kinematic plant has no "
                          "acceleration for the IMU to measure (use estimator = 'truth')")
    if dynamics.rate is not None:
        check_divides(navigation, dynamics.rate)


def check_autopilot(navigation: Navigation, rate: float | None) -> None:
    """Refuse ``"eskf"`` for an autopilot (depth-heading, path following, manoeuvre) that is not sampled: its
    continuous states would need estimating too; a sampled one (``controller.rate``, dividing the IMU's rate)
    takes each sample on the estimate."""
    if not navigation.estimated:
        return
    if rate is None:
        raise ConfigError("navigation.estimator", "'eskf' with an autopilot needs controller.rate (sampled: each "
                          "sample taken on the estimate); the continuous autopilot is not wired")
    check_divides(navigation, rate)


def check_divides(navigation: Navigation, rate: float) -> None:
    """Refuse a ``controller.rate`` (Hz) that does not divide ``sensors.imu.rate`` (the controller acts on IMU
    samples)."""
    imu = navigation.sensors.imu.rate
    ratio = imu / rate
    if abs(ratio - round(ratio)) > 1e-9 * ratio or ratio < 1.0 - 1e-12:
        raise ConfigError("controller.rate", f"with navigation.estimator = 'eskf' the controller acts on IMU "
                          f"samples: its rate must divide sensors.imu.rate ({imu:g} Hz), got {rate:g}")
