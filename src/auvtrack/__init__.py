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

import importlib

__version__ = "0.1.0"

#: Public names and the module that defines each: imported on first use (PEP 562), so that
#: ``import auvtrack`` and commands that compute nothing (``auvtrack --version``, ``list``) do not pay
#: for NumPy, SciPy and SymPy.
_EXPORTS = {
    "Actuation": "kinematics.actuation", "OUTPUT_NAMES": "kinematics.actuation",
    "VELOCITY_NAMES": "kinematics.actuation",
    "Command": "kinematics.law", "KinematicController": "kinematics.law",
    "ConstantCurrent": "ocean.currents",
    "AuvtrackError": "errors", "ConfigError": "errors", "NotRealizableError": "errors",
    "ClosedLoop": "simulation.loop",
    "LookAt": "references", "Reference": "references", "Spiral": "references",
    "Tangent": "references",
    "Result": "results.result",
    "Scenario": "scenario.reader", "SimulationSettings": "scenario.reader", "load": "scenario.reader",
    "builtin_names": "scenario.bundled",
    "simulate": "simulation.simulate",
    "sweep": "sweeps",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        try:
            return importlib.import_module(f".{name}", __name__)  # a submodule, as after an eager import
        except ModuleNotFoundError:
            raise AttributeError(f"module 'auvtrack' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
