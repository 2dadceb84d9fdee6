"""The dynamic cascade on the REMUS 100: computed torque through its fins and propeller.

Between the kinematic law (eq. 37-38, u, q, r actuated: the lecture's Exercise 3) and the
:class:`~auvtrack.vehicles.remus.plant.Remus100Plant`::

    Command --FinVelocityStage (D1-D3)--> VelocityCommand (tau, V_adr) --FinAllocationStage--> (delta_r, delta_s, n)

:class:`FinVelocityStage` is the computed-torque :class:`~auvtrack.dynamics.stages.VelocityStage`
evaluated on the state relative to the water (the plant integrates nu over
ground), on the REMUS model (``M``, and ``-hull_forces`` with the propeller's
roll moment at its present speed as the bias ``n``), with the force basis
:func:`fin_force_basis`: the fins cannot make a pitch or yaw moment without a
heave or sway force, and (D3) accounts for both exactly. :class:`FinAllocationStage`
inverts the fins and the propeller at the present flow
(:func:`~auvtrack.vehicles.remus.allocation.allocate_floats`), within the
limits, and flags saturation.

The law asks for tau now; the fins follow their command with a 0.1 s lag and
the propeller with 1 s. ``lead`` (s) commands through the lag: the command is
``actual + (T / lead) (wanted - actual)``, clipped, so that the actual position
approaches the wanted one with the time constant ``lead`` instead of T (a
proportional loop around each actuator's lag; ``lead = T`` is the plain command).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvtrack.dynamics.stages import VelocityCommand, VelocityStage
from auvtrack.kinematics.products import rotate
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.signals import Signal
from auvtrack.vehicles import torpedo
from auvtrack.vehicles.remus.allocation import allocate_floats

__all__ = ["fin_force_basis", "FinVelocityStage", "FinAllocationStage", "FinCommands"]


def fin_force_basis(model) -> NDArray:
    """G (6 x 3): the generalised forces of a unit surge force, pitch moment and yaw moment of the actuators.

    The stern planes make ``M = -x_s Z_s``, so a unit M comes with ``Z = -1/x_s``;
    the rudder makes ``N = x_r Y_r``, so a unit N comes with ``Y = 1/x_r``
    (``x_s = x_r = -L/2``, aft of O; signs of ``Remus100._actuator_tau``). The
    propeller gives X; the fins' drag is left to the allocation, the propeller's
    roll moment to the bias (:meth:`FinVelocityStage.measured`).

    Returns
    -------
    ndarray, shape (6, 3)
        Columns for X (N), M (N m), N (N m); body axes of O.
    """
    g = np.zeros((6, 3))
    g[0, 0] = 1.0
    g[2, 1], g[4, 1] = -1.0 / model.stern_planes.x, 1.0
    g[1, 2], g[5, 2] = 1.0 / model.rudder.x, 1.0
    return g


class FinVelocityStage(VelocityStage):
    """Computed torque (D1-D3) for the REMUS 100: tau in the span of :func:`fin_force_basis`.

    Parameters
    ----------
    law : KinematicController
        u, q, r actuated.
    model : Remus100
        The controller's model.
    velocity_gain : float or sequence of float
        K_v, 1/s.
    plant : Remus100Plant
        For the velocity relative to the water (:meth:`Remus100Plant.relative`).
    """

    def __init__(self, law, model, velocity_gain, plant):
        super().__init__(law, model, velocity_gain, fin_force_basis(model))
        self._relative = plant.relative
        self._packed = model.packed

    def water(self, t: float, x: Sequence[float], eta: Sequence[float], nu_r: Sequence[float]) -> tuple:
        """``(v_c, dv_c/dt)`` of a current that varies in space, as the law knows it, at O, its rate along O's
        motion over ground ``J1 nu`` (the plant's state: what the plant itself takes, so that the law's water
        is the plant's when it knows the true water)."""
        cf, sf, ct, st = math.cos(x[3]), math.sin(x[3]), math.cos(x[4]), math.sin(x[4])
        R = j1_entries(cf, sf, ct, st, math.cos(x[5]), math.sin(x[5]))
        return self._current.along(t, x, rotate(R, x[6], x[7], x[8]))

    def measured(self, t: float, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float], list[float]]:
        """``(eta, nu_r, n)``: nu_r from nu over ground; n = -hull_forces minus the propeller's roll moment."""
        rel = self._relative(t, x)
        eta, nu_r = rel[:6], rel[6:12]
        bias = self._forces(eta, nu_r)
        u, v, w = x[6], x[7], x[8]
        bias[3] -= torpedo.propeller_forces(self._packed, 0, float(x[14]), math.sqrt(u * u + v * v + w * w))[1]
        return eta, nu_r, bias


class FinCommands(list):
    """Commanded (delta_r rad, delta_s rad, n rpm), a list of 3 floats, with the allocation's saturation.

    Attributes
    ----------
    saturated : bool
        True when a fin or the propeller was clipped to its limit.
    """

    saturated: bool = False


class FinAllocationStage:
    """Rudder, stern-plane and propeller commands for the (X, M, N) of the velocity stage.

    Parameters
    ----------
    model : Remus100
    plant : Remus100Plant
        For the present flow (relative to the water) and the actual actuator positions.
    lead : sequence of 3 float, optional
        Time constants (s) to command through the lags with (module notes);
        None: command the wanted positions.
    """

    def __init__(self, model, plant, lead: Sequence[float] | None = None):
        self.model = model
        self._relative = plant.relative
        self._limits = tuple(float(v) for v in model.limits)
        lags = model.time_constants.tolist()
        self.lead = None if lead is None else tuple(float(v) for v in lead)
        self._boost = None if self.lead is None else tuple(lag / ld for lag, ld in zip(lags, self.lead))
        self.signals = (Signal("saturated", "", "", "1 when a fin or the propeller limit prevented the force asked for",
                               "saturated"),)

    def __call__(self, t: float, x: Sequence[float], upstream: VelocityCommand) -> FinCommands:
        """Commands (3,): rudder and stern-plane angles (rad), propeller speed (rpm), with the saturation flag."""
        tau = upstream.tau
        rel = self._relative(t, x)
        wanted, flags = allocate_floats(self.model, x[6:9], rel[6:9], tau[0], tau[4], tau[5])
        if self._boost is not None:
            wanted = [min(lim, max(-lim, a + k * (c - a)))
                      for a, c, k, lim in zip(x[12:15], wanted, self._boost, self._limits)]
        out = FinCommands(wanted)
        out.saturated = any(flags)
        return out

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        """``saturated`` (0 or 1) at each sample."""
        return {"saturated": np.array([float(getattr(v, "saturated", False)) for v in values], dtype=float)}
