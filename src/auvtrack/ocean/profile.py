"""A current that varies with depth: a table of velocities against z, interpolated smoothly.

The water's velocity v_w(z) (inertial NED, m/s) is given at depths z_0 < z_1 < ... < z_{n-1} (m,
positive down, the surface at 0) and interpolated per component with SciPy's
:class:`~scipy.interpolate.PchipInterpolator` (Fritsch-Carlson monotone cubic Hermite: C1, shape
preserving, no overshoot, exact at the nodes). Beyond the first and last depth the velocity is held
at the end value (derivative zero). It is steady and uniform horizontally, so the only non-zero entry
of the gradient is the column d v / d z; the vehicle meets (dv/dz) z' (Fossen 2021, sec. 10.3: the
current rate along the motion).

Note on the ends: plain PCHIP has a non-zero slope at its end nodes, so with the constant extension
dv/dz jumps there (the velocity stays continuous). ``ends = "flat"`` sets the end slopes to zero
(a cubic Hermite spline with PCHIP's interior slopes; zero end slopes keep the Fritsch-Carlson
monotonicity conditions), which makes the field C1 at the end nodes too, at the cost of a slightly
different shape in the first and last intervals (a two-node table becomes a smooth step instead of
a straight line).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from auvtrack.errors import ConfigError
from auvtrack.ocean._ppoly import PiecewiseCubic
from auvtrack.ocean.currents import check_sea_speed
from auvtrack.ocean.field import Mat3, Vec3
from auvtrack.rules import check_magnitude
from auvtrack.scenario.inputs import read_text

__all__ = ["DepthProfile", "read_profile_csv"]

_COLUMNS = ("z", "vx", "vy", "vz")
#: A profile is a few hundred depths (a CTD cast, an ADCP profile); 10 MB is some 200,000 rows.
MAX_PROFILE_BYTES = 10_000_000


def read_profile_csv(path: str | Path, key: str = "current.file") -> tuple[np.ndarray, np.ndarray]:
    """Depths (n,) and velocities (n, 3) from a CSV file of columns ``z, vx, vy, vz``.

    An optional first line naming the columns (``z,vx,vy,vz``) is skipped, as are blank lines and
    lines starting with ``#``. Units: m (z, positive down) and m/s (inertial NED).

    Raises
    ------
    ConfigError
        Naming ``key`` and the file: missing or unreadable, a row without 4 entries, an entry that
        is not a number (with its line), or no rows.
    """
    p = Path(path)
    if not p.exists():
        raise ConfigError(key, f"the profile file {str(p)!r} does not exist")
    try:  # a regular file of at most MAX_PROFILE_BYTES: never a FIFO (it would block) or a device (/dev/zero)
        text = read_text(p, MAX_PROFILE_BYTES, what="it")
    except ConfigError as exc:
        raise ConfigError(key, f"the profile file {str(p)!r}: {exc.message}") from None
    rows: list[list[float]] = []
    for lineno, row in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [c.strip() for c in row]
        if not cells or all(c == "" for c in cells) or cells[0].startswith("#"):
            continue
        if not rows and tuple(c.lower() for c in cells) == _COLUMNS:
            continue
        if len(cells) != 4:
            raise ConfigError(key, f"{str(p)!r} line {lineno}: expected 4 columns (z, vx, vy, vz), got {len(cells)}")
        values = []
        for name, cell in zip(_COLUMNS, cells):
            try:
                values.append(float(cell))
            except ValueError:
                raise ConfigError(key, f"{str(p)!r} line {lineno}: {name} = {cell!r} is not a number") from None
        rows.append(values)
    if not rows:
        raise ConfigError(key, f"the profile file {str(p)!r} has no rows of z, vx, vy, vz")
    table = np.array(rows, dtype=float)
    return table[:, 0], table[:, 1:]


class DepthProfile:
    """Water velocity against depth, PCHIP-interpolated per component, held beyond the ends.

    Parameters
    ----------
    depths : sequence of float, shape (n,), optional
        z of the nodes, m (positive down), strictly increasing, finite. n = 1 gives a constant.
    velocities : sequence, shape (n, 3), optional
        (vx, vy, vz) at each node, m/s, inertial NED, finite.
    file : str or Path, optional
        A CSV file of columns z, vx, vy, vz instead of ``depths`` and ``velocities``.
    ends : {"pchip", "flat"}
        End slopes: PCHIP's own (default) or zero (C1 at the end nodes too); see the module notes.
    key : str
        Prefix of the keys named in messages (``"current"`` gives ``current.depths``...).

    Raises
    ------
    ConfigError
        ``<key>.depths``: not numbers, NaN or infinite, not strictly increasing, empty;
        ``<key>.velocities``: not (n, 3), not finite, a length different from the depths';
        ``<key>.file``: see :func:`read_profile_csv`, plus the table checks naming the file;
        ``<key>``: both or neither of a table and a file; ``<key>.ends``: unknown.
    """

    def __init__(
        self,
        depths: Sequence[float] | None = None,
        velocities: Sequence[Sequence[float]] | None = None,
        *,
        file: str | Path | None = None,
        ends: str = "pchip",
        key: str = "current",
    ):
        self.key = key
        self.file = None if file is None else str(file)
        if ends not in ("pchip", "flat"):
            raise ConfigError(f"{key}.ends", f"expected 'pchip' or 'flat', got {ends!r}")
        self.ends = ends
        if file is not None:
            if depths is not None or velocities is not None:
                raise ConfigError(key, "give either depths and velocities or a file, not both")
            z, v = read_profile_csv(file, f"{key}.file")
            where = f" in {str(file)!r}"
            zkey = vkey = f"{key}.file"
        else:
            if depths is None or velocities is None:
                raise ConfigError(key, "a profile needs depths and velocities (or a file)")
            z, v = self._arrays(depths, velocities)
            where = ""
            zkey, vkey = f"{key}.depths", f"{key}.velocities"
        self._check(z, v, zkey, vkey, where)
        self.depths = z
        self.velocities = v
        if z.shape[0] == 1:
            self._cubic = PiecewiseCubic([float(v[0, k]) for k in range(3)])
        else:
            pieces = []
            for k in range(3):
                pchip = PchipInterpolator(z, v[:, k], extrapolate=False)
                if ends == "flat":
                    slopes = pchip.derivative()(z)
                    slopes[0] = slopes[-1] = 0.0
                    pp = CubicHermiteSpline(z, v[:, k], slopes, extrapolate=False)
                else:
                    pp = pchip
                pieces.append((pp.x, pp.c, float(v[-1, k])))
            self._cubic = PiecewiseCubic(pieces)

    def _arrays(self, depths: Any, velocities: Any) -> tuple[np.ndarray, np.ndarray]:
        key = self.key
        try:
            z = np.asarray(depths, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError(f"{key}.depths", f"expected a list of numbers (m), got {depths!r}") from None
        if z.ndim != 1:
            raise ConfigError(f"{key}.depths", f"expected a flat list of numbers (m), got {depths!r}")
        if z.shape[0] == 0:
            raise ConfigError(f"{key}.depths", "a profile needs at least one depth")
        try:
            v = np.asarray(velocities, dtype=float)
        except (TypeError, ValueError):
            raise ConfigError(
                f"{key}.velocities", f"expected a list of [vx, vy, vz] (m/s) per depth, got {velocities!r}"
            ) from None
        if v.ndim != 2 or v.shape[1] != 3:
            raise ConfigError(
                f"{key}.velocities", f"expected a list of [vx, vy, vz] (m/s) per depth, got {velocities!r}"
            )
        return z, v

    @staticmethod
    def _check(z: np.ndarray, v: np.ndarray, zkey: str, vkey: str, where: str) -> None:
        if z.shape[0] == 0:
            raise ConfigError(zkey, f"a profile needs at least one depth{where}")
        bad = np.flatnonzero(~np.isfinite(z))
        if bad.size:
            raise ConfigError(zkey, f"depth {float(z[bad[0]])!r} (row {bad[0]}){where} is not a finite number")
        for row, depth in enumerate(z.tolist()):  # every number of a scenario within 1e9 (rules.check_magnitude)
            check_magnitude(f"{zkey}[{row}]" if not where else zkey, depth)
        if v.shape[0] != z.shape[0]:
            raise ConfigError(vkey, f"{v.shape[0]} velocities for {z.shape[0]} depths{where}: the lengths differ")
        rows, cols = np.nonzero(~np.isfinite(v))
        if rows.size:
            raise ConfigError(
                vkey, f"velocity {float(v[rows[0], cols[0]])!r} (row {rows[0]}, column {cols[0]}){where} is not finite"
            )
        for row, speed in enumerate(np.linalg.norm(v, axis=1).tolist()):  # the sea's speed, as every current kind
            check_sea_speed(speed, f"{vkey}[{row}]", where)
        steps = np.diff(z)
        if np.any(steps <= 0.0):
            i = int(np.flatnonzero(steps <= 0.0)[0])
            raise ConfigError(
                zkey, f"depths must be strictly increasing{where}: row {i + 1} ({z[i + 1]:g} m) follows {z[i]:g} m"
            )

    @property
    def mean(self) -> DepthProfile:
        """Itself: a profile is deterministic."""
        return self

    @property
    def cubic(self) -> PiecewiseCubic:
        """The three piecewise cubics of z (m) it evaluates (their ``packed`` numbers: what a kernel reads)."""
        return self._cubic

    def velocity(self, t: float, p: Sequence[float]) -> Vec3:
        """Water velocity at depth ``p[2]`` (m), m/s, inertial NED; independent of t, x, y."""
        return self._cubic(float(p[2]))[0]

    def gradient(self, t: float, p: Sequence[float]) -> tuple[Vec3, Mat3]:
        """``(0, J)`` with ``J[i][2] = d v_i / d z`` (1/s), the other entries zero."""
        s = self._cubic(float(p[2]))[1]
        return (0.0, 0.0, 0.0), ((0.0, 0.0, s[0]), (0.0, 0.0, s[1]), (0.0, 0.0, s[2]))

    def velocity_slope(self, z: float) -> tuple[Vec3, Vec3]:
        """``(v(z), dv/dz(z))`` at depth z (m): m/s and 1/s."""
        return self._cubic(float(z))

    def describe(self) -> dict:
        """The settings and the table a summary.json shows."""
        out: dict[str, Any] = {"kind": "profile", "interpolation": "pchip", "ends": self.ends}
        if self.file is not None:
            out["file"] = self.file
        out["depths"] = [float(x) for x in self.depths]
        out["velocities"] = [[float(c) for c in row] for row in self.velocities]
        return out
