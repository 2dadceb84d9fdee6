"""References: the path and attitude E follows, with exact derivatives, and the one registry of their names.

Importing this package registers every path and attitude (each registers itself where it is defined,
:mod:`auvtrack.references.catalog`), so a scenario file can name any of them.
"""

from auvtrack.references.attitudes import ExpressionAttitude, Fixed, LookAt, Tangent
from auvtrack.references.base import Attitude, Path, Reference, cross_track
from auvtrack.references.lecture import LectureProgramSpiral
from auvtrack.references.paths import ExpressionPath, Spiral, circle, helix, lemniscate, line
from auvtrack.references.waypoints import Waypoints, rounded_corners

__all__ = ["Path", "Attitude", "Reference", "cross_track", "Spiral", "ExpressionPath", "helix", "circle", "lemniscate",
           "line", "Waypoints", "rounded_corners", "LookAt", "Tangent", "Fixed", "ExpressionAttitude",
           "LectureProgramSpiral"]
