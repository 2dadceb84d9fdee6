"""The lecture program's ``ref_traj`` as printed: the spiral looked at from a point, with its printed derivatives.

Only for the ``lecture-program`` reproduction (errata, bugs 2-3); every other reference has exact derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from auvtrack.references.attitudes import LookAt
from auvtrack.references.base import Reference, _xp
from auvtrack.references.paths import Spiral

__all__ = ["LectureProgramSpiral"]


@dataclass(frozen=True)
class LectureProgramSpiral(Reference):
    """The lecture program's ``ref_traj`` exactly as printed (page 25), bugs included.

    Values are those of the spiral looking at ``pa`` with ``psi = wmin t``; the
    derivatives are the printed ones, which are wrong (errata, bugs 2 and 3):
    ``dxr = r cos(w t)`` and ``dyr = r sin(w t)`` miss the factor w, and
    ``dphir = 1 / (1 + phir^2)`` is not the derivative of phir. Only the
    ``lecture-program`` scenario uses it, to compare with MATLAB.
    """

    path: Spiral = Spiral()
    attitude: LookAt = LookAt()

    def __call__(self, t):
        m = _xp(t)
        sp = self.path
        w, r, (cx, cy, cz) = sp.omega, sp.radius, sp.center
        s, c = m.sin(w * t), m.cos(w * t)
        x, y, z = cx + r * s, cy - r * c, cz + sp.climb_rate * t
        ax, ay, az = self.attitude.point
        rho = m.sqrt((x - ax) ** 2 + (y - ay) ** 2)
        phi = m.atan2(rho, z - az) if m is math else np.arctan2(rho, z - az)
        zero = 0.0 * t
        eta = (x, y, z, phi, zero, w * t)
        deta = (r * c, r * s, sp.climb_rate + zero, 1.0 / (1.0 + phi * phi), zero, w + zero)
        return eta, deta

    def jet(self, t):
        """Values, the printed first derivatives and the exact derivatives of those (what a law would use)."""
        eta, deta = self(t)
        m = _xp(t)
        sp = self.path
        w, r = sp.omega, sp.radius
        phi = eta[3]
        dphi_true = Reference(sp, self.attitude)(t)[1][3]
        zero = 0.0 * t
        dd = (-r * w * m.sin(w * t), r * w * m.cos(w * t), zero, -2.0 * phi * dphi_true / (1.0 + phi * phi) ** 2,
              zero, zero)
        return eta, deta, dd
