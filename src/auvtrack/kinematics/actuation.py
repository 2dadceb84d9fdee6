"""Selection masks ha, hu, he and the reduced matrices Sh, Shu (eq. 11-12, 35).

A mask is six booleans, one per degree of freedom:

* velocities of the CG (``ha``, ``hu``): ``u v w p q r``, body axes;
* outputs of the control point E (``he``): ``x y z phi theta psi``, inertial.

``Sh = S[he, ha]`` and ``Shu = S[he, hu]`` are the rows of S(r_E) for the
controlled outputs and its columns for the actuated (unactuated) velocities.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import InitVar, dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.kinematics.rotations import point_velocity_matrix
from auvtrack.rules import OFFSET, check_magnitudes, is_number, within_norm

__all__ = ["VELOCITY_NAMES", "OUTPUT_NAMES", "Actuation", "parse_mask"]

VELOCITY_NAMES = ("u", "v", "w", "p", "q", "r")
OUTPUT_NAMES = ("x", "y", "z", "phi", "theta", "psi")


def parse_mask(value, names: Sequence[str], key: str) -> tuple[bool, ...]:
    """Turn a list of DOF names, or six 0/1 flags as in the lecture, into a mask.

    Parameters
    ----------
    value : sequence of str or sequence of 6 ints/bools
        ``["u", "q", "r"]`` or ``[1, 0, 0, 0, 1, 1]``.
    names : sequence of str
        The six valid names, in order.
    key : str
        Setting name used in error messages.

    Returns
    -------
    tuple of 6 bool
    """
    if isinstance(value, str):
        value = value.replace(",", " ").split()
    if not isinstance(value, (list, tuple)):
        raise ConfigError(key, f"expected names from {' '.join(names)} or six 0/1 flags, got {value!r}")
    values = list(value)
    if values and all(isinstance(v, str) for v in values):
        unknown = [v for v in values if v not in names]
        if unknown:
            raise ConfigError(
                key, f"unknown degree of freedom {unknown[0]!r} (valid: {', '.join(names)})"
            )
        dup = sorted({v for v in values if values.count(v) > 1})
        if dup:
            raise ConfigError(key, f"{dup[0]!r} is listed twice")
        return tuple(n in values for n in names)
    if len(values) == 6 and all(isinstance(v, (int, bool)) and v in (0, 1) for v in values):
        return tuple(bool(v) for v in values)
    raise ConfigError(
        key, f"expected names from {' '.join(names)} or six 0/1 flags, got {value!r}"
    )


def _flags(mask, key: str, names: Sequence[str]) -> tuple[bool, ...]:
    """Six booleans (True/False, 1/0) from a mask given in Python, or a ConfigError naming ``key``."""
    try:
        items = list(mask)
    except TypeError:
        items = []
    ok = len(items) == 6 and all(isinstance(b, (bool, np.bool_)) or (is_number(b) and b in (0, 1)) for b in items)
    if not ok:
        raise ConfigError(key, f"expected 6 flags (True/False or 1/0) for {' '.join(names)}, got {mask!r}")
    return tuple(bool(b) for b in items)


def _names(mask: Sequence[bool], names: Sequence[str]) -> str:
    chosen = [n for n, m in zip(names, mask) if m]
    return ", ".join(chosen) if chosen else "nothing"


@dataclass(frozen=True)
class Actuation:
    """Which CG velocities are actuated and which outputs of E are controlled.

    Parameters
    ----------
    ha : tuple of 6 bool
        Actuated velocities (u, v, w, p, q, r) of the CG.
    he : tuple of 6 bool
        Controlled outputs (x, y, z, phi, theta, psi) of E.
    control_point : array_like, shape (3,)
        Position r_E = (ex, ey, ez) of E in body axes, m.
    validate : bool, optional
        Check realizability on construction (default); False only to analyse
        a vehicle that may not be realizable (``auvtrack check``).

    Raises
    ------
    NotRealizableError
        If the counts differ or Sh is singular: the lecture's realizability
        condition (the remark after eq. 37).
    """

    ha: tuple[bool, ...]
    he: tuple[bool, ...]
    control_point: tuple[float, ...] = (0.0, 0.0, 0.0)
    validate: InitVar[bool] = True
    s: NDArray = field(init=False, repr=False, compare=False)

    def __post_init__(self, validate: bool = True):
        try:
            r = np.asarray(self.control_point, dtype=float)
        except (TypeError, ValueError):
            r = np.array([np.nan])
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise ConfigError("vehicle.control_point", f"expected 3 finite numbers, got {self.control_point!r}")
        check_magnitudes("vehicle.control_point", r)  # the reader's rule (1e300 overflowed the norm below)
        within_norm(r.tolist(), "vehicle.control_point", OFFSET)  # E: a point of the vehicle (eq. 37's r_E)
        object.__setattr__(self, "control_point", tuple(float(c) for c in r))
        object.__setattr__(self, "ha", _flags(self.ha, "vehicle.actuated", VELOCITY_NAMES))
        object.__setattr__(self, "he", _flags(self.he, "vehicle.controlled", OUTPUT_NAMES))
        object.__setattr__(self, "s", point_velocity_matrix(r))
        if validate:
            self.check()

    @classmethod
    def from_names(
        cls,
        actuated: Sequence[str] | Sequence[int],
        controlled: Sequence[str] | Sequence[int],
        control_point: ArrayLike = (0.0, 0.0, 0.0),
    ) -> Actuation:
        """Build from DOF names, e.g. ``from_names("u q r", "x y z", (0.5, 0, 0))``."""
        ha = parse_mask(actuated, VELOCITY_NAMES, "vehicle.actuated")
        he = parse_mask(controlled, OUTPUT_NAMES, "vehicle.controlled")
        return cls(ha, he, tuple(np.asarray(control_point, dtype=float).tolist()))

    # -- index views -------------------------------------------------------
    @property
    def hu(self) -> tuple[bool, ...]:
        """Unactuated velocities: the negation of ha."""
        return tuple(not a for a in self.ha)

    @property
    def actuated(self) -> tuple[int, ...]:
        """Indices of ha (MATLAB's ``find(ha)`` minus one)."""
        return tuple(i for i, a in enumerate(self.ha) if a)

    @property
    def unactuated(self) -> tuple[int, ...]:
        return tuple(i for i, a in enumerate(self.hu) if a)

    @property
    def controlled(self) -> tuple[int, ...]:
        return tuple(i for i, e in enumerate(self.he) if e)

    @property
    def actuated_names(self) -> str:
        return _names(self.ha, VELOCITY_NAMES)

    @property
    def unactuated_names(self) -> str:
        return _names(self.hu, VELOCITY_NAMES)

    @property
    def controlled_names(self) -> str:
        return _names(self.he, OUTPUT_NAMES)

    @property
    def sh(self) -> NDArray:
        """``Sh = S[he, ha]``, shape (k, k) (eq. 35)."""
        return self.s[np.ix_(self.controlled, self.actuated)]

    @property
    def shu(self) -> NDArray:
        """``Shu = S[he, hu]``, shape (k, 6 - k) (eq. 35)."""
        return self.s[np.ix_(self.controlled, self.unactuated)]

    @property
    def block_complete(self) -> bool:
        """True when he takes the position block and the angle block whole or not at all.

        Then ``J[he, :]`` has no entries outside the columns he, and eq. (37)
        with the reduced ``J[he, he]`` is exact at every attitude.
        """
        return all(len(set(self.he[b : b + 3])) == 1 for b in (0, 3))

    def check(self) -> None:
        """Raise NotRealizableError unless counts match and Sh is invertible."""
        na, ne = len(self.actuated), len(self.controlled)
        if ne == 0:
            raise NotRealizableError("vehicle.controlled", "no output of E is controlled")
        if na != ne:
            raise NotRealizableError(
                "vehicle",
                f"not realizable: {na} actuated velocities ({self.actuated_names}) but "
                f"{ne} controlled outputs ({self.controlled_names}); the counts must be equal",
            )
        sh = self.sh
        rank = int(np.linalg.matrix_rank(sh))
        if rank < ne:
            det = float(np.linalg.det(sh))
            where = " when E is at the CG" if not any(self.control_point) else ""
            raise NotRealizableError(
                "vehicle",
                f"not realizable: {self.controlled_names} of E cannot be controlled with "
                f"{self.actuated_names}{where}: Sh is singular (det = {det:.3g}, rank {rank} of {ne})",
            )

    def verdict(self) -> str:
        """``"realizable: ..."`` or the reason it is not, in one line."""
        try:
            self.check()
        except NotRealizableError as exc:
            return exc.message
        return (f"realizable: {self.controlled_names} of E can be controlled with {self.actuated_names} "
                f"(det Sh = {np.linalg.det(self.sh):.6g})")

    def describe(self) -> str:
        """A few lines for humans: masks, Sh, its determinant and condition number."""
        sh = self.sh
        lines = [
            f"ha (actuated)   = {list(map(int, self.ha))}  {self.actuated_names}",
            f"hu (unactuated) = {list(map(int, self.hu))}  {self.unactuated_names}",
            f"he (controlled) = {list(map(int, self.he))}  {self.controlled_names} of E",
            f"r_E = {list(self.control_point)} m (body axes)",
        ]
        if sh.size:
            lines += [
                "Sh = S[he, ha] = "
                + np.array2string(sh + 0.0, precision=4, suppress_small=True).replace("\n", "\n                 "),
            ]
            if sh.shape[0] == sh.shape[1]:
                lines.append(f"det Sh = {np.linalg.det(sh) + 0.0:.6g}, cond Sh = {np.linalg.cond(sh):.6g}")
        return "\n".join(lines)
