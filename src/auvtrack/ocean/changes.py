"""MSS's changing current: a speed and a direction that approach new values with first-order rates.

Fossen's MSS ``CRAFT/AUV/SIMremus100.m`` (the 3-D ALOS case, ControlFlag 4, of the version before
its 2026-11-02 revision, which replaced it with the bounded Gauss-Markov ``oceanCurrents.m``) steps

    V_c    <- exp(-h w_V) V_c + (1 - exp(-h w_V)) V_target           for t > 800 s, else 0.5 m/s
    beta_c <- exp(-h w_beta) beta_c + (1 - exp(-h w_beta)) beta_target   for t > 500 s, else 150 deg

with w_V = 0.05 rad/s, V_target = 0.65 m/s, w_beta = 0.1 rad/s, beta_target = 160 deg, h = 0.05 s,
and adds white noise every sample (randn/1000 rad to beta_c, 0.002 randn m/s to V_c), which is not
reproduced here (sum a Gauss-Markov field for a smooth random part). That recursion is the exact
discretisation of

    V'    = w_V    (V_target    - V)       for t >= t_V     (V = V_0 before)
    beta' = w_beta (beta_target - beta)    for t >= t_beta  (beta = beta_0 before)

which is solved here in closed form:

    V(t)    = V_target    + (V_0    - V_target)    exp(-w_V    (t - t_V))       t >= t_V
    beta(t) = beta_target + (beta_0 - beta_target) exp(-w_beta (t - t_beta))   t >= t_beta

so the velocity v = (V cos beta, V sin beta, v_down) (NED; beta from north, clockwise, the direction
the water goes towards; Fossen 2021, sec. 10.3, the current in terms of speed and direction) and its time
derivative are exact. The derivative jumps at t_V and t_beta (from 0 to w (target - start)): a
corner the integrator should be told of (:attr:`ChangingCurrent.corners`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from auvtrack.errors import ConfigError
from auvtrack.ocean.currents import check_sea_speed
from auvtrack.ocean.field import Mat3, Vec3, finite

__all__ = ["ChangingCurrent", "approach", "changing_at", "current_of"]

_ZERO33: Mat3 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def approach(t: float, start: float, target: float, rate: float, t0: float) -> tuple[float, float]:
    """First-order approach from ``start`` to ``target`` beginning at ``t0``: value and derivative.

    Parameters
    ----------
    t, t0 : float
        Time and start of the change, s.
    start, target : float
        Values before and long after.
    rate : float
        w, 1/s (rad/s in MSS's notation), >= 0.

    Returns
    -------
    (float, float)
        x(t) and x'(t): ``start, 0`` before t0; ``target + (start - target) e^{-w (t - t0)}`` and
        ``-w (start - target) e^{-w (t - t0)}`` after.
    """
    if t < t0:
        return start, 0.0
    e = math.exp(-rate * (t - t0))
    return target + (start - target) * e, -rate * (start - target) * e


def current_of(v: float, dv: float, b: float, db: float, vertical: float) -> tuple[float, ...]:
    """The velocity (m/s) and its time derivative (m/s^2), inertial NED, of a current of speed V = ``v`` (m/s)
    towards b (rad, from north, clockwise), with their rates ``dv``, ``db``, and a vertical part (m/s, down):
    ``(V cos b, V sin b, v_down, V' cos b - V b' sin b, V' sin b + V b' cos b, 0)``."""
    c, s = math.cos(b), math.sin(b)
    return v * c, v * s, vertical, dv * c - v * db * s, dv * s + v * db * c, 0.0


def changing_at(f, a: int, t: float) -> tuple[float, ...]:
    """:func:`current_of` the change packed at ``f[a]``: ``f[a:a + 9]`` = speed, its target, rate and time;
    direction (rad), its target, rate and time; the vertical part (:attr:`ChangingCurrent.packed`)."""
    v, dv = approach(t, f[a], f[a + 1], f[a + 2], f[a + 3])
    b, db = approach(t, f[a + 4], f[a + 5], f[a + 6], f[a + 7])
    return current_of(v, dv, b, db, f[a + 8])


class ChangingCurrent:
    """A horizontal current of speed V and direction beta changing with first-order rates (MSS).

    Parameters
    ----------
    speed : float
        V_0, m/s, >= 0 (``<key>.speed``).
    direction : float
        beta_0, deg, from north clockwise, the direction the water flows towards (``<key>.direction``).
    speed_target, speed_rate, speed_time : float, optional
        V_target (m/s, >= 0), w_V (1/s, >= 0) and t_V (s): from t_V the speed approaches V_target
        (``<key>.speed_target`` ...). Without a target the speed stays V_0.
    direction_target, direction_rate, direction_time : float, optional
        beta_target (deg), w_beta (1/s, >= 0) and t_beta (s), the same for the direction.
    vertical : float
        A constant vertical part, m/s, positive down (``<key>.vertical``; MSS passes 0.1 m/s as wc).
    key : str
        Prefix of the keys named in messages.

    Raises
    ------
    ConfigError
        Naming the key of any setting that is not a finite number, a negative speed or rate, or a
        target given without its rate and time (or the reverse).
    """

    def __init__(
        self,
        speed: float,
        direction: float,
        *,
        speed_target: float | None = None,
        speed_rate: float | None = None,
        speed_time: float | None = None,
        direction_target: float | None = None,
        direction_rate: float | None = None,
        direction_time: float | None = None,
        vertical: float = 0.0,
        key: str = "current",
    ):
        self.key = key
        self.speed = finite(speed, f"{key}.speed", nonnegative=True)
        self.direction = finite(direction, f"{key}.direction")
        self.vertical = finite(vertical, f"{key}.vertical")
        self.speed_change = self._change(
            "speed", speed_target, speed_rate, speed_time, self.speed, nonnegative_target=True
        )
        self.direction_change = self._change(
            "direction", direction_target, direction_rate, direction_time, self.direction, nonnegative_target=False
        )
        for name, value in (("speed", self.speed), ("speed_target", self.speed_change[0]),
                            ("vertical", self.vertical)):
            check_sea_speed(abs(value), f"{key}.{name}")
        self._v = (self.speed, self.speed_change[0], self.speed_change[1], self.speed_change[2])
        d2r = math.pi / 180.0
        self._b = (
            self.direction * d2r,
            self.direction_change[0] * d2r,
            self.direction_change[1],
            self.direction_change[2],
        )

    def _change(self, name, target, rate, time, start, nonnegative_target) -> tuple[float, float, float]:
        given = [x is not None for x in (target, rate, time)]
        if not any(given):
            return start, 0.0, 0.0
        if not all(given):
            missing = [f"{self.key}.{name}_{s}" for s, g in zip(("target", "rate", "time"), given) if not g]
            raise ConfigError(f"{self.key}.{name}_target", f"a change of {name} also needs {', '.join(missing)}")
        return (
            finite(target, f"{self.key}.{name}_target", nonnegative=nonnegative_target),
            finite(rate, f"{self.key}.{name}_rate", nonnegative=True),
            finite(time, f"{self.key}.{name}_time"),
        )

    @classmethod
    def mss_remus100(cls, vertical: float = 0.0, key: str = "current") -> ChangingCurrent:
        """MSS's SIMremus100.m current: 0.5 m/s towards 150 deg; 160 deg from 500 s (w = 0.1), 0.65 m/s
        from 800 s (w = 0.05); without MSS's white noise.

        Parameters
        ----------
        vertical : float
            Vertical part, m/s, positive down: 0 here by default (issue 20's description);
            MSS's script passes ``wc = 0.1`` m/s to ``remus100.m`` throughout.
        key : str
            Prefix of the keys named in messages.
        """
        return cls(
            0.5,
            150.0,
            speed_target=0.65,
            speed_rate=0.05,
            speed_time=800.0,
            direction_target=160.0,
            direction_rate=0.1,
            direction_time=500.0,
            vertical=vertical,
            key=key,
        )

    @property
    def corners(self) -> tuple[float, ...]:
        """Times (s) at which the rate jumps (a change with a non-zero step and rate)."""
        out = []
        for start, (target, rate, t0) in ((self.speed, self.speed_change), (self.direction, self.direction_change)):
            if rate > 0.0 and target != start:
                out.append(t0)
        return tuple(sorted(out))

    @property
    def mean(self) -> ChangingCurrent:
        """Itself: deterministic."""
        return self

    def speed_direction(self, t: float) -> tuple[float, float, float, float]:
        """``(V, V', beta, beta')`` at t: m/s, m/s^2, rad (from north, clockwise), rad/s."""
        v, dv = approach(t, self._v[0], self._v[1], self._v[2], self._v[3])
        b, db = approach(t, self._b[0], self._b[1], self._b[2], self._b[3])
        return v, dv, b, db

    @property
    def packed(self) -> list[float]:
        """The numbers :func:`changing_at` reads (9): speed and its change, direction (rad) and its, vertical."""
        return [*self._v, *self._b, self.vertical]

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """(V cos beta, V sin beta, v_down), m/s, inertial NED; independent of position."""
        vx, vy, vz, _, _, _ = changing_at(self.packed, 0, float(t))
        return (vx, vy, vz)

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(dv/dt, 0)``: dv/dt = (V' cos b - V b' sin b, V' sin b + V b' cos b, 0) m/s^2."""
        _, _, _, ax, ay, az = changing_at(self.packed, 0, float(t))
        return (ax, ay, az), _ZERO33

    def describe(self) -> dict:
        """The settings and realisation facts a summary.json shows."""
        return {
            "kind": "changes",
            "speed": self.speed,
            "direction": self.direction,
            "speed_target": self.speed_change[0],
            "speed_rate": self.speed_change[1],
            "speed_time": self.speed_change[2],
            "direction_target": self.direction_change[0],
            "direction_rate": self.direction_change[1],
            "direction_time": self.direction_change[2],
            "vertical": self.vertical,
        }
