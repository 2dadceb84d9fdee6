"""What a vehicle can actuate, from where its thrusters are (Figures 5 and 6).

A thruster at ``r`` (body axes, m) pushing along the unit vector ``d`` gives a
force ``d`` and a moment ``r x d`` per unit thrust: one column ``[d; r x d]`` of
the thrust configuration matrix B (6 x n). A velocity DOF is actuated when its
coordinate direction lies in the column space of B.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .actuation import VELOCITY_NAMES

__all__ = ["Thruster", "PRESETS", "configuration_matrix", "ThrustAnalysis", "analyse"]


@dataclass(frozen=True)
class Thruster:
    """One fixed thruster.

    Attributes
    ----------
    position : (float, float, float)
        Where it acts, body axes, m.
    direction : (float, float, float)
        Direction of its thrust, body axes (normalised on use).
    max_thrust : float or None
        N, informative (the kinematic model does not use it).
    """

    position: tuple[float, ...]
    direction: tuple[float, ...]
    max_thrust: float | None = None


_AFT, _BEAM, _HEIGHT = -0.6, 0.3, 0.3
#: The lecture's vehicles. Figure 5: two thrusters left and right pointing backwards (P1, P2), two on
#: top and bottom pointing backwards (P3, P4), two left and right pointing down (P5, P6).
#: Figure 6: P1 to P4 only.
PRESETS = {
    "six-thruster": (
        Thruster((_AFT, -_BEAM, 0.0), (1.0, 0.0, 0.0)),
        Thruster((_AFT, _BEAM, 0.0), (1.0, 0.0, 0.0)),
        Thruster((_AFT, 0.0, -_HEIGHT), (1.0, 0.0, 0.0)),
        Thruster((_AFT, 0.0, _HEIGHT), (1.0, 0.0, 0.0)),
        Thruster((0.0, -_BEAM, 0.0), (0.0, 0.0, 1.0)),
        Thruster((0.0, _BEAM, 0.0), (0.0, 0.0, 1.0)),
    ),
    "four-thruster": (
        Thruster((_AFT, -_BEAM, 0.0), (1.0, 0.0, 0.0)),
        Thruster((_AFT, _BEAM, 0.0), (1.0, 0.0, 0.0)),
        Thruster((_AFT, 0.0, -_HEIGHT), (1.0, 0.0, 0.0)),
        Thruster((_AFT, 0.0, _HEIGHT), (1.0, 0.0, 0.0)),
    ),
}


def configuration_matrix(thrusters) -> NDArray:
    """Thrust configuration matrix B, shape (6, n): columns ``[d; r x d]`` with ``|d| = 1``."""
    cols = []
    for th in thrusters:
        d = np.asarray(th.direction, dtype=float)
        d = d / np.linalg.norm(d)
        cols.append(np.concatenate([d, np.cross(np.asarray(th.position, dtype=float), d)]))
    return np.array(cols).T.reshape(6, len(cols))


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
