"""Two control philosophies on one manoeuvre of the REMUS 100: Fossen's autopilots and the lecture's cascade.

The manoeuvre: cruising at the surface at heading 0 (2.0 m/s through the
water, propeller at 1200 rpm, fins at zero), dive to 30 m and turn to 50 deg,
in PythonVehicleSimulator's current (0.5 m/s towards 170 deg), for 300 s.

- **Autopilot** (``controller.type = "depth-heading"``): depth 30 m, heading
  50 deg, propeller held at 1200 rpm; its reference models shape the change,
  ``z_d(t) = 30 (1 - exp(-0.02 t))`` and, for ``psi_d``, the third-order
  model ``wn^3 / (s + wn)^3`` (wn = 0.1 rad/s; its rate stays below 1.4 deg/s,
  within the 5 deg/s limit, so it is linear).
- **Cascade** (the kinematic law on E, 1 m ahead of the hull centre, with the
  computed-torque velocity loop and the fin/propeller allocation): E tracks
  :class:`ReferenceModelPath`, the path the autopilot's reference models
  describe at the cruising speed: depth ``z_d(t)``, and a horizontal velocity
  through the water of 2.0 m/s along ``psi_d(t)``, carried by the current
  (so that a vehicle on the path heads along ``psi_d``, as the autopilot is
  asked to). Same change, same time profile, same speed through the water, same
  current: the difference left is the philosophy (setpoint regulation of depth
  and heading against tracking a point ahead of the vehicle on a path).

Both are measured alike on the hull centre O (:func:`auvtrack.autopilots.manoeuvre.manoeuvre_metrics`:
settling within 2 % of each step, overshoot, fin activity). ``benchmarks/bench_remus100_compare.py``
prints the table; docs/remus100.md has the numbers.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp

from auvtrack.references import Fixed, Path, Reference

__all__ = ["ReferenceModelPath", "autopilot_scenario", "cascade_document", "cascade_scenario", "compare",
           "DEPTH", "HEADING", "CRUISE_RPM", "CRUISE_SPEED", "CURRENT", "T_FINAL"]

DEPTH = 30.0                      #: m
HEADING = math.radians(50.0)      #: rad
CRUISE_RPM = 1200.0               #: rpm: 2.009 m/s straight and level in still water
CRUISE_SPEED = 2.0                #: m/s through the water, horizontal
CURRENT = (0.5 * math.cos(math.radians(170.0)), 0.5 * math.sin(math.radians(170.0)), 0.0)  #: m/s, NED
T_FINAL = 300.0                   #: s
CONTROL_POINT = 1.0               #: m ahead of the hull centre, the cascade's E


class ReferenceModelPath(Path):
    """The path of the autopilot's reference models: depth z_d(t), heading psi_d(t) at a speed through the water.

    Velocity over ground ``(U cos psi_d + c_x, U sin psi_d + c_y, dz_d/dt)``,
    with ``z_d = z0 + dz (1 - exp(-wz t))`` and ``psi_d = psi0 + dpsi (1 -
    exp(-a) (1 + a + a^2 / 2))``, ``a = wn t``. Velocity, acceleration and jerk
    are exact closed forms; the position is their integral, computed once by
    DOP853 at rtol 1e-12 (dense output) over ``[0, t_end]`` and continued
    straight after it with the velocity at ``t_end``.

    Parameters
    ----------
    start : sequence of 3 float
        Position at t = 0, NED, m.
    speed : float
        U, horizontal speed through the water, m/s.
    current : sequence of 3 float
        Inertial current, m/s (its horizontal part carries the path).
    depth, heading : float
        Targets z0 + dz (m) and psi0 + dpsi (rad), from z0 = start[2], psi0 = 0.
    wn_depth, wn_heading : float
        wz and wn, rad/s (the autopilot's: 0.02 and 0.1).
    t_end : float
        Span of the integrated position, s.
    """

    def __init__(self, start, speed: float, current, depth: float, heading: float, *, wn_depth: float = 0.02,
                 wn_heading: float = 0.1, t_end: float = 1000.0):
        self.start = np.asarray(start, dtype=float)
        self.speed, self.current = float(speed), np.asarray(current, dtype=float)
        self.dz, self.dpsi = float(depth - self.start[2]), float(heading)
        self.wz, self.wn = float(wn_depth), float(wn_heading)
        sol = solve_ivp(lambda t, p: self._velocity(t), (0.0, t_end), self.start, method="DOP853", rtol=1e-12,
                        atol=1e-10, dense_output=True, max_step=1.0)
        self._position, self.t_end = sol.sol, float(t_end)

    def heading(self, t):
        """psi_d and its first two derivatives, rad, rad/s, rad/s^2."""
        m = np if isinstance(t, np.ndarray) else math
        a = self.wn * t
        e = m.exp(-a)
        return (self.dpsi * (1 - e * (1 + a + a * a / 2)), self.dpsi * self.wn * a * a / 2 * e,
                self.dpsi * self.wn**2 * (a - a * a / 2) * e)

    def depth(self, t):
        """z_d and its first three derivatives, m, m/s, m/s^2, m/s^3."""
        m = np if isinstance(t, np.ndarray) else math
        e = self.dz * m.exp(-self.wz * t)
        return self.start[2] + self.dz - e, self.wz * e, -self.wz**2 * e, self.wz**3 * e

    def _velocity(self, t):
        psi = self.heading(t)[0]
        return [self.speed * math.cos(psi) + self.current[0], self.speed * math.sin(psi) + self.current[1],
                self.depth(t)[1]]

    def jet(self, t, order: int = 3):
        scalar = not isinstance(t, np.ndarray)
        m = math if scalar else np
        tt = min(t, self.t_end) if scalar else np.minimum(t, self.t_end)
        p = self._position(tt)
        psi, r, r_dot = self.heading(tt)
        _, dz, ddz, dddz = self.depth(tt)
        c, s, u = m.cos(psi), m.sin(psi), self.speed
        dp = (u * c + self.current[0], u * s + self.current[1], dz)
        later = t - tt  # after t_end: straight on with the velocity at t_end
        on = 1.0 if scalar and later == 0 else (0.0 if scalar else (later == 0).astype(float))
        pos = tuple(float(p[i] + later * dp[i]) if scalar else p[i] + later * dp[i] for i in range(3))
        ddp = tuple(on * v for v in (-u * s * r, u * c * r, ddz))
        jerk = tuple(on * v for v in (-u * c * r * r - u * s * r_dot, -u * s * r * r + u * c * r_dot, dddz))
        return (pos, dp, ddp, jerk)[: order + 1]

    def __call__(self, t):
        return self.jet(t, 2)

    def _jerk(self, t):
        return self.jet(t, 3)[3]


def _common_document() -> dict:
    return {"current": {"velocity": list(CURRENT)},
            "initial": {"position": [0.0, 0.0, 0.0], "attitude": [0.0, 0.0, 0.0],
                        "velocity": [CRUISE_SPEED, 0.0, 0.0, 0.0, 0.0, 0.0]},
            "simulation": {"t_final": T_FINAL, "sample": 0.1, "method": "LSODA", "rtol": 1e-6, "atol": 1e-8}}


def autopilot_scenario(t_final: float = T_FINAL):
    """The manoeuvre under Fossen's autopilots (a :class:`~auvtrack.scenario.setpoint.SetpointScenario`)."""
    from auvtrack.scenario.setpoint import from_document

    doc = _common_document()
    doc["description"] = "REMUS 100: dive to 30 m and turn to 50 deg from cruise, Fossen's autopilots"
    doc["vehicle"] = {"dynamics": {"model": "remus100", "current_axes": "full"}}
    doc["controller"] = {"type": "depth-heading", "depth": DEPTH, "heading": math.degrees(HEADING),
                         "rpm": CRUISE_RPM}
    doc["initial"]["actuators"] = [0.0, 0.0, CRUISE_RPM]
    doc["simulation"]["t_final"] = t_final
    return from_document(doc, "compare-autopilot")


def cascade_document(t_final: float = T_FINAL, gain: float = 0.2, velocity_gain: float = 1.0) -> dict:
    """The cascade's scenario document (its reference replaced by :class:`ReferenceModelPath` when built)."""
    doc = _common_document()
    doc["description"] = "REMUS 100: dive to 30 m and turn to 50 deg from cruise, the lecture's cascade"
    doc["vehicle"] = {"control_point": [CONTROL_POINT, 0.0, 0.0], "controlled": ["x", "y", "z"],
                      "dynamics": {"model": "remus100", "current_axes": "full"}}
    doc["controller"] = {"gain": gain, "velocity_gain": velocity_gain}
    doc["reference"] = {"path": "line", "start": [CONTROL_POINT, 0.0, 0.0],
                        "velocity": [CRUISE_SPEED + CURRENT[0], CURRENT[1], 0.0]}  # replaced, same start
    doc["simulation"]["t_final"] = t_final
    return doc


def cascade_scenario(t_final: float = T_FINAL, **gains):
    """The manoeuvre by the cascade: E (1 m ahead) on :class:`ReferenceModelPath` (needs the REMUS cascade)."""
    from auvtrack.scenario.reader import Scenario, from_document

    scenario = from_document(cascade_document(t_final, **gains), "compare-cascade")
    assert isinstance(scenario, Scenario)
    path = ReferenceModelPath((CONTROL_POINT, 0.0, 0.0), CRUISE_SPEED, CURRENT, DEPTH, HEADING,
                              t_end=t_final + 10.0)
    return dataclasses.replace(scenario, reference=Reference(path, Fixed((0.0, 0.0, 0.0))))


def compare(t_final: float = T_FINAL) -> dict:
    """``{"autopilot": (Result, metrics), "cascade": (Result, metrics) or the reason it could not run}``.

    ``metrics`` is :func:`auvtrack.autopilots.manoeuvre.manoeuvre_metrics` of the run for the targets 30 m and 50 deg,
    measured on the hull centre O for both.
    """
    from auvtrack.autopilots.manoeuvre import manoeuvre_metrics
    from auvtrack.errors import ConfigError
    from auvtrack.simulation.simulate import simulate

    out: dict = {}
    for name, build in (("autopilot", autopilot_scenario), ("cascade", cascade_scenario)):
        try:
            result = simulate(build(t_final))
        except (ConfigError, ImportError) as exc:
            out[name] = f"not available: {exc}"
            continue
        out[name] = (result, manoeuvre_metrics(result.data, DEPTH, HEADING))
    return out
