"""The water a vehicle meets at its own position: a field that varies in space (and time) as the plants' current.

A depth profile or waves (:mod:`auvtrack.ocean.profile`, :mod:`auvtrack.ocean.waves`) cannot be a
current of time alone (:class:`~auvtrack.ocean.in_time.InTime`): the vehicle meets the water where it
is. :class:`WaterAtVehicle` gives the plants and the laws the field at a position and its rate along
the vehicle's motion (Fossen 2021, sec. 10.3)::

    v_c      = v_w(t, p)                                        inertial NED, m/s
    dv_c/dt  = dv_w/dt (t, p) + (dv_w/dp)(t, p) p'             local plus convective, m/s^2

**Where the water is evaluated.** At O, the origin of the body axes (the first three states of every
plant, the point whose pose the plants integrate), by the plant *and* by the law: the kinematic law
reads the water at the pose it is given (O, not the control point E), and the velocity stage gives the
compiled dynamic law that velocity and its rate along O's motion (``p' = J1 nu_r + v_c`` for the
thruster vehicles, ``J1 nu`` for the REMUS 100). With ``controller.water = "true"`` the law therefore
feeds forward exactly the water the plant drifts in, rate included, and E's error still reaches the
integrator's floor. For a body much smaller than the wavelength (REMUS 100: 1.6 m; an 8 s wave is 100 m
long) the water's velocity and acceleration at O stand for the whole body: the long-wave approximation,
in which the Froude-Krylov and added-mass loads enter through M_A and the rate of nu_c.

**Above the surface.** With waves the sea surface is defined (mean surface z = 0): a plant or law asking
for the water at z < 0 stops the run (:class:`~auvtrack.errors.SimulationFailed`, naming the time and
depth); the scenario readers refuse a start above it before the run. :meth:`WaterAtVehicle.sample`
(the columns of a run) never refuses: above z = 0 it reports the surface's water (the decay capped at 1).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from auvtrack.errors import SimulationFailed
from auvtrack.ocean.field import Mat3, Sum, Vec3, WaterField
from auvtrack.ocean.waves import SeaState

__all__ = ["WaterAtVehicle", "rate_along", "water_at", "sea_of", "ocean_columns", "is_ocean", "ocean_signals",
           "known_water", "check_below_surface", "WATER_KNOWLEDGE"]


def _evaluate(field: Any, t: float, p: Sequence[float]) -> tuple[Vec3, Vec3, Mat3]:
    """Velocity, local rate and Jacobian of ``field`` at (t, p), each part evaluated once."""
    if isinstance(field, Sum):
        v = [0.0, 0.0, 0.0]
        r = [0.0, 0.0, 0.0]
        j = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        for part in field.parts:
            pv, pr, pj = _evaluate(part, t, p)
            for i in range(3):
                v[i] += pv[i]
                r[i] += pr[i]
                for k in range(3):
                    j[i][k] += pj[i][k]
        return (v[0], v[1], v[2]), (r[0], r[1], r[2]), (
            (j[0][0], j[0][1], j[0][2]), (j[1][0], j[1][1], j[1][2]), (j[2][0], j[2][1], j[2][2]))
    if isinstance(field, SeaState):
        return field.evaluate(t, p)
    rate, jac = field.gradient(t, p)
    return field.velocity(t, p), rate, jac


def rate_along(r: Vec3, j: Mat3, a: float, b: float, c: float) -> Vec3:
    """``r + j (a, b, c)``: the local rate plus the convective one at the velocity (a, b, c), m/s^2."""
    return (r[0] + j[0][0] * a + j[0][1] * b + j[0][2] * c,
            r[1] + j[1][0] * a + j[1][1] * b + j[1][2] * c,
            r[2] + j[2][0] * a + j[2][1] * b + j[2][2] * c)


def _seas(field: Any) -> list[SeaState]:
    if isinstance(field, SeaState):
        return [field]
    if isinstance(field, Sum):
        return [s for part in field.parts for s in _seas(part)]
    return []


class WaterAtVehicle:
    """A water field as the current the plants and the laws read at the vehicle's position.

    Parameters
    ----------
    field : WaterField
        The water's velocity v_w(t, p), inertial NED, m/s (a profile, waves, a sum with either).
    start : sequence of 3 float
        Where :meth:`__call__` and :meth:`rate` evaluate it (m, NED): the vehicle's initial position,
        for the checks that ask a current for its value at a time alone (finite over the run).
    key : str
        The dotted key of the table it was read from, for messages.

    Attributes
    ----------
    sea : SeaState or None
        The waves in the field (the first, if several), for the elevation and the pictures.
    """

    #: The plants and laws test for this: evaluate at the vehicle's position, rate along its motion.
    varies_in_space = True

    def __init__(self, field: WaterField, start: Sequence[float] = (0.0, 0.0, 0.0), key: str = "current"):
        self.field = field
        self.start = (float(start[0]), float(start[1]), float(start[2]))
        self.key = key
        seas = _seas(field)
        self.sea: SeaState | None = seas[0] if seas else None
        self._seas = tuple(seas)

    # ------------------------------------------------------------ what the plants and laws read
    def _surface(self, t: float, p: Sequence[float]) -> None:
        if self._seas and p[2] < 0.0:
            raise SimulationFailed(f"the vehicle left the water at t = {t:.6g} s: O is {-p[2]:.3g} m above the "
                                   "mean sea surface (z < 0 in NED) in a run with waves; the wave model holds "
                                   "only below it (keep the vehicle deeper)")

    def at(self, t: float, p: Sequence[float]) -> Vec3:
        """The water's velocity at time t (s) and position p (m, NED of O), m/s, inertial NED.

        Raises
        ------
        SimulationFailed
            With waves, at z < 0 (above the mean surface).
        """
        self._surface(t, p)
        return self.field.velocity(t, p)

    def along(self, t: float, p: Sequence[float], p_dot: Sequence[float]) -> tuple[Vec3, Vec3]:
        """``(v_c, dv_c/dt)`` at (t, p) for a vehicle moving at ``p_dot`` (m/s, inertial NED over ground).

        ``dv_c/dt = dv_w/dt + (dv_w/dp) p_dot`` (m/s^2): the rate the vehicle meets.
        """
        self._surface(t, p)
        v, r, j = _evaluate(self.field, t, p)
        return v, rate_along(r, j, float(p_dot[0]), float(p_dot[1]), float(p_dot[2]))

    def along_relative(self, t: float, p: Sequence[float], g: Sequence[float]) -> tuple[Vec3, Vec3]:
        """:meth:`along` for a vehicle moving at ``g`` (m/s, inertial NED) relative to the water:
        ``p_dot = g + v_c`` (the water evaluated once)."""
        self._surface(t, p)
        v, r, j = _evaluate(self.field, t, p)
        return v, rate_along(r, j, float(g[0]) + v[0], float(g[1]) + v[1], float(g[2]) + v[2])

    def sample(self, t: float, p: Sequence[float]) -> Vec3:
        """The water's velocity at (t, p) without the surface check (the columns of a run), m/s."""
        return self.field.velocity(t, p)

    def elevation(self, t: float, x: float, y: float) -> float:
        """The waves' elevation above (x, y) at t, m (positive up; 0 without waves)."""
        return float(sum(s.elevation(t, x, y) for s in self._seas))

    # ------------------------------------------------------------ the Current protocol (at the start)
    def __call__(self, t: Any) -> tuple:
        """The water at :attr:`start` at ``t`` (float, or an array (n,) giving three arrays), m/s."""
        if isinstance(t, (float, int)):
            return self.field.velocity(float(t), self.start)
        times = np.asarray(t, dtype=float)
        v = np.array([self.field.velocity(float(s), self.start) for s in times.ravel()]).reshape(times.shape + (3,))
        return v[..., 0], v[..., 1], v[..., 2]

    def rate(self, t: float) -> tuple[float, float, float]:
        """The local time derivative at :attr:`start`, m/s^2 (the rate along a motion: :meth:`along`)."""
        return tuple(self.field.gradient(float(t), self.start)[0])  # type: ignore[return-value]

    def describe(self) -> Any:
        """The field as a summary shows it."""
        return self.field.describe()

    @property
    def mean(self) -> WaterField | None:
        """The field without its random and wave parts (what ``controller.water = "mean"`` knows), or None."""
        return self.field.mean


def water_at(current: Any, t: float, p: Sequence[float]) -> tuple:
    """The current's velocity at time t and position p (m/s, NED): ``current.at(t, p)`` if it varies in space,
    else ``current(t)``."""
    at = getattr(current, "at", None)
    return at(t, p) if at is not None else current(t)


def sea_of(current: Any) -> SeaState | None:
    """The waves of a current (None for a current without them)."""
    return getattr(current, "sea", None)


def ocean_columns(current: Any, t: np.ndarray, states: np.ndarray) -> dict[str, np.ndarray]:
    """``vc_n, vc_e, vc_d`` (the water at O, m/s, NED) and, with waves, ``eta_w`` (m) at samples.

    Parameters
    ----------
    current : WaterAtVehicle or InTime
        The run's water (an ocean of :mod:`auvtrack.ocean`).
    t : ndarray, shape (n,)
        Times, s.
    states : ndarray, shape (n, >= 3)
        States whose first three entries are the position of O, m, NED.
    """
    sample = getattr(current, "sample", None)
    vc = np.empty((len(t), 3))
    for k, (tk, xk) in enumerate(zip(np.asarray(t, dtype=float).tolist(), np.asarray(states)[:, :3].tolist())):
        vc[k] = sample(tk, xk) if sample is not None else current(tk)
    data = {name: vc[:, i] for i, name in enumerate(("vc_n", "vc_e", "vc_d"))}
    if sea_of(current) is not None:
        data["eta_w"] = np.array([current.elevation(tk, xk[0], xk[1]) for tk, xk in
                                  zip(np.asarray(t, dtype=float).tolist(), np.asarray(states)[:, :3].tolist())])
    return data


def is_ocean(current: Any) -> bool:
    """True for a current of :mod:`auvtrack.ocean`'s kinds (the runs that write the ``vc_*`` columns)."""
    from auvtrack.ocean.in_time import InTime

    return isinstance(current, (WaterAtVehicle, InTime))


def ocean_signals(current: Any) -> tuple:
    """The :data:`~auvtrack.signals.OCEAN_SIGNALS` a run in ``current`` writes (none for today's currents)."""
    from auvtrack.signals import OCEAN_SIGNALS

    if not is_ocean(current):
        return ()
    return OCEAN_SIGNALS if sea_of(current) is not None else OCEAN_SIGNALS[:3]


#: Values of ``controller.water``: what the law's feedforward knows of the water.
WATER_KNOWLEDGE = ("true", "mean", "none")


def known_water(current: Any, water: str = "true") -> Any:
    """The current the law's feedforward uses when told ``controller.water = water``.

    ``"true"``: the plant's own current (the same object: the feedforward is exact); ``"mean"``: the field
    without its random and wave parts (a profile stays, a Gauss-Markov process becomes its mean, waves
    drop out; today's constant and expression currents are their own mean); ``"none"``: still water.
    """
    from auvtrack.ocean.currents import ConstantCurrent, ExpressionCurrent
    from auvtrack.ocean.in_time import InTime

    if water == "true" or (water == "mean" and isinstance(current, (ConstantCurrent, ExpressionCurrent))):
        return current
    if water == "none":
        return ConstantCurrent()
    mean = getattr(current, "mean", None)
    if mean is None:
        return ConstantCurrent()
    if isinstance(current, WaterAtVehicle):
        return WaterAtVehicle(mean, current.start, current.key)
    return InTime(mean)


def check_below_surface(current: Any, z: float, key: str, what: str) -> None:
    """Refuse (naming ``key``) a depth z (m, NED) above the mean sea surface in a run with waves.

    Raises
    ------
    ConfigError
        With waves and z < 0.
    """
    from auvtrack.errors import ConfigError

    if sea_of(current) is not None and z < 0.0:
        raise ConfigError(key, f"{what} at z = {z:g} m, {-z:g} m above the sea surface (z < 0 in NED), in a run "
                          "with waves; the wave model holds only in the water: put it below z = 0")
