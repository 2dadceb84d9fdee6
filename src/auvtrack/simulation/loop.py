"""The closed loop: a plant driven by a chain of blocks, composed into ``f(t, x)``; one class for every run.

One evaluation (see :mod:`auvtrack.simulation.blocks`)::

    eta, nu_r = plant.measure(x)                     # pose, velocity relative to the water
    command   = law(t, eta, nu_r)                    # V_adt, V_adr (eq. 37-38), when there is a law
    u         = stage_n(... stage_1(t, x, command))  # or V_adt itself when there are no stages
    dx/dt     = plant.rhs(t, x[:n], u) + the stages' own state rates

The four runs of the library are four compositions of this one loop:

* the lecture's kinematic law on the kinematic plant: a law, no stages (the loop stays on floats);
* the dynamic cascade: the law, then the velocity law (computed torque) and allocation as stages on a
  :class:`~auvtrack.dynamics.plant.DynamicPlant` or the REMUS 100's plant;
* the setpoint autopilots: no law, one stage (:class:`~auvtrack.autopilots.loop.DepthHeadingStage`)
  whose seven states follow the plant's when it runs in continuous time;
* any of these **sampled** (zero-order hold): ``rate`` (Hz) holds the whole chain between samples
  (:func:`auvtrack.simulation.sampled.solve_sampled`), or a stage holds its own output
  (``stage.sampled``: :func:`auvtrack.simulation.held.solve_held`). Which driver a loop needs is
  :attr:`ClosedLoop.driver`.

A stage may declare (all optional): ``reads_command = False`` when it evaluates the law itself (it
then receives None, and the loop skips the law's Command), ``state_names`` with ``initial_state()`` and
``evaluate(t, x, upstream) -> (output, rates)`` when it has states of its own, ``sampled``, ``rate``,
``sample(t, x)`` when it holds its own output, and ``values_at(t, states, upstream)`` to give its outputs at
all samples at once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.kinematics.law import KinematicController
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.signals import Signal, ordered
from auvtrack.simulation.blocks import Plant, Stage

__all__ = ["ClosedLoop"]


class ClosedLoop:
    """``f(t, x)`` of a plant driven by the kinematic law and/or a chain of stages, continuous or sampled.

    Parameters
    ----------
    controller : KinematicController or None
        The lecture's law; it also holds the reference and the current it assumes. None: the stages
        alone drive the plant (the setpoint autopilots).
    plant : Plant, optional
        The vehicle. Default: the :class:`~auvtrack.kinematics.plant.KinematicPlant` of
        the controller's actuation and current.
    stages : sequence of Stage, optional
        Controllers between the law and the plant, in order.
    rate : float, optional
        Controller rate, Hz: the chain is evaluated at ``t_k = k / rate`` and its output held until
        ``t_(k+1)`` (a zero-order hold). Default: continuous.
    navigator : optional
        Navigation in the loop (:class:`auvtrack.navigation.in_loop.Navigator`: its ``signals`` and
        ``columns(t)``): the chain reads the navigation filter's estimate; the driver is ``"navigated"``.

    Attributes
    ----------
    dense : callable or None
        For a loop held at ``rate``: the solution ``x(t)`` the driver set, from which the outputs take
        the states the held values were computed on.
    """

    def __init__(self, controller: KinematicController | None, plant: Plant | None = None,
                 stages: Sequence[Stage] = (), rate: float | None = None, navigator: Any = None):
        if plant is None:
            if controller is None:
                raise ValueError("a closed loop needs a plant or a controller")
            plant = KinematicPlant(controller.actuation, controller.current)
        self.controller = controller
        self.plant: Plant = plant
        self.stages: tuple[Any, ...] = tuple(stages)  # Stage, with the optional parts of the module's docstring
        self.rate = None if rate is None else float(rate)
        self.navigator = navigator
        self.dense: Callable[[NDArray], NDArray] | None = None
        self.n = len(plant.state_names)
        self._measure = plant.measure
        self._rhs = plant.rhs
        self._own = tuple(bool(getattr(s, "state_names", ())) for s in self.stages)  # stages with states
        self._stateful = any(self._own)
        self._reads = controller is not None and (not self.stages or getattr(self.stages[0], "reads_command", True))
        if controller is not None:
            self._law = controller._law
            self._act = controller.actuation.actuated
        self._held_stage: Any = next((s for s in self.stages if getattr(s, "sampled", False)), None)

    # ------------------------------------------------------------ structure
    @property
    def state_names(self) -> tuple[str, ...]:
        """The loop's states: the plant's, then each stage's own."""
        names = tuple(self.plant.state_names)
        for stage in self.stages:
            names += tuple(getattr(stage, "state_names", ()))
        return names

    @property
    def sampled(self) -> bool:
        """True when the controller is sampled (held at :attr:`hold_rate`)."""
        return self.rate is not None or self._held_stage is not None

    @property
    def hold_rate(self) -> float | None:
        """The rate of the zero-order hold, Hz (the loop's, or that of the stage holding its output)."""
        return self.rate if self._held_stage is None else self._held_stage.rate

    @property
    def driver(self) -> str:
        """How the loop is integrated: ``"continuous"`` (:func:`auvtrack.simulation.core.solve`),
        ``"held"`` (a stage holds its output: RK4 sub-steps, :func:`auvtrack.simulation.held.solve_held`)
        or ``"sampled"`` (the chain held at :attr:`rate`: a solver per interval,
        :func:`auvtrack.simulation.sampled.solve_sampled`), or ``"navigated"`` (the chain on the navigation
        filter's estimate: :func:`auvtrack.navigation.in_loop.solve_navigated`)."""
        if self.navigator is not None:  # the chain on the estimate: auvtrack.navigation.in_loop.solve_navigated
            return "navigated"
        if self._held_stage is not None:
            return "held"
        return "continuous" if self.rate is None else "sampled"

    @property
    def signals(self) -> tuple[Signal, ...]:
        """Every signal of :meth:`outputs`, time first, in column order."""
        given = {"t": Signal("t", "s", "", "time", "t")}
        parts: list[Any] = [self.plant, *([self.controller] if self.controller is not None else []), *self.stages]
        for part in parts:
            given.update({s.name: s for s in part.signals})
        if self.navigator is not None:
            given.update({s.name: s for s in self.navigator.signals})
        return tuple(given[n] for n in ordered(given))

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """The loop state at t = 0 for the pose ``pose`` (6,): the plant's, then the stages' own (a new run)."""
        state = list(self.plant.initial_state(pose))
        for stage in self.stages:
            if hasattr(stage, "reset"):
                stage.reset()
            if getattr(stage, "state_names", ()):
                state += list(stage.initial_state())
        return state

    # ------------------------------------------------------------ evaluation
    def __call__(self, t: float, x: NDArray) -> list[float]:
        """Right-hand side: dx/dt, same shape as ``x``."""
        xs = x.tolist()
        if not self.stages:  # the kinematic law's V_adt is the plant's input
            eta, nu_r = self._measure(xs)
            nu = self._law(t, eta, nu_r)[0]
            return self._rhs(t, xs, [nu[j] for j in self._act])
        if not self._stateful:
            return self._rhs(t, xs, self._chain(t, xs, self._command(t, xs)))
        value, rates = self._command(t, xs), []
        for stage, own in zip(self.stages, self._own):
            if own:
                value, r = stage.evaluate(t, xs, value)
                rates += r
            else:
                value = stage(t, xs, value)
        return self._rhs(t, xs[:self.n], value) + rates

    def _command(self, t: float, xs: Sequence[float]) -> Any:
        """What the first stage receives: the law's Command, or None (no law, or a stage that evaluates it)."""
        if not self._reads:
            return None
        eta, nu_r = self._measure(xs)
        assert self.controller is not None
        return self.controller.command(t, eta, nu_r)

    def _chain(self, t: float, xs: Sequence[float], command: Any) -> Any:
        value = command
        for stage in self.stages:
            value = stage(t, xs, value)
        return value

    def control(self, t: float, xs: list[float]) -> Any:
        """The plant's input the chain gives at ``t`` for the state ``xs``; a stage that holds its own
        output takes its sample here (the input to hold until the next sample)."""
        value = self._command(t, xs)
        for stage in self.stages:
            value = stage.sample(t, xs) if stage is self._held_stage else stage(t, xs, value)
        return value

    # ------------------------------------------------------------ samples
    def held_times(self, t: NDArray) -> NDArray:
        """The sample instant ``floor(t rate) / rate`` whose output is held at each ``t``."""
        assert self.rate is not None
        return np.floor(np.asarray(t, dtype=float) * self.rate * (1 + 1e-12) + 1e-9) / self.rate

    def outputs(self, t: NDArray, states: NDArray) -> dict[str, NDArray]:
        """Every signal at samples ``t`` (n,) of loop states (n, nx): arrays of shape (n,), in column order.

        A loop held at :attr:`rate` reports the stages' values held from the last sample instant.
        """
        t = np.asarray(t, dtype=float)
        states = np.asarray(states, dtype=float).reshape(len(t), -1)
        at, on = t, states
        if self.rate is not None and self.dense is not None:  # the values held from each sample instant
            at = np.minimum(self.held_times(t), t)
            on = np.asarray(self.dense(at)).T.reshape(len(t), -1)
        commands: list[Any] = [None] * len(t)
        if self.controller is not None and (self._reads or not self.stages):  # only where something reads it
            # A plant in a current that changes in time measures nu_r at the sample's time (``measure_at``).
            measure_at = getattr(self.plant, "measure_at", None)
            prepare = getattr(self.controller, "prepare", None)  # a law that evaluates its reference at once
            if prepare is not None:
                prepare(at)
            commands = []
            for tk, xk in zip(at.tolist(), on.tolist()):
                eta, nu_r = measure_at(tk, xk) if measure_at else self._measure(xk)
                commands.append(self.controller.command(tk, eta, nu_r))
        values: list[list[Any]] = [commands]
        for stage in self.stages:
            at_samples = getattr(stage, "values_at", None)  # a stage that gives all samples at once
            values.append(list(at_samples(at, on, values[-1])) if at_samples else
                          [stage(a, x, v) for a, x, v in zip(at.tolist(), on.tolist(), values[-1])])
        if self.stages:
            inputs = np.array([np.asarray(v, dtype=float) for v in values[-1]]).reshape(len(t), -1)
        else:
            inputs = np.array([c.v_adt for c in commands]).reshape(len(t), -1)
        data: dict[str, NDArray] = {"t": t}
        data.update(self.plant.outputs(t, states[:, :self.n], inputs))
        if self.controller is not None:
            data.update(self.controller.outputs(t, states[:, :self.controller.pose_size]))
        for stage, vals in zip(self.stages, values[1:]):
            data.update(stage.outputs(t, states, vals))
        if self.navigator is not None:  # the estimate, its errors and consistency (navigation in the loop)
            data.update(self.navigator.columns(t))
        return {name: data[name] for name in ordered(data)}

    def head_position(self, x: ArrayLike) -> NDArray:
        """Position of the controlled point (E; O without a law), inertial, for states (..., nx): (..., 3)."""
        x = np.asarray(x, dtype=float)
        if self.controller is None:
            return x[..., :3]
        return self.controller.head_position(x[..., :self.controller.pose_size])
