"""auvtrack: trajectory-tracking control of autonomous underwater vehicles.

After the lecture "Trajectory Tracking - AUV Kinematics Model": zyx Euler
kinematics, a control point E ahead of the CG, selection masks of actuated
velocities and controlled outputs, and the feedback-linearising kinematic law
with feedforward and proportional feedback, in a sea current.

Typical use::

    import auvtrack
    result = auvtrack.simulate(auvtrack.load("exercise3"))
    result.summary()["metrics"]
"""

from .actuation import OUTPUT_NAMES, VELOCITY_NAMES, Actuation
from .control import Command, KinematicController
from .currents import ConstantCurrent
from .errors import AuvtrackError, ConfigError, NotRealizableError
from .loop import ClosedLoop
from .references import LookAt, Reference, Spiral, Tangent
from .result import Result
from .scenario import Scenario, SimulationSettings, builtin_names, load
from .simulate import simulate

__version__ = "0.1.0"

__all__ = [
    "Actuation",
    "AuvtrackError",
    "ClosedLoop",
    "Command",
    "ConfigError",
    "ConstantCurrent",
    "KinematicController",
    "LookAt",
    "NotRealizableError",
    "OUTPUT_NAMES",
    "Reference",
    "Result",
    "Scenario",
    "SimulationSettings",
    "Spiral",
    "Tangent",
    "VELOCITY_NAMES",
    "builtin_names",
    "load",
    "simulate",
]
