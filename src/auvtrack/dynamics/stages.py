"""The controller stages of the dynamic cascade: velocity control (D1-D3) and thrust allocation.

Between the kinematic law (eq. 37-38) and the :class:`~auvtrack.dynamics.plant.DynamicPlant`::

    Command --VelocityStage--> VelocityCommand (tau, V_adr) --AllocationStage--> thrust commands f

:class:`VelocityStage` evaluates the computed-torque law on the controller's
model (which may differ from the plant's: ``VehicleModel.scaled``);
:class:`AllocationStage` turns tau into thrusts within their limits with
:class:`~auvtrack.dynamics.allocation.Allocator` (least norm when feasible, bounded
least squares otherwise, flagged as saturated). Both follow the
:class:`~auvtrack.simulation.blocks.Stage` protocol.
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import mul
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from auvtrack.checks.steering import MAX_CONDITION
from auvtrack.dynamics import velocity_law
from auvtrack.dynamics.basis import check_basis, force_basis, velocity_gains
from auvtrack.errors import ConfigError, NotRealizableError
from auvtrack.kinematics.actuation import VELOCITY_NAMES
from auvtrack.kinematics.law import water_along
from auvtrack.signals import Signal

__all__ = ["VelocityCommand", "VelocityStage", "ForceStage", "Thrusts", "AllocationStage"]

class VelocityCommand(NamedTuple):
    """Output of :class:`VelocityStage` at one instant.

    Attributes
    ----------
    tau : list of 6 float
        Generalised force asked for, body axes, N and N m about O.
    v_adr : list of k float
        V_adr (eq. 38): the actuated velocities relative to the water commanded.
    """

    tau: list
    v_adr: list


class VelocityStage:
    """Computed torque (D1-D3): tau that makes nu_r[ha] track V_adr with the error decaying at K_v.

    It evaluates the kinematic law itself (eq. 37-38 and their rates, in one compiled statement), so
    the loop hands it no Command (``reads_command``).

    Parameters
    ----------
    law : KinematicController
        The kinematic law: actuation, gains Lambda, the reference (with its
        second derivative) and the current (with its rate).
    model : VehicleModel
        The controller's model (M and ``C nu_r + D nu_r + g``).
    velocity_gain : float or sequence of float
        K_v, 1/s (``controller.velocity_gain``): one, or one per actuated velocity.
    configuration : array_like, shape (6, n), optional
        Thrust configuration matrix; None for an ideal fully actuated vehicle.
    """

    reads_command = False

    def __init__(self, law, model, velocity_gain: float | Sequence[float], configuration=None):
        if getattr(law, "as_printed", False):
            raise ConfigError("controller.as_printed", "the lecture program's law has no exact rate for a dynamic law")
        self.law = law
        self.model = model
        a = law.actuation
        self._act = a.actuated
        self.basis = basis = force_basis(configuration)  # G (6, k): the forces the thrusters make
        self.velocity_gain = tuple(float(v) for v in velocity_gains(velocity_gain, len(self._act)))
        check_basis(a, basis)  # as many forces as actuated velocities
        self._law = velocity_law.DynamicLaw(a, law.gain, self.velocity_gain, model.mass_matrix_inv, basis)  # D1-D3
        lmg = self._law.rest_system()
        if lmg is None or not np.all(np.isfinite(lmg)) or np.linalg.cond(lmg) > MAX_CONDITION:  # scale-free
            raise NotRealizableError("vehicle.thruster", "the thrusters cannot steer the actuated velocities "
                                     f"({a.actuated_names}): L M^-1 G is singular (D3)")
        self._forces = model.forces_list
        self._jet = law.reference.jet
        self._current = law.current
        self._steady = getattr(law.current, "velocity", None)
        self._in_space = getattr(law.current, "varies_in_space", False)
        self.signals = tuple(
            Signal(f"{n}_cmd", "m/s" if i < 3 else "rad/s", "body",
                   f"{n} commanded relative to the water: V_adr (eq. 38) on the actuated entries, NaN elsewhere",
                   f"{n} commanded")
            for i, n in enumerate(VELOCITY_NAMES))

    def __call__(self, t: float, x: Sequence[float], upstream: Any = None) -> VelocityCommand:
        """tau and V_adr at time ``t`` (s) for the plant state ``x`` (eta, nu_r, ...)."""
        eta, nu_r, bias = self.measured(t, x)
        eta_d, deta_d, dd_eta_d = self._jet(t)
        if self._steady is not None:
            vc, dvc = self._steady, (0.0, 0.0, 0.0)
        elif self._in_space:
            vc, dvc = self.water(t, x, eta, nu_r)
        else:
            vc, dvc = self._current(t), self._current.rate(t)
        tau, v_adr, _ = self._law(eta, nu_r, eta_d, deta_d, dd_eta_d, vc, dvc, bias, t)
        return VelocityCommand(tau, v_adr)

    def water(self, t: float, x: Sequence[float], eta: Sequence[float], nu_r: Sequence[float]) -> tuple:
        """``(v_c, dv_c/dt)`` of a current that varies in space, as the law knows it, at O (inertial NED, m/s,
        m/s^2): its value at ``eta[:3]`` and its rate along O's motion ``p' = J1 nu_r + v_c`` (a plant that
        integrates nu_r; :func:`~auvtrack.kinematics.law.water_along`). Passed to the compiled law as its
        current and current rate, as a current of time alone is."""
        return water_along(self._current, t, eta, nu_r)

    def measured(self, t: float, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float], list[float]]:
        """``(eta, nu_r, n)`` the law reads from the state: pose, velocity relative to the water and the bias
        ``n = C nu_r + D nu_r + g`` of the controller's model (6 each). Here ``x = (eta, nu_r, ...)``; a plant
        with another state overrides this."""
        eta, nu_r = x[:6], x[6:12]
        return eta, nu_r, self._forces(eta, nu_r)

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        """``u_cmd ... r_cmd``: V_adr on the actuated entries, NaN on the others, shape (n,) each."""
        cmd = np.full((len(t), 6), np.nan)
        if values:
            cmd[:, list(self._act)] = np.array([v.v_adr for v in values], dtype=float).reshape(len(t), -1)
        return {f"{n}_cmd": cmd[:, i] for i, n in enumerate(VELOCITY_NAMES)}


class ForceStage:
    """The last stage of an ideal vehicle without thrusters: tau itself is the plant's input."""

    signals: tuple[Signal, ...] = ()

    def __call__(self, t: float, x: Sequence[float], upstream: VelocityCommand) -> list[float]:
        """tau (6,), body axes, N and N m."""
        return list(upstream.tau)

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        return {}


class Thrusts(list):
    """Thrust commands (a list of n floats, N) that also say whether the limits cut the request.

    Attributes
    ----------
    saturated : bool
        True when ``B f`` differs from the tau asked for (within its projection on the range of B).
    """

    saturated: bool = False


class AllocationStage:
    """Thrust commands for the tau asked by :class:`VelocityStage`, within the thrusters' limits.

    Parameters
    ----------
    allocator : Allocator
        B, limits and weights of the vehicle's thrusters.
    """

    def __init__(self, allocator):
        self.allocator = allocator
        n = allocator.matrix.shape[1]
        # The allocator's first step on floats: the least-norm f = B^+ tau, kept when within the limits.
        self._pinv = allocator.pseudo_inverse.tolist()
        self._bounds = tuple(zip(allocator.lower.tolist(), allocator.upper.tolist()))
        self.names = tuple(f"thrust_{i + 1}" for i in range(n))
        self.signals = (Signal("saturated", "", "", "1 when the thrust limits prevented the tau asked for",
                               "saturated"),)

    def __call__(self, t: float, x: Sequence[float], upstream: VelocityCommand) -> Thrusts:
        """Thrust commands (n,), N, with the saturation flag."""
        tau = upstream.tau
        f = [sum(map(mul, row, tau)) for row in self._pinv]
        if all(lo <= fi <= hi for fi, (lo, hi) in zip(f, self._bounds)):
            return Thrusts(f)
        allocation = self.allocator(np.asarray(tau, dtype=float))
        out = Thrusts(allocation.forces.tolist())
        out.saturated = bool(allocation.saturated)
        return out

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        """``saturated`` (0 or 1) at each sample."""
        return {"saturated": np.array([float(getattr(v, "saturated", False)) for v in values], dtype=float)}
