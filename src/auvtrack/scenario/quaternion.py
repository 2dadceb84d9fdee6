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

__all__ = ["quaternion_controller", "quaternion_plant", "quaternion_loop", "nominal_loop", "check_euler_lateral",
           "check_lateral"]


def quaternion_controller(scenario: Any) -> QuaternionController:
    """The kinematic law on a quaternion pose for ``scenario`` (a :class:`~auvtrack.scenario.kinematic.Scenario`).

    Raises
    ------
    ConfigError
        ``simulation.attitude`` for a fin-steered vehicle, ``controller.as_printed`` with a quaternion
        attitude (the lecture program's bugs are Euler's).
    """
    if scenario.dynamics is not None and scenario.dynamics.fins:
        raise ConfigError("simulation.attitude", 'the fin-steered vehicles run in Euler angles: "euler"')
    if scenario.as_printed:
        raise ConfigError("controller.as_printed", 'the lecture program\'s law is written in Euler angles: '
                          'simulation.attitude = "euler"')
    return QuaternionController(scenario.actuation, scenario.gain, scenario.reference,
                                known_water(scenario.current, scenario.water), start=scenario.initial_pose[3:])


def quaternion_plant(scenario: Any):
    """The plant holding (x, y, z, q): kinematic (eq. 8-10), or Fossen's 6-DOF model with ``[vehicle.dynamics]``."""
    from auvtrack.kinematics.quaternion_plant import QuaternionPlant

    start = scenario.initial_pose[3:]
    d = scenario.dynamics
    if d is None:
        return QuaternionPlant(scenario.actuation, scenario.current, start)
    from auvtrack.dynamics.quaternion import QuaternionDynamicPlant

    return QuaternionDynamicPlant(d.model, scenario.current, d.thrusters or None, d.initial_velocity, start)


def quaternion_loop(scenario: Any, law: Any):
    """The closed loop of a quaternion scenario: law and plant, or with dynamics the computed torque on the
    quaternion law (:class:`~auvtrack.dynamics.quaternion.QuaternionVelocityStage`) and the allocation."""
    from auvtrack.simulation.loop import ClosedLoop

    plant = quaternion_plant(scenario)
    d = scenario.dynamics
    if d is None:
        return ClosedLoop(law, plant)
    from auvtrack.scenario.dynamics import dynamic_loop

    stage, stages = _velocity_stage(scenario, law, plant)
    return dynamic_loop(law, plant, [stage, *stages[1:]], d.rate)


def _velocity_stage(scenario: Any, law: Any, plant: Any = None):
    """The computed torque on the quaternion law, from the scenario's Euler stage (model, K_v, thrusters)."""
    from auvtrack.dynamics.quaternion import QuaternionVelocityStage

    stages = scenario.dynamics.stages(law, plant)
    return QuaternionVelocityStage(stages[0]), stages


def nominal_loop(scenario: Any, law: Any, pose: Any):
    """The nominal motion ``check`` computes the thrust needs on (:func:`auvtrack.checks.thrust.thrust_needed`),
    with a quaternion: from ``pose`` (6,) moving with the law's V_adr, tau applied as asked (no thrusters)."""
    from auvtrack.attitude.euler import from_euler
    from auvtrack.dynamics.quaternion import QuaternionDynamicPlant
    from auvtrack.dynamics.stages import ForceStage
    from auvtrack.simulation.loop import ClosedLoop

    start = [float(v) for v in pose[:3]] + list(from_euler(*(float(a) for a in pose[3:6])))
    velocity = law.command(0.0, start).nu_water.tolist()
    plant = QuaternionDynamicPlant(scenario.dynamics.model, scenario.current, None, velocity, pose[3:6])
    return ClosedLoop(law, plant, [_velocity_stage(scenario, law)[0], ForceStage()])


#: Samples of [0, t_final] at which a tangent's ``lateral`` axis is held against the path's direction.
LATERAL_SAMPLES = 2001
#: The least sine of the angle between ``lateral`` and the path's direction (0.57 deg): nearer, body y has no
#: direction to turn towards, and the reference frame flips (by up to 180 deg) where they cross.
LATERAL_SINE = 1e-2


def check_lateral(scenario: Any) -> None:
    """Refuse a tangent's ``lateral`` axis that is parallel (within 0.57 deg) to the path's direction somewhere
    on [0, t_final]: the frame is undefined there (NaN at t = 0; a flip of the reference mid-run).

    Raises
    ------
    ConfigError
        ``reference.lateral``, naming the first such time.
    """
    import numpy as np

    from auvtrack.references import Tangent

    attitude = scenario.reference.attitude
    if not isinstance(attitude, Tangent) or attitude.lateral is None:
        return
    a = np.asarray(attitude.lateral, dtype=float)
    a = a / np.linalg.norm(a)
    path = scenario.reference.path
    for t in np.linspace(0.0, scenario.simulation.t_final, LATERAL_SAMPLES):
        d = np.asarray(path.jet(float(t), 1)[1], dtype=float)
        speed = np.linalg.norm(d)
        if speed == 0.0:
            continue  # no direction: the tangent's own check speaks of it
        if np.linalg.norm(np.cross(a, d / speed)) < LATERAL_SINE:
            raise ConfigError("reference.lateral", f"{list(attitude.lateral)} is parallel to the path's direction at "
                              f"t = {t:.4g} s: body y has no direction to turn towards there (the frame flips); "
                              "choose an axis the path never points along")


def check_euler_lateral(scenario: Any) -> None:
    """Refuse a tangent's ``lateral`` axis that an Euler run cannot follow from the start.

    In Euler angles the tangent attitude is phi = 0 (body y horizontal, to starboard); with ``lateral``
    the rotation of a quaternion run turns body y towards that axis instead. The two agree where the
    axis's normal part points to starboard: at t = 0 they must (an Euler run then stops at gimbal lock
    where the tangent turns vertical, as the loop does).

    Raises
    ------
    ConfigError
        ``reference.lateral`` when the two rotations differ at t = 0.
    """
    import numpy as np

    from auvtrack.attitude.references import frame_of
    from auvtrack.kinematics.rotations import j1
    from auvtrack.references import Tangent

    attitude = scenario.reference.attitude
    if scenario.simulation.attitude != "euler" or not isinstance(attitude, Tangent) or attitude.lateral is None:
        return
    eta_d, _ = scenario.reference(0.0)
    r_d = frame_of(attitude)(0.0, scenario.reference.path.jet(0.0, 3))[0]
    if not np.allclose(r_d, j1(np.asarray(eta_d[3:], dtype=float)), atol=1e-9):
        raise ConfigError("reference.lateral", "at t = 0 its normal part is not the starboard horizontal the Euler "
                          "tangent (phi = 0) keeps body y on: use simulation.attitude = \"quaternion\"")
