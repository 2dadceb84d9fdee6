"""Before a run of a vehicle steered by fins: the moments the reference needs, against the fins' authority.

The fins' lift grows as ``U_r^2 delta`` (Fossen 2021, section 8.4.2): at a low
speed through the water they cannot make the pitch and yaw moments a reference
needs, however the law is tuned. ``auvtrack check`` finds that before the run.

The nominal motion is the closed loop started with E on ``eta_d(0)`` moving with
V_adr(0) (as :mod:`auvtrack.checks.thrust` does for thrusters; the unactuated
sway, heave and roll velocities as the scenario starts them), with the fins and
the propeller unlimited (fins to 80 deg, lift still linear; no rpm limit): the
velocity stage's (X, M, N) along it is what the reference needs. At each sample
the authority is that of the fins at their limit in the present relative flow,
``|x_s| 1/2 rho A_s CL_s U_rv^2 delta_max`` in pitch and the same with U_rh in
yaw (:func:`~auvtrack.vehicles.remus.allocation.fin_authority` in straight
flow). The run is loose (rtol 1e-5) and has no pictures or files.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from auvtrack.checks.thrust import NOMINAL_WALL_TIME, _start_on_reference, partial_note
from auvtrack.simulation.core import solve
from auvtrack.vehicles.remus.allocation import speed_for_moments
from auvtrack.vehicles.remus.model import Remus100

__all__ = ["FinNeed", "fin_needs", "fin_report"]


@dataclass(frozen=True)
class FinNeed:
    """The largest use of one actuator on the nominal motion.

    Attributes
    ----------
    what : str
        ``"pitch"`` (stern planes), ``"yaw"`` (rudder) or ``"propeller"``.
    needed : float
        The moment (N m) or propeller speed (rpm) asked for at that time, signed.
    time : float
        When, s.
    available : float
        What the actuator gives at its limit then (N m at the present relative flow, or the rpm limit).
    speed : float
        Speed through the water U_r then, m/s.
    """

    what: str
    needed: float
    time: float
    available: float
    speed: float

    @property
    def fraction(self) -> float:
        """``|needed| / available`` (above 1: the actuator saturates on the reference itself)."""
        return abs(self.needed) / self.available if self.available > 0 else math.inf


def fin_needs(scenario, samples: int = 401, notes: list[str] | None = None) -> list[FinNeed]:
    """Use of the stern planes, rudder and propeller on the nominal motion over ``[0, t_final]``.

    For each, the first sample at which the need exceeds what it gives at its
    limit (the nominal motion no longer follows the reference after that), else
    the sample of its peak fraction.

    Parameters
    ----------
    scenario : Scenario
        A dynamic scenario of a vehicle steered by fins; other scenarios give ``[]``.
    samples : int
        Points of the nominal motion examined.
    notes : list of str, optional
        Gets a line if the nominal motion stops early (it has
        :data:`~auvtrack.checks.thrust.NOMINAL_WALL_TIME` s); the needs are then those of the part computed.
    """
    dyn = scenario.dynamics
    if dyn is None or not dyn.fins:
        return []
    model = dyn.model
    free = Remus100(current_axes=model.current_axes, fin_limit=math.radians(80.0), rpm_limit=1e6,
                    fin_time_constant=float(model.time_constants[0]), rpm_time_constant=float(model.time_constants[2]))
    law = scenario.controller()
    pose = _start_on_reference(scenario)
    # Actuated velocities V_adr(0); the unactuated ones (sway, heave, roll) as the scenario starts them.
    start = law.command(0.0, pose, list(dyn.initial_velocity)).nu_water.tolist()
    nominal_dyn = replace(dyn, model=free, initial_velocity=tuple(start), initial_actuators=None, rate=None)
    loop = nominal_dyn.loop(law, scenario.current, pose)
    velocity, plant = loop.stages[0], loop.plant
    t_final = scenario.simulation.t_final
    run = solve(loop, loop.initial_state(pose), t_final, t_final / (samples - 1), method="LSODA", rtol=1e-5,
                atol=1e-7, max_step=1.0 / max(scenario.gain + dyn.velocity_gain), max_wall_time=NOMINAL_WALL_TIME)
    if run.status != "ok" and notes is not None:
        notes.append(partial_note(run))
    rows = []
    for tk, xk in zip(run.t.tolist(), run.states.tolist()):
        tau = velocity(tk, xk).tau
        ur, vr, wr = plant.relative(tk, xk)[6:9]
        rows.append((tk, tau[4], tau[5], xk[14], ur * ur + wr * wr, ur * ur + vr * vr))
    t, pitch, yaw, rpm, u_rv2, u_rh2 = (np.array(c) for c in zip(*rows))
    lim = float(model.limits[0])
    pitch_max = abs(model.stern_planes.x) * model.stern_planes.gain * u_rv2 * lim
    yaw_max = abs(model.rudder.x) * model.rudder.gain * u_rh2 * lim
    speed = np.sqrt(np.maximum(u_rv2, u_rh2))
    needs = []
    for what, need, have in (("pitch", pitch, pitch_max), ("yaw", yaw, yaw_max),
                             ("propeller", rpm, np.full(t.shape, float(model.limits[2])))):
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(have > 0, np.abs(need) / np.where(have > 0, have, 1.0), np.where(need == 0, 0.0, np.inf))
        over = np.flatnonzero(ratio > 1.0)
        k = int(over[0]) if over.size else int(np.argmax(ratio))  # the first time it is too much, else the peak
        needs.append(FinNeed(what, float(need[k]), float(t[k]), float(have[k]), float(speed[k])))
    return needs


def fin_report(scenario) -> tuple[list[str], list[str]]:
    """``(lines, warnings)`` for ``auvtrack check``: each actuator's peak need, and one warning per one it exceeds.

    A fin warning names the moment, when, the speed through the water then, what the
    fins give there and the speed they would need
    (:func:`~auvtrack.vehicles.remus.allocation.speed_for_moments`).
    """
    notes: list[str] = []
    needs = fin_needs(scenario, notes=notes)
    if not needs:
        return [], []
    lines = ["fins and propeller the reference needs (E on it, actuators unlimited; limits 15 deg, 1525 rpm):"]
    warnings = []
    model = scenario.dynamics.model
    for n in needs:
        if n.what == "propeller":
            lines.append(f"propeller: {n.needed:.4g} rpm at t = {n.time:.4g} s, its limit is {n.available:.4g} rpm "
                         f"({100 * n.fraction:.0f} %)")
            if n.fraction > 1:
                warnings.append(f"the propeller needs {n.needed:.4g} rpm at t = {n.time:.4g} s, beyond its "
                                f"{n.available:.4g} rpm: the surge force will saturate")
            continue
        fin = "stern planes" if n.what == "pitch" else "rudder"
        lines.append(f"{fin}: {n.what} moment {n.needed:.3g} N m at t = {n.time:.4g} s, where they give at most "
                     f"{n.available:.3g} N m at {n.speed:.3g} m/s through the water ({100 * n.fraction:.0f} %)")
        if n.fraction > 1:
            pitch, yaw = (n.needed, 0.0) if n.what == "pitch" else (0.0, n.needed)
            need_speed = float(speed_for_moments(pitch, yaw, model))
            warnings.append(f"fins: the reference needs a {n.what} moment of {abs(n.needed):.3g} N m at "
                            f"t = {n.time:.4g} s, where {n.speed:.3g} m/s through the water gives the {fin} at most "
                            f"{n.available:.3g} N m (they need about {need_speed:.3g} m/s): a faster or gentler "
                            "reference")
    return lines + notes, warnings
