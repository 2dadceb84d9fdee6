"""What a vehicle can actuate, from where its thrusters are (Figures 5 and 6).

A thruster at ``r`` (body axes, m, from the body origin O of the vehicle's
model) pushing along the unit vector ``d`` gives a force ``d`` and a moment
``r x d`` per unit thrust: one column ``[d; r x d]`` of the thrust
configuration matrix B (6 x n), so thrusts ``f`` (N, shape (n,)) give the
generalized force ``tau = B f`` (N, N m; body axes, moments about O). A
velocity DOF is actuated when its coordinate direction lies in the column
space of B.

Each thruster may have force limits (``min_thrust <= f <= max_thrust``) and a
first-order lag ``T f_dot = f_cmd - f``; :func:`thrust_limits` and
:func:`time_constants` collect them for a set, in the order of B's columns.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvtrack.errors import ConfigError
from auvtrack.kinematics.actuation import VELOCITY_NAMES
from auvtrack.rules import OFFSET, SHORTEST_LAG, THRUST, number, vector, within_norm

__all__ = ["Thruster", "PRESETS", "configuration_matrix", "thrust_limits", "time_constants", "ThrustAnalysis",
           "analyse"]


@dataclass(frozen=True)
class Thruster:
    """One fixed thruster.

    Attributes
    ----------
    position : (float, float, float)
        Where it acts, body axes, m, from the body origin O.
    direction : (float, float, float)
        Direction of positive thrust, body axes (normalised on use; not zero).
    max_thrust : float or None
        Largest thrust along ``direction``, N, > 0; None: unlimited. The
        kinematic model does not use it.
    min_thrust : float or None
        Smallest (most negative: reverse) thrust, N, below ``max_thrust``;
        defaults to ``-max_thrust``. Given only together with ``max_thrust``.
    time_constant : float
        T of the first-order lag ``T f_dot = f_cmd - f``, s: 0 (the default:
        the thrust follows its command at once) or within 1 ms and 100 s.

    Raises
    ------
    ConfigError
        Naming the argument (``"max_thrust"``, ...) when a value is invalid.
    """

    position: tuple[float, ...]
    direction: tuple[float, ...]
    max_thrust: float | None = None
    min_thrust: float | None = None
    time_constant: float = 0.0

    def __post_init__(self):
        for name in ("position", "direction"):
            value = getattr(self, name)
            if not (hasattr(value, "__len__") and len(value) == 3) or isinstance(value, (str, bytes)):
                raise ConfigError(name, f"expected 3 finite numbers, got {value!r}")
            object.__setattr__(self, name, vector(value, 3, name))
        within_norm(self.position, "position", OFFSET)  # on the vehicle
        if not any(self.direction):
            raise ConfigError("direction", "must not be the zero vector")
        if self.max_thrust is None:
            if self.min_thrust is not None:
                raise ConfigError("min_thrust", "needs max_thrust too")
        else:
            upper = number(self.max_thrust, "max_thrust", positive=True)
            lower = -upper if self.min_thrust is None else number(self.min_thrust, "min_thrust")
            if not lower < upper:
                raise ConfigError("min_thrust", f"must be finite and below max_thrust ({upper:g} N), "
                                  f"got {self.min_thrust!r}")
            if lower > 0:  # the allocation could then never leave tau at zero: a thruster that cannot stop
                raise ConfigError("min_thrust", f"must be at most 0 N (a thruster that cannot stop pushes for ever; "
                                  f"0 for one that cannot reverse), got {lower:g}")
            for name, value in (("max_thrust", upper), ("min_thrust", lower)):
                if abs(value) > THRUST.high:
                    raise ConfigError(name, f"{value:g} N is beyond +-{THRUST.high:g} N: {THRUST.why}")
            object.__setattr__(self, "max_thrust", upper)
            object.__setattr__(self, "min_thrust", lower)
        lag = number(self.time_constant, "time_constant", minimum=0.0)
        if lag > MAX_TIME_CONSTANT:
            raise ConfigError("time_constant", f"{lag:g} s is no thruster's lag (at most {MAX_TIME_CONSTANT:g} s: "
                              "an electric thruster reaches its thrust in about 0.1 s, a ship's propulsion in "
                              "seconds to tens of seconds)")
        if 0 < lag < SHORTEST_LAG:
            raise ConfigError("time_constant", f"{lag:g} s is shorter than any thruster's lag ({SHORTEST_LAG:g} s "
                              "and more; an electric thruster takes about 0.1 s): give 0 for a thrust that follows "
                              "its command at once")
        object.__setattr__(self, "time_constant", lag)


#: Longest thruster lag accepted, s: a lag of minutes is no actuator (1e9 s was accepted: a thrust that
#: never follows its command); a ship's propulsion takes seconds to tens of seconds, an AUV's 0.05-0.2 s.
MAX_TIME_CONSTANT = 100.0

_AFT, _ARM = -0.6, 0.15
_MAX, _MIN = 25.0, -20.0
#: The lecture's vehicles, on the REMUS 100 hull (1.6 m long, 0.19 m across; O at its centre CO).
#: Figure 5: two thrusters left and right pointing backwards (P1 port, P2 starboard), two on top and
#: bottom pointing backwards (P3 top, P4 bottom), all four 0.6 m aft of O on struts 0.15 m from the
#: axis (5.5 cm beyond the hull's largest radius), and two left and right pointing down (P5 port, P6
#: starboard) at O, 0.15 m out. Figure 6: P1 to P4 only. "Pointing backwards" is the wash: the thrust
#: is forward (+x). Limits 25 N ahead and 20 N astern (propellers are weaker in reverse): four give
#: 100 N, about the REMUS 100's own 105 N at rest (dynamics.md).
PRESETS = {
    "six-thruster": (
        Thruster((_AFT, -_ARM, 0.0), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, _ARM, 0.0), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, 0.0, -_ARM), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, 0.0, _ARM), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((0.0, -_ARM, 0.0), (0.0, 0.0, 1.0), _MAX, _MIN),
        Thruster((0.0, _ARM, 0.0), (0.0, 0.0, 1.0), _MAX, _MIN),
    ),
    "four-thruster": (
        Thruster((_AFT, -_ARM, 0.0), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, _ARM, 0.0), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, 0.0, -_ARM), (1.0, 0.0, 0.0), _MAX, _MIN),
        Thruster((_AFT, 0.0, _ARM), (1.0, 0.0, 0.0), _MAX, _MIN),
    ),
}


def configuration_matrix(thrusters) -> NDArray:
    """Thrust configuration matrix B, shape (6, n): columns ``[d; r x d]`` with ``|d| = 1``.

    ``B @ f`` is the generalized force (X, Y, Z, K, M, N) of thrusts ``f`` (N),
    body axes, moments about O.
    """
    cols = []
    for th in thrusters:
        d = np.asarray(th.direction, dtype=float)
        d = d / np.linalg.norm(d)
        cols.append(np.concatenate([d, np.cross(np.asarray(th.position, dtype=float), d)]))
    return np.array(cols).T.reshape(6, len(cols))


def thrust_limits(thrusters) -> tuple[NDArray, NDArray]:
    """Lower and upper thrust limits, N, each shape (n,); -inf and inf where a thruster has none."""
    lower = [-np.inf if th.max_thrust is None else th.min_thrust for th in thrusters]
    upper = [np.inf if th.max_thrust is None else th.max_thrust for th in thrusters]
    return np.array(lower, dtype=float), np.array(upper, dtype=float)


def time_constants(thrusters) -> NDArray:
    """First-order time constants T, s, shape (n,); 0 where the thrust follows its command at once."""
    return np.array([th.time_constant for th in thrusters], dtype=float)


@dataclass(frozen=True)
class ThrustAnalysis:
    """Which velocity DOFs a set of thrusters actuates.

    Attributes
    ----------
    matrix : ndarray, shape (6, n)
        B.
    rank : int
    ha : tuple of 6 bool
        Coordinate directions (u v w p q r) in the column space of B.
    coupled : bool
        The column space holds more than those coordinate directions: some
        thrust moves a combination of DOFs that no coordinate subset describes.
    """

    matrix: NDArray
    rank: int
    ha: tuple[bool, ...]
    coupled: bool
    preset: str | None = None

    @property
    def actuated_names(self) -> list[str]:
        return [n for n, a in zip(VELOCITY_NAMES, self.ha) if a]

    def describe(self) -> str:
        b = np.array2string(self.matrix + 0.0, precision=3, suppress_small=True).replace("\n", "\n    ")
        missing = [n for n, a in zip(VELOCITY_NAMES, self.ha) if not a]
        lines = [f"thrusters: preset {self.preset!r}"] if self.preset else []
        lines += [
            f"thrust configuration matrix B (6 x {self.matrix.shape[1]}), rows u v w p q r, rank {self.rank}:",
            f"B = {b}",
            f"actuated (coordinate directions in the range of B): {', '.join(self.actuated_names) or 'none'}",
            f"not actuated: {', '.join(missing) or 'none'}",
        ]
        if self.preset == "six-thruster":
            lines.append(
                "note: the lecture's Exercise 1 treats this AUV (Figure 5) as fully actuated, ha = u v w p q r: "
                "an ideal assumption; with these thrusters nothing pushes sideways, so v is not actuated"
            )
        if self.coupled:
            lines.append(
                f"coupled: B has rank {self.rank} but only {sum(self.ha)} coordinate directions lie in its range; "
                "the rest of its range moves DOFs together and is not used by the kinematic law"
            )
        return "\n".join(lines)


def analyse(thrusters, tol: float = 1e-9) -> ThrustAnalysis:
    """Rank of B and the coordinate DOFs in its range."""
    b = configuration_matrix(thrusters)
    rank = int(np.linalg.matrix_rank(b, tol=tol)) if b.size else 0
    ha = []
    for i in range(6):
        e = np.zeros((6, 1))
        e[i] = 1.0
        ha.append(b.size > 0 and int(np.linalg.matrix_rank(np.hstack([b, e]), tol=tol)) == rank)
    return ThrustAnalysis(b, rank, tuple(ha), rank > sum(ha))
