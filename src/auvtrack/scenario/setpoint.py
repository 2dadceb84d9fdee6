"""Setpoint scenarios: a vehicle under a built-in autopilot instead of the kinematic law.

``controller.type = "depth-heading"`` (docs/scenarios.md, "Autopilots") runs
the REMUS 100 (``[vehicle.dynamics] model = "remus100"``) under Fossen's depth
and heading autopilots: no reference path, no control point E. The rule for
the keys of a kinematic scenario that have no meaning here: they are
**refused**, each with one line naming the key and the controller type
(``[reference]``, ``vehicle.control_point``, ``vehicle.controlled``,
``vehicle.actuated``, thrusters, ``controller.gain``, ...), so that a file
never says something the run ignores.

A :class:`SetpointScenario` offers what :func:`auvtrack.simulation.simulate.simulate`,
the summary and the command line ask of a :class:`~auvtrack.scenario.reader.Scenario`:
``closed_loop()``, ``with_simulation()``, ``controlled``, ``default_max_step()``,
``summary_settings()``, ``describe_lines()``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from auvtrack.errors import ConfigError
from auvtrack.scenario.autopilot import MAX_RATE, DepthHeadingSpec, read_depth_heading
from auvtrack.scenario.fin_base import SIMULATION_DEFAULTS, VEHICLES, FinScenario, read_fin_document

__all__ = ["SetpointScenario", "from_document", "VEHICLES", "SIMULATION_DEFAULTS"]

#: Operating points of :meth:`SetpointScenario.check_hold`, by what they depend on.
_OPERATING: dict[str, tuple[Any, list[float]]] = {}


@dataclass(frozen=True)
class SetpointScenario(FinScenario):
    """A validated setpoint scenario: the REMUS 100 under the depth and heading autopilots.

    The attributes are :class:`~auvtrack.scenario.fin_base.FinScenario`'s, with

    Attributes
    ----------
    controller : DepthHeadingSpec
        Depth, heading, propeller speed, rate and gains.
    """

    controller: DepthHeadingSpec

    CONTROLLER_TYPE = "depth-heading"

    def _check_controller(self) -> None:
        if not isinstance(self.controller, DepthHeadingSpec):
            raise ConfigError("controller", f"expected a DepthHeadingSpec, got {type(self.controller).__name__}")

    def __post_init__(self):
        super().__post_init__()
        if self.controller.rate is not None:
            self.check_hold()

    def check_hold(self) -> None:
        """Refuse a controller rate the run cannot resolve, or whose hold is unstable (:mod:`.autopilots.loop`).

        - ``1 / rate`` not shorter than ``t_final``: the first output would be held for the whole run;
        - the one-sample map of the loop (the published step, then the plant over 1/rate with the command
          held), linearised about the cruise the continuous controller reaches by ``t_final``, has an
          eigenvalue beyond 1: a small error grows every sample (the REMUS 100's published gains: below
          about 6.5 Hz, where the stern planes beat between their limits);
        - stable but barely: a mode of that map whose equivalent damping ratio is below
          :data:`auvtrack.autopilots.loop.LEAST_DAMPING` (0.05: it rings for more than three periods; the
          REMUS 100 at 7 Hz, zeta 0.015, swept its stern planes through 308 deg in 200 s against 25 deg at
          the published 50 Hz). The message gives the lowest rate that passes both.
        """
        from auvtrack.autopilots.loop import LEAST_DAMPING, STABLE_GROWTH, hold_damping, hold_growth, lowest_stable_rate

        rate, t_final = self.controller.rate, self.simulation.t_final
        if rate is None:
            return
        if rate * t_final <= 1.0:
            raise ConfigError("controller.rate", f"{rate:g} Hz holds its first output for {1 / rate:g} s, not "
                              f"shorter than the run (t_final = {t_final:g} s): it must exceed 1 / t_final = "
                              f"{1 / t_final:g} Hz")
        plant, operating = self._operating_point()
        autopilot = self.controller.autopilot()
        growth = hold_growth(plant, autopilot, operating, t_final)
        if growth > STABLE_GROWTH:
            low = lowest_stable_rate(plant, autopilot, operating, rate, MAX_RATE, t_final)
            raise ConfigError("controller.rate", f"{rate:g} Hz is too slow for this autopilot: with its output "
                              f"held for 1/rate s a small error grows {growth:.3g} times a sample (the loop "
                              f"linearised about its cruise at t = {t_final:g} s), so the fins would beat between "
                              f"their limits; stable and well damped from {low:.3g} Hz (published: 50)")
        damping = hold_damping(plant, autopilot, operating, t_final)
        autopilot.reset()
        if damping < LEAST_DAMPING:
            low = lowest_stable_rate(plant, autopilot, operating, rate, MAX_RATE, t_final)
            raise ConfigError("controller.rate", f"{rate:g} Hz is too slow for this autopilot: with its output "
                              f"held for 1/rate s its least damped mode has a damping ratio of {damping:.2g} "
                              f"(at least {LEAST_DAMPING:g}; the loop linearised about its cruise at t = "
                              f"{t_final:g} s), so the fins would ring for many periods; well damped from "
                              f"{low:.3g} Hz (published: 50)")

    def substeps(self) -> int:
        """RK4 steps per sample of the sampled run (:func:`auvtrack.simulation.held.substeps`); 1 if continuous."""
        from auvtrack.simulation.held import fastest_rate, substeps

        if self.controller.rate is None:
            return 1
        plant, operating = self._operating_point()
        n = len(plant.state_names)
        x = operating[:n]
        return substeps(1.0 / self.controller.rate, fastest_rate(plant.rhs, 0.0, x, x[12:15]))

    def _operating_point(self) -> tuple[Any, list[float]]:
        """The plant and the continuous loop's state at ``t_final`` (15 + 7): the cruise the hold is judged at.

        Loose tolerances (rtol 1e-3: a linearisation point); cached on what it depends on, not the rate.
        """
        spec = replace(self.controller, rate=None)
        key = repr((spec, self.current.describe(), self.initial_pose, self.initial_velocity, self.velocity_over_ground,
                    self.initial_actuators, self.current_axes, self.vehicle, self.simulation.t_final))
        if key not in _OPERATING:
            from auvtrack.simulation.core import solve

            loop = replace(self, controller=spec, simulation=SIMULATION_DEFAULTS, navigation=None).closed_loop()
            x0 = loop.initial_state(self.initial_pose)
            run = solve(loop, x0, self.simulation.t_final, self.simulation.t_final, method="LSODA", rtol=1e-3,
                        atol=1e-5, max_step=math.inf, max_wall_time=5.0)
            if len(_OPERATING) > 64:
                _OPERATING.clear()
            _OPERATING[key] = (loop.plant, [float(v) for v in run.states[-1]])
        return _OPERATING[key]

    def closed_loop(self):
        """The plant under a fresh autopilot: continuous, or sampled at ``controller.rate``."""
        from auvtrack.autopilots.loop import DepthHeadingStage
        from auvtrack.simulation.loop import ClosedLoop

        plant = self.plant()
        stage = DepthHeadingStage(self.controller.autopilot(), len(plant.state_names), self.controller.rate is not None)
        return self.estimated(ClosedLoop(None, plant, [stage]))

    @property
    def sample_rate(self) -> float | None:
        """Rate of the sampled controller, Hz; None: continuous."""
        return self.controller.rate

    def summary_settings(self, max_step: float) -> dict:
        """The settings ``summary.json`` records."""
        method = "RK4 sub-steps per sample (zero-order hold)" if self.controller.rate else self.simulation.method
        return {**self.common_settings(max_step, method), "controller": self.controller.describe()}

    def describe_lines(self) -> list[str]:
        """What ``auvtrack check`` prints about the controller and the vehicle."""
        c = self.controller
        timing = (f"sampled at {c.rate:g} Hz with a zero-order hold ({self.substeps()} RK4 step(s) per sample, each "
                  "within the plant's fastest time constant)" if c.rate
                  else "in continuous time (its 7 states integrated with the plant's 15)")
        return [f"controller: depth-heading autopilot (Fossen: PI depth + PID pitch on the stern planes, integral "
                f"sliding-mode heading on the rudder), {timing}",
                f"setpoints: depth {c.depth:g} m, heading {math.degrees(c.heading):g} deg, propeller {c.rpm:g} rpm",
                self.vehicle_line()]


def from_document(document: dict, name: str = "scenario") -> SetpointScenario:
    """Validate a document with ``controller.type = "depth-heading"`` and build the :class:`SetpointScenario`.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    ctl, common = read_fin_document(document, "depth-heading", "the autopilot's reference models give z_d and psi_d")
    return SetpointScenario(name=name, controller=read_depth_heading(ctl), document=document, **common)
