"""Sensor specifications: the ``[sensors]`` tables as frozen dataclasses, validated when built.

Each specification names its settings by their dotted keys in a scenario file
(``sensors.imu.rate``, ``sensors.dvl.max_altitude``, ...) and refuses a bad value with
:class:`auvtrack.errors.ConfigError` naming that key; :class:`SensorSuite` checks the whole (every
aiding sensor at most as fast as the IMU). The measurements themselves are in
:mod:`auvtrack.navigation.measure`, their equations in :mod:`auvtrack.navigation.models`.

Units SI, frames NED (z down) and body (x forward, y starboard, z down). Noises of the IMU and
bias random walks are continuous *densities*: the standard deviation of one sample at ``rate`` Hz
is ``density * sqrt(rate)``, that of the walk over a step dt is ``walk * sqrt(dt)``.

Defaults and their sources
--------------------------
* IMU, tactical grade (Groves, *Principles of GNSS, Inertial, and Multisensor Integrated
  Navigation Systems*, 2nd ed. 2013, sec. 4.4; a KVH 1750 / Honeywell HG1700 class unit):
  100 Hz; accelerometer noise 100 ug/sqrt(Hz) = 9.81e-4 m/s^2/sqrt(Hz); gyro angle random walk
  0.1 deg/sqrt(h) = 2.91e-5 rad/s/sqrt(Hz); turn-on biases of 1 mg and 1 deg/h per axis (signs
  +, -, +), which are also the filter's initial standard deviations; bias random walks
  1e-5 m/s^2/sqrt(s) and 1e-7 rad/s/sqrt(s) (of the order of the bias instabilities, 0.05 mg and
  0.1 deg/h, over a few minutes).
* DVL, 600 kHz class (Teledyne RDI Workhorse / Pathfinder: long-term accuracy 0.2-0.4 % +-
  2 mm/s, bottom-track range 60-90 m): 5 Hz, 0.01 m/s per axis, lost above 60 m altitude over a
  flat seabed at 100 m depth.
* Depth (pressure sensor of 0.01 % of a 500 m full scale): 10 Hz, 0.05 m.
* Compass (fluxgate or AHRS heading, 0.5 deg accuracy class): 10 Hz, 0.5 deg.
* USBL (Sonardyne Ranger 2 / Kongsberg HiPAP class: 0.1-0.5 % of slant range): 1 Hz,
  sigma = 0.1 m + 0.005 range per axis, delivered 0.5 s after its measurement time (the acoustic
  travel time and processing), transceiver at the surface origin.
* GNSS (standalone receiver): 1 Hz, 2 m per axis, while z < 0.5 m.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from auvtrack.errors import ConfigError
from auvtrack.rules import OFFSET, is_number, number, vector, within_norm

__all__ = ["ImuSpec", "DvlSpec", "DepthSpec", "CompassSpec", "UsblSpec", "GnssSpec", "SensorSuite",
           "AIDING", "SENSOR_INDEX", "G", "DEG", "MG", "DEG_PER_HOUR"]

G = 9.81  #: gravity, m/s^2 (g_n = (0, 0, G) in NED)
DEG = math.pi / 180.0
MG = 1e-3 * G  #: one milli-g, m/s^2
DEG_PER_HOUR = DEG / 3600.0  #: rad/s

Vec3 = tuple[float, float, float]

#: The fixed index of each sensor's noise stream: ``SeedSequence(seed, spawn_key=(index,))``, so adding or
#: removing a sensor never changes the noise of the others.
SENSOR_INDEX = {"imu": 0, "dvl": 1, "depth": 2, "compass": 3, "usbl": 4, "gnss": 5}
#: The aiding sensors, in the order their updates are applied at a common time.
AIDING = ("dvl", "depth", "compass", "usbl", "gnss")


def _three(value: Any, key: str, *, minimum: float | None = None) -> Vec3:
    """A scalar (the same on each axis) or a 3-vector, each >= minimum when given."""
    if is_number(value):
        v = number(value, key, minimum=minimum)
        return (v, v, v)
    x = vector(value, 3, key)
    if minimum is not None:
        for i, c in enumerate(x):
            if c < minimum:
                raise ConfigError(f"{key}[{i}]", f"must be >= {minimum:g}, got {c:g}")
    return (x[0], x[1], x[2])


class _Spec:
    """Shared checks; ``KEY`` is the table's dotted name."""

    KEY: ClassVar[str] = ""
    rate: float
    _RATE_MAX: ClassVar[float] = 10_000.0

    def _set(self, name: str, value: Any) -> None:
        object.__setattr__(self, name, value)

    def _positive(self, name: str) -> None:
        self._set(name, number(getattr(self, name), f"{self.KEY}.{name}", positive=True))

    def _nonnegative(self, name: str) -> None:
        self._set(name, number(getattr(self, name), f"{self.KEY}.{name}", minimum=0.0))

    def _vector(self, name: str, minimum: float | None = None) -> None:
        self._set(name, _three(getattr(self, name), f"{self.KEY}.{name}", minimum=minimum))

    def _point(self, name: str) -> None:
        """3 numbers (m, body axes): a point on or near the vehicle, within 1 km (as vehicle.control_point)."""
        self._vector(name)
        within_norm(getattr(self, name), f"{self.KEY}.{name}", OFFSET)

    def _rate(self) -> None:
        self._positive("rate")
        rate = self.rate
        if rate > self._RATE_MAX:
            raise ConfigError(f"{self.KEY}.rate", f"must be <= {self._RATE_MAX:g} Hz, got {rate:g}")


@dataclass(frozen=True)
class ImuSpec(_Spec):
    """An IMU at ``lever_arm`` (body axes, m from the body origin): specific force and angular rate.

    Attributes
    ----------
    rate : float
        Hz.
    accel_noise, gyro_noise : float or 3 floats
        White-noise densities, m/s^2/sqrt(Hz) and rad/s/sqrt(Hz), >= 0.
    accel_bias, gyro_bias : float or 3 floats
        The true turn-on biases, m/s^2 and rad/s (any sign).
    accel_bias_walk, gyro_bias_walk : float or 3 floats
        Random-walk densities of the biases, m/s^2/sqrt(s) and rad/s/sqrt(s), >= 0.
    accel_bias_sd, gyro_bias_sd : float or 3 floats
        The filter's initial standard deviations of the biases (the turn-on bias repeatability),
        m/s^2 and rad/s, > 0.
    lever_arm : 3 floats
        r_imu in body axes, m.
    """

    KEY: ClassVar[str] = "sensors.imu"
    rate: float = 100.0
    accel_noise: Any = 100e-6 * G
    gyro_noise: Any = 0.1 * DEG / 60.0
    accel_bias: Any = (MG, -MG, MG)
    gyro_bias: Any = (DEG_PER_HOUR, -DEG_PER_HOUR, DEG_PER_HOUR)
    accel_bias_walk: Any = 1e-5
    gyro_bias_walk: Any = 1e-7
    accel_bias_sd: Any = MG
    gyro_bias_sd: Any = DEG_PER_HOUR
    lever_arm: Any = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        self._rate()
        for name in ("accel_noise", "gyro_noise", "accel_bias_walk", "gyro_bias_walk"):
            self._vector(name, minimum=0.0)
        for name in ("accel_bias", "gyro_bias"):
            self._vector(name)
        self._point("lever_arm")
        for name in ("accel_bias_sd", "gyro_bias_sd"):
            self._vector(name, minimum=0.0)
            if min(getattr(self, name)) <= 0.0:
                raise ConfigError(f"{self.KEY}.{name}", f"must be > 0, got {getattr(self, name)}")


@dataclass(frozen=True)
class DvlSpec(_Spec):
    """A bottom-tracking DVL at ``lever_arm``: velocity over ground in body axes, ``nu_1 + omega x r``.

    Valid while the altitude ``seabed_depth - z`` (m, flat seabed, ``seabed_depth`` > 0) is above zero and at
    most ``max_altitude``.
    ``noise`` is the standard deviation per axis (m/s) of one measurement.
    """

    KEY: ClassVar[str] = "sensors.dvl"
    rate: float = 5.0
    noise: Any = 0.01
    max_altitude: float = 60.0
    seabed_depth: float = 100.0
    lever_arm: Any = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        self._rate()
        self._vector("noise", minimum=0.0)
        self._positive("max_altitude")
        self._set("seabed_depth", number(self.seabed_depth, f"{self.KEY}.seabed_depth", positive=True))  # m, down
        self._point("lever_arm")


@dataclass(frozen=True)
class DepthSpec(_Spec):
    """A pressure depth sensor: z plus noise (standard deviation ``noise``, m)."""

    KEY: ClassVar[str] = "sensors.depth"
    rate: float = 10.0
    noise: float = 0.05

    def __post_init__(self) -> None:
        self._rate()
        self._nonnegative("noise")


@dataclass(frozen=True)
class CompassSpec(_Spec):
    """A compass: the heading psi = atan2(R10, R00) plus noise (standard deviation ``noise``, rad)."""

    KEY: ClassVar[str] = "sensors.compass"
    rate: float = 10.0
    noise: float = 0.5 * DEG

    def __post_init__(self) -> None:
        self._rate()
        self._nonnegative("noise")


@dataclass(frozen=True)
class UsblSpec(_Spec):
    """USBL fixes of the body origin: NED position, per-axis sd ``sigma_0 + k_r * range``, after ``delay``.

    ``range`` is the distance (m) from the transceiver at ``transceiver`` (NED, m); each fix is
    measured every 1/rate s and delivered ``delay`` s later.
    """

    KEY: ClassVar[str] = "sensors.usbl"
    rate: float = 1.0
    sigma_0: float = 0.1
    k_r: float = 0.005
    delay: float = 0.5
    transceiver: Any = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        self._rate()
        self._nonnegative("sigma_0")
        self._nonnegative("k_r")
        self._nonnegative("delay")
        self._vector("transceiver")


@dataclass(frozen=True)
class GnssSpec(_Spec):
    """GNSS position fixes (NED, m, sd ``noise`` per axis) while the true z < ``max_depth`` (m)."""

    KEY: ClassVar[str] = "sensors.gnss"
    rate: float = 1.0
    noise: Any = 2.0
    max_depth: float = 0.5

    def __post_init__(self) -> None:
        self._rate()
        self._vector("noise", minimum=0.0)
        self._set("max_depth", number(self.max_depth, f"{self.KEY}.max_depth", minimum=0.0))  # m below the surface


_SPECS: dict[str, type[_Spec]] = {"imu": ImuSpec, "dvl": DvlSpec, "depth": DepthSpec, "compass": CompassSpec,
                           "usbl": UsblSpec, "gnss": GnssSpec}


@dataclass(frozen=True)
class SensorSuite:
    """The vehicle's sensors: an IMU and any of the aiding sensors (``None``: absent), and the noise seed.

    ``seed`` (``[sensors] seed``, an int >= 0) seeds every sensor's noise through its own child
    ``SeedSequence(seed, spawn_key=(SENSOR_INDEX[name],))``.
    """

    seed: int = 0
    imu: ImuSpec = field(default_factory=ImuSpec)
    dvl: DvlSpec | None = field(default_factory=DvlSpec)
    depth: DepthSpec | None = field(default_factory=DepthSpec)
    compass: CompassSpec | None = field(default_factory=CompassSpec)
    usbl: UsblSpec | None = None
    gnss: GnssSpec | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.seed, int) and not isinstance(self.seed, bool)) or self.seed < 0:
            raise ConfigError("sensors.seed", f"expected an integer >= 0, got {self.seed!r}")
        if not isinstance(self.imu, ImuSpec):
            raise ConfigError("sensors.imu", f"expected an ImuSpec, got {self.imu!r}")
        for name in AIDING:
            spec: Any = getattr(self, name)
            if spec is None:
                continue
            if not isinstance(spec, _SPECS[name]):
                raise ConfigError(f"sensors.{name}", f"expected a {_SPECS[name].__name__} or None, got {spec!r}")
            if spec.rate > self.imu.rate:
                raise ConfigError(f"sensors.{name}.rate", f"must be <= sensors.imu.rate ({self.imu.rate:g} Hz), "
                                  f"got {spec.rate:g}")

    @property
    def aiding(self) -> dict[str, Any]:
        """The aiding sensors present, by name, in :data:`AIDING` order."""
        return {name: getattr(self, name) for name in AIDING if getattr(self, name) is not None}

    @classmethod
    def from_mapping(cls, table: Mapping[str, Any]) -> SensorSuite:
        """The suite of a ``[sensors]`` table: ``seed`` and sub-tables ``imu``, ``dvl``, ... (absent: no sensor).

        An unknown key is refused naming it (``sensors.dvl.max_altitud: unknown key``); the IMU
        takes its defaults when its table is absent.
        """
        if not isinstance(table, Mapping):
            raise ConfigError("sensors", f"expected a table, got {table!r}")
        kwargs: dict[str, Any] = {"seed": table.get("seed", 0)}
        for key, value in table.items():
            if key == "seed":
                continue
            if key not in _SPECS:
                raise ConfigError(f"sensors.{key}", f"unknown key (expected seed or one of {', '.join(_SPECS)})")
            if not isinstance(value, Mapping):
                raise ConfigError(f"sensors.{key}", f"expected a table, got {value!r}")
            spec = _SPECS[key]
            names = {f.name for f in dataclasses.fields(spec)}  # type: ignore[arg-type]
            for name in value:
                if name not in names:
                    raise ConfigError(f"sensors.{key}.{name}",
                                      f"unknown key (expected one of {', '.join(sorted(names))})")
            kwargs[key] = spec(**value)
        for name in AIDING:
            kwargs.setdefault(name, None)
        return cls(**kwargs)
