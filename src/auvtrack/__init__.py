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
import sys
import types

__version__ = "0.1.0"

#: Public names and the module that defines each: imported on first use (PEP 562), so that
#: ``import auvtrack`` and commands that compute nothing (``auvtrack --version``, ``list``) do not pay
#: for NumPy, SciPy and SymPy.
_EXPORTS = {
    "Actuation": "actuation", "OUTPUT_NAMES": "actuation", "VELOCITY_NAMES": "actuation",
    "Command": "control", "KinematicController": "control",
    "ConstantCurrent": "currents",
    "AuvtrackError": "errors", "ConfigError": "errors", "NotRealizableError": "errors",
    "ClosedLoop": "loop",
    "LookAt": "references", "Reference": "references", "Spiral": "references", "Tangent": "references",
    "Result": "result",
    "Scenario": "scenario", "SimulationSettings": "scenario", "load": "scenario",
    "builtin_names": "bundled",
    "simulate": "simulate",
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


class _Package(types.ModuleType):
    """Keeps ``auvtrack.simulate`` the function when the submodule of that name is imported.

    Importing ``auvtrack.simulate`` (the module) sets the package attribute of the same
    name to the module; the eager package rebound it to the function at once. Here the
    rebinding happens on that very assignment.
    """

    def __setattr__(self, name: str, value) -> None:
        if name == "simulate" and isinstance(value, types.ModuleType):
            value = value.simulate
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
