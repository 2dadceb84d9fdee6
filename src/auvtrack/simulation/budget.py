"""The work a run may cost, checked before it starts: one rule for ``run``, ``check`` and :func:`simulate`.

Two limits are known before integrating, and are refused up front (a ConfigError):

* steps: the integrator takes at least ``t_final / max_step`` steps, which must
  not exceed ``simulation.max_steps`` (``max_step`` is ``1 / max(gain)`` unless
  set, so a huge gain or a tiny ``max_step`` is refused here);
* samples of a sampled controller (``controller.rate``): each starts the
  integrator again, so ``t_final * rate`` counts against ``max_steps`` too; so do the IMU's samples
  of a run with navigation in the loop (``t_final * sensors.imu.rate``: an RK4 step and a filter
  propagation each);
* rows: ``trajectory.csv`` holds ``t_final / sample + 1`` rows, at most
  :data:`MAX_ROWS` (sampling and writing cost about 0.1-0.25 ms a row, so the cap
  keeps them within about 10-25 s and the CSV within about 60 MB).

The third limit, ``simulation.max_wall_time``, bounds the integration's wall time
while it runs (a fast-varying reference or a stiff loop takes many more steps
than ``t_final / max_step``); see :func:`auvtrack.simulation.integrate.integrate`.
"""

from __future__ import annotations

from auvtrack.errors import ConfigError

__all__ = ["MAX_ROWS", "effective_max_step", "check_work"]

MAX_ROWS = 100_000  #: rows of trajectory.csv


def effective_max_step(scenario) -> float:
    """The largest integrator step, s: ``simulation.max_step``, or the scenario's default when unset.

    The default of a kinematic or dynamic scenario is ``1 / max(gain, velocity_gain)``; a setpoint scenario
    has none (``inf``).
    """
    sim = scenario.simulation
    return sim.max_step if sim.max_step is not None else scenario.default_max_step()


def check_work(scenario) -> None:
    """Refuse a scenario whose run would exceed the step budget or the row cap.

    Parameters
    ----------
    scenario : Scenario

    Raises
    ------
    ConfigError
        Naming the settings to change.
    """
    sim = scenario.simulation
    max_step = effective_max_step(scenario)
    steps = sim.t_final / max_step
    if steps > sim.max_steps:
        raise ConfigError("simulation", f"t_final / max_step = {steps:.3g} steps exceeds max_steps = "
                          f"{sim.max_steps} (max_step is 1 / max(gain) unless set): shorten the run or lower the gain")
    rate = scenario.sample_rate
    if rate and sim.t_final * rate > sim.max_steps:
        # A sampled controller restarts the integrator at each sample instant: a step at least per interval.
        raise ConfigError("controller.rate", f"t_final x rate = {sim.t_final * rate:.3g} controller samples, each at "
                          f"least one integrator step, exceeds max_steps = {sim.max_steps}: lower the rate or "
                          "shorten the run")
    navigation = getattr(scenario, "navigation", None)
    if navigation is not None and navigation.estimated:  # navigation in the loop: a step per IMU sample
        samples = sim.t_final * navigation.sensors.imu.rate
        if samples > sim.max_steps:
            raise ConfigError("sensors.imu.rate", f"t_final x rate = {samples:.3g} IMU samples, each an RK4 step of "
                              f"the plant and a filter propagation, exceeds max_steps = {sim.max_steps}: lower the "
                              "rate or shorten the run")
    rows = sim.t_final / sim.sample + 1
    if rows > MAX_ROWS:
        raise ConfigError("simulation.sample", f"t_final / sample = {rows - 1:.3g} rows for trajectory.csv, more than "
                          f"the cap of {MAX_ROWS}: raise sample or shorten t_final")
