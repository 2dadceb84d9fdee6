"""The closed loop: a plant, the kinematic law and optional stages, composed into ``f(t, x)``.

One evaluation (see :mod:`auvtrack.simulation.blocks`)::

    eta, nu_r = plant.measure(x)                   # pose, velocity relative to the water
    command   = law(t, eta, nu_r)                  # V_adt, V_adr (eq. 37-38)
    u         = stage_n(... stage_1(t, x, command))  # or V_adt itself when there are no stages
    dx/dt     = plant.rhs(t, x, u)

With no stages (the kinematic plant) the law's V_adt is the plant's input and
the loop stays on Python floats; with stages the first one receives the full
:class:`~auvtrack.kinematics.law.Command`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.kinematics.law import KinematicController
from auvtrack.kinematics.plant import KinematicPlant
from auvtrack.signals import Signal, ordered
from auvtrack.simulation.blocks import Plant, Stage

__all__ = ["ClosedLoop"]


class ClosedLoop:
    """``f(t, x)`` of a plant driven by the kinematic law through optional stages.

    Parameters
    ----------
    controller : KinematicController
        The law; it also holds the reference and the current it assumes.
    plant : Plant, optional
        The vehicle. Default: the :class:`~auvtrack.kinematics.plant.KinematicPlant` of
        the controller's actuation and current.
    stages : sequence of Stage, optional
        Controllers between the law and the plant, in order.
    """

    def __init__(self, controller: KinematicController, plant: Plant | None = None, stages: Sequence[Stage] = ()):
        self.controller = controller
        self.plant: Plant = KinematicPlant(controller.actuation, controller.current) if plant is None else plant
        self.stages = tuple(stages)
        self._law = controller._law
        self._measure = self.plant.measure
        self._rhs = self.plant.rhs
        self._act = controller.actuation.actuated

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.plant.state_names

    @property
    def signals(self) -> tuple[Signal, ...]:
        """Every signal of :meth:`outputs`, time first, in column order."""
        given = {"t": Signal("t", "s", "", "time", "t")}
        parts: list[Any] = [self.plant, self.controller, *self.stages]
        for part in parts:
            given.update({s.name: s for s in part.signals})
        return tuple(given[n] for n in ordered(given))

    def __call__(self, t: float, x: NDArray) -> list[float]:
        """Right-hand side: dx/dt, same shape as ``x``."""
        xs = x.tolist()
        eta, nu_r = self._measure(xs)
        if self.stages:
            return self._rhs(t, xs, self._chain(t, xs, self.controller.command(t, eta, nu_r)))
        nu = self._law(t, eta, nu_r)[0]
        return self._rhs(t, xs, [nu[j] for j in self._act])

    def _chain(self, t: float, xs: Sequence[float], command: Any) -> Any:
        value = command
        for stage in self.stages:
            value = stage(t, xs, value)
        return value

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """The plant's state at t = 0 for the CG pose ``pose`` (6,)."""
        return self.plant.initial_state(pose)

    def outputs(self, t: NDArray, states: NDArray) -> dict[str, NDArray]:
        """Every signal at samples ``t`` (n,) of states (n, nx): arrays of shape (n,), in column order."""
        t = np.asarray(t, dtype=float)
        states = np.asarray(states, dtype=float).reshape(len(t), -1)
        commands = []
        # A plant in a current that changes in time measures nu_r at the sample's time (``measure_at``).
        measure_at = getattr(self.plant, "measure_at", None)
        for tk, xk in zip(t.tolist(), states.tolist()):
            eta, nu_r = measure_at(tk, xk) if measure_at else self._measure(xk)
            commands.append(self.controller.command(tk, eta, nu_r))
        values: list[list[Any]] = [commands]
        for stage in self.stages:
            values.append([stage(tk, xk, v) for tk, xk, v in zip(t.tolist(), states.tolist(), values[-1])])
        if self.stages:
            inputs = np.array([np.asarray(v, dtype=float) for v in values[-1]]).reshape(len(t), -1)
        else:
            inputs = np.array([c.v_adt for c in commands]).reshape(len(t), -1)
        data: dict[str, NDArray] = {"t": t}
        data.update(self.plant.outputs(t, states, inputs))
        data.update(self.controller.outputs(t, states[:, :6]))
        for stage, vals in zip(self.stages, values[1:]):
            data.update(stage.outputs(t, states, vals))
        return {name: data[name] for name in ordered(data)}

    def head_position(self, x: ArrayLike) -> NDArray:
        """Position of E, inertial, for states of shape (..., nx): shape (..., 3)."""
        return self.controller.head_position(np.asarray(x, dtype=float)[..., :6])

