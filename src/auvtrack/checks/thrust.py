"""Before a dynamic run: the thrust the reference needs, against each thruster's limit (``auvtrack check``).

The nominal motion is the vehicle with E exactly on its reference: the dynamic
closed loop started with E on ``eta_d(0)`` and moving with V_adr(0), its
allocation without limits (least norm, ``f = B^+ tau``), keeps both errors at
zero. The law's feedback terms then vanish and tau (D3) is the pure
feedforward along the reference, unactuated motions (sway, heave, roll)
included, which a kinematic estimate would miss. The steepest point of the
reference is where each thruster's share peaks. The run is loose (rtol 1e-5)
and has no pictures or files: a second or so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvtrack.dynamics.plant import DynamicPlant
from auvtrack.dynamics.stages import ForceStage
from auvtrack.kinematics.rotations import j1
from auvtrack.kinematics.thrusters import configuration_matrix, thrust_limits
from auvtrack.simulation.core import solve
from auvtrack.simulation.loop import ClosedLoop

__all__ = ["ThrustNeed", "thrust_needed", "thrust_report", "NOMINAL_WALL_TIME"]

#: Wall time, s, the nominal motion of ``check`` may take (a reference the vehicle cannot follow is stiff).
NOMINAL_WALL_TIME = 10.0


@dataclass(frozen=True)
class ThrustNeed:
    """What one thruster must give on the nominal motion.

    Attributes
    ----------
    index : int
        1-based thruster number.
    needed : float
        Largest thrust asked for, N (signed: negative is astern).
    time : float
        When, s.
    limit : float
        The limit on that side (``max_thrust`` or ``min_thrust``), N; inf if none.
    """

    index: int
    needed: float
    time: float
    limit: float

    @property
    def fraction(self) -> float:
        """``needed / limit`` (1 = at the limit; above 1 the reference cannot be followed exactly)."""
        return self.needed / self.limit if np.isfinite(self.limit) else 0.0


def _start_on_reference(scenario) -> list[float]:
    """The pose with E on ``eta_d(0)``: controlled angles from the reference, the others as in the file."""
    eta_d, _ = scenario.reference(0.0)
    pose = list(scenario.initial_pose)
    he = scenario.actuation.he
    for i in range(3, 6):
        if he[i]:
            pose[i] = float(eta_d[i])
    head = np.asarray(pose[:3]) + j1(np.asarray(pose[3:])) @ np.asarray(scenario.actuation.control_point)
    for i in range(3):
        if he[i]:
            head[i] = eta_d[i]
    pose[:3] = (head - j1(np.asarray(pose[3:])) @ np.asarray(scenario.actuation.control_point)).tolist()
    return pose


def thrust_needed(scenario, samples: int = 401, notes: list[str] | None = None) -> list[ThrustNeed]:
    """Peak thrust of each thruster on the nominal motion over ``[0, t_final]``.

    The nominal run gets :data:`NOMINAL_WALL_TIME` s; if it stops early, the needs are those of the
    part computed, and a line saying so is appended to ``notes``.

    Parameters
    ----------
    scenario : Scenario
        A dynamic scenario with thrusters.
    samples : int
        Points of the nominal motion examined.
    """
    dyn = scenario.dynamics
    if dyn is None or not dyn.thrusters:
        return []
    law = scenario.controller()
    pose = _start_on_reference(scenario)
    if scenario.simulation.attitude == "quaternion":
        from auvtrack.scenario.quaternion import nominal_loop

        loop = nominal_loop(scenario, law, pose)
        velocity = loop.stages[0]
    else:
        velocity = dyn.stages(law)[0]
        plant = DynamicPlant(dyn.model, scenario.current, None, law.command(0.0, pose).nu_water.tolist())
        loop = ClosedLoop(law, plant, [velocity, ForceStage()])
    t_final = scenario.simulation.t_final
    nominal = solve(loop, loop.initial_state(pose), t_final, t_final / (samples - 1), method="RK45", rtol=1e-5,
                    atol=1e-7, max_step=1.0 / max(scenario.gain + dyn.velocity_gain),
                    max_wall_time=NOMINAL_WALL_TIME)
    if nominal.status != "ok" and notes is not None:
        notes.append(partial_note(nominal))
    pinv = np.linalg.pinv(configuration_matrix(dyn.thrusters))
    forces = np.array([pinv @ np.asarray(velocity(tk, xk).tau)
                       for tk, xk in zip(nominal.t.tolist(), nominal.states.tolist())])
    lower, upper = thrust_limits(dyn.thrusters)
    needs = []
    for i in range(forces.shape[1]):
        f = forces[:, i]
        ratio = np.where(f >= 0, f / upper[i], f / lower[i]) if np.isfinite(upper[i]) else np.abs(f)
        k = int(np.argmax(ratio))
        needs.append(ThrustNeed(i + 1, float(f[k]), float(nominal.t[k]),
                                float(upper[i] if f[k] >= 0 else lower[i])))
    return needs


def partial_note(run) -> str:
    """The line ``check`` adds when the nominal motion stopped early (a wall-time budget, a failure)."""
    why = (f"within check's {NOMINAL_WALL_TIME:g} s budget" if run.message.startswith("time budget")
           else run.message)
    return (f"(the nominal motion was computed to t = {run.t_end:.4g} s only, {why}; the needs above are those of "
            "that part)")


def thrust_report(scenario) -> list[str]:
    """Lines for ``auvtrack check``: "thruster 3 needs 37 N at t = 12 s, its limit is 30 N"."""
    lines: list[str] = []
    notes: list[str] = []
    for n in thrust_needed(scenario, notes=notes):
        verdict = "" if abs(n.fraction) <= 1.0 else ": over its limit, the allocation will saturate"
        lines.append(f"thruster {n.index} needs {n.needed:.3g} N at t = {n.time:.4g} s (steepest point of the "
                     f"reference), its limit is {n.limit:.3g} N ({100 * abs(n.fraction):.0f} %){verdict}")
    if lines:
        lines.insert(0, "thrust the reference needs (E on it, feedforward only, least-norm allocation, no limits):")
    return lines + notes
