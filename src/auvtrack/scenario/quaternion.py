"""What ``simulation.attitude = "quaternion"`` asks of a kinematic scenario (issue 21), checked in one place.

:func:`quaternion_controller` is :meth:`auvtrack.scenario.kinematic.Scenario.controller` for a scenario
whose plant holds a unit quaternion: it refuses what the quaternion path does not cover (the lecture
program's printed law, which exists only as Euler angles) with the key to change, and builds
:class:`~auvtrack.kinematics.quaternion_law.QuaternionController`.
"""

from __future__ import annotations

from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.kinematics.quaternion_law import QuaternionController
from auvtrack.ocean.at_vehicle import known_water

__all__ = ["quaternion_controller"]


def quaternion_controller(scenario: Any) -> QuaternionController:
    """The kinematic law on a quaternion pose for ``scenario`` (a :class:`~auvtrack.scenario.kinematic.Scenario`).

    Raises
    ------
    ConfigError
        ``controller.as_printed`` with a quaternion attitude (the lecture program's bugs are Euler's).
    """
    if scenario.as_printed:
        raise ConfigError("controller.as_printed", 'the lecture program\'s law is written in Euler angles: '
                          'simulation.attitude = "euler"')
    return QuaternionController(scenario.actuation, scenario.gain, scenario.reference,
                                known_water(scenario.current, scenario.water), start=scenario.initial_pose[3:])
