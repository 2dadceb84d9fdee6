"""The ``[simulation]`` table: integration settings that check themselves, and the top-level keys."""

from __future__ import annotations

from dataclasses import dataclass

from auvtrack.errors import ConfigError
from auvtrack.rules import ATOL, RTOL, T_FINAL, is_number, number, within
from auvtrack.scenario.schema import Table
from auvtrack.simulation.integrate import METHODS

__all__ = ["SimulationSettings", "read_simulation", "TOP_KEYS", "ATTITUDES"]

#: Values of ``simulation.attitude``: the lecture's zyx Euler angles, or unit quaternions (issue 21).
ATTITUDES = ("euler", "quaternion")

#: Top-level tables; [sweep] is read by :mod:`auvtrack.sweeps` (a single run ignores it).
TOP_KEYS = ("description", "vehicle", "controller", "reference", "current", "waves", "initial", "simulation",
            "sweep", "sensors", "navigation")


@dataclass(frozen=True)
class SimulationSettings:
    """Integration settings.

    Attributes
    ----------
    t_final : float
        End time, s (start is 0), within 1 ms and 1e8 s (:data:`auvtrack.rules.T_FINAL`).
    rtol, atol : float
        Solver tolerances: rtol within 100 eps (SciPy's floor) and 0.1, atol within 1e-15 and 0.1
        (:data:`auvtrack.rules.RTOL`, :data:`auvtrack.rules.ATOL`).
    sample : float
        Output interval DT, s: rows at 0, DT, 2 DT, ... up to t_final.
    method : str
        A ``solve_ivp`` method name.
    max_steps : int
        Step limit (a guard against stiff problems taking for ever); ``t_final /
        max_step`` above it is refused before the run.
    max_wall_time : float
        Wall-clock budget of the integration and the sampling, s: the run ends
        as failed when it is spent (a fast-varying reference or a stiff loop needs far more steps
        than ``t_final / max_step``). The default keeps any run within about a
        minute (docs/scenarios.md).
    max_step : float or None
        Largest step, s. None (the default) means 1 / max(Lambda): the error
        dynamics de/dt = -Lambda e then stay inside the stability region of
        the explicit methods, so that the tracking error decays to the
        tolerance instead of being amplified by steps too long for it. ``inf``
        lets the solver choose freely, as MATLAB's ode45 does (lecture-program).
    attitude : {"euler", "quaternion"}
        How the plant holds its attitude: the lecture's zyx Euler angles (the default; J2 is singular at
        theta = +-90 deg, where the run stops) or a unit quaternion (Fossen 2021, sec. 2.2.2: no singularity;
        :mod:`auvtrack.kinematics.quaternion_plant`, :mod:`auvtrack.kinematics.quaternion_law`).

    The defaults are accurate (DOP853, 1e-9): the kinematic model is cheap. The
    lecture's own settings (RK45, 1e-3, 1e-6) are those of ``lecture-program``.
    """

    t_final: float = 200.0
    rtol: float = 1e-9
    atol: float = 1e-9
    sample: float = 0.1
    method: str = "DOP853"
    max_steps: int = 500_000
    max_step: float | None = None
    max_wall_time: float = 30.0
    attitude: str = "euler"

    def __post_init__(self):
        if not isinstance(self.attitude, str) or self.attitude not in ATTITUDES:
            raise ConfigError("simulation.attitude", f'expected "euler" or "quaternion", got {self.attitude!r}')
        for name in ("t_final", "rtol", "atol", "sample", "max_wall_time"):
            object.__setattr__(self, name, number(getattr(self, name), f"simulation.{name}", positive=True))
        for name, bound in (("t_final", T_FINAL), ("rtol", RTOL), ("atol", ATOL)):  # physical and numerical sense
            within(getattr(self, name), f"simulation.{name}", bound)
        if self.sample > self.t_final:
            raise ConfigError("simulation.sample", f"must not exceed t_final = {self.t_final:g}, got {self.sample:g}")
        if not isinstance(self.method, str) or self.method not in METHODS:
            raise ConfigError("simulation.method", f"unknown method {self.method!r} (valid: {', '.join(METHODS)})")
        steps = self.max_steps
        if not isinstance(steps, int) or isinstance(steps, bool) or steps < 1:
            raise ConfigError("simulation.max_steps", f"expected a whole number >= 1, got {steps!r}")
        step = self.max_step
        if step is not None and not (is_number(step) and step > 0):  # NaN fails "> 0"
            raise ConfigError("simulation.max_step", f"must be a number > 0 (inf: no limit), got {step!r}")
        if step is not None:
            object.__setattr__(self, "max_step", float(step))


def read_simulation(sim: Table, d: SimulationSettings) -> SimulationSettings:
    """The ``[simulation]`` table, ``d`` giving the defaults (the settings check themselves)."""
    simulation = SimulationSettings(
        t_final=sim.raw("t_final", d.t_final),
        rtol=sim.raw("rtol", d.rtol),
        atol=sim.raw("atol", d.atol),
        sample=sim.raw("sample", d.sample),
        method=sim.string("method", d.method, choices=METHODS),
        max_steps=sim.raw("max_steps", d.max_steps),
        max_step=sim.raw("max_step", d.max_step),
        max_wall_time=sim.raw("max_wall_time", d.max_wall_time),
        attitude=sim.raw("attitude", d.attitude),
    )
    sim.finish()
    return simulation
