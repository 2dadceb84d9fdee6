"""The protocols of the parts of a closed loop: plants, controller stages, the law's reference.

Everything the integrator sees is one function ``f(t, x)``: the
:class:`~auvtrack.simulation.loop.ClosedLoop` composes a :class:`Plant` (the vehicle in
its environment), the kinematic law (:class:`~auvtrack.kinematics.law.KinematicController`,
eq. 19-38) and optional :class:`Stage` objects between them (a velocity
controller, thrust allocation). The shape follows python-control's
``NonlinearIOSystem`` (``updfcn(t, x, u, params)``, ``outfcn``) and its
``interconnect``, reduced to the one chain this library needs::

    x --plant.measure--> (eta, nu_r) --law--> Command --stage 1--> ... --stage n--> u --plant.rhs--> dx/dt

Conventions every plant keeps:

* the state starts with the pose ``eta = x[:6]`` of the body origin (inertial
  NED, zyx Euler; m, rad), so the gimbal-lock stop reads theta at ``x[4]``;
* ``measure(x)`` gives ``eta`` and ``nu_r``, the body velocities relative to
  the water (body axes). A plant without velocity states (the kinematic one)
  reports zeros: the lecture's assumption for the unactuated velocities, the
  only entries the law reads. A plant whose state holds the velocity over
  ground (so that nu_r needs the current at that instant) may also offer
  ``measure_at(t, x)``, which the loop's outputs prefer;
* ``rhs`` and ``measure`` take and return plain sequences of floats (the fast
  path of the integrator); ``outputs`` works on stacks of samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

from numpy.typing import NDArray

from auvtrack.signals import Signal

__all__ = ["Plant", "Stage", "Current"]


@runtime_checkable
class Current(Protocol):
    """A sea current: the water's velocity over ground, inertial NED axes, m/s."""

    def __call__(self, t: Any) -> tuple:
        """``(vx, vy, vz)`` at ``t`` (a float gives floats, an array of shape (n,) gives arrays)."""
        ...

    def rate(self, t: float) -> tuple[float, float, float]:
        """Its time derivative at ``t``, m/s^2."""
        ...

    def describe(self) -> list:
        """The velocity as written in a scenario file."""
        ...


@runtime_checkable
class Plant(Protocol):
    """A vehicle model ``dx/dt = f(t, x, u)``.

    Attributes
    ----------
    state_names : tuple of str
        Names of the states, in order; the first six are
        ``("x", "y", "z", "phi", "theta", "psi")``.
    input_names : tuple of str
        Names of the entries of ``u``.
    signals : tuple of Signal
        What :meth:`outputs` returns, with units and frames.
    """

    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    signals: tuple[Signal, ...]

    def initial_state(self, pose: Sequence[float]) -> list[float]:
        """The state at t = 0 for the body pose ``pose`` (6,), inertial, m and rad."""
        ...

    def measure(self, x: Sequence[float]) -> tuple[Sequence[float], Sequence[float]]:
        """``(eta, nu_r)``: pose (6,), inertial, and velocity relative to the water (6,), body axes."""
        ...

    def rhs(self, t: float, x: Sequence[float], u: Sequence[float]) -> list[float]:
        """dx/dt, same length as ``x``, for the input ``u`` (len(input_names),)."""
        ...

    def outputs(self, t: NDArray, states: NDArray, inputs: NDArray) -> dict[str, NDArray]:
        """Signals at samples: ``t`` (n,), ``states`` (n, nx), ``inputs`` (n, nu) -> arrays of shape (n,)."""
        ...


@runtime_checkable
class Stage(Protocol):
    """A controller between the kinematic law and the plant (velocity control, allocation).

    The first stage of a chain receives the law's
    :class:`~auvtrack.kinematics.law.Command` (V_adt, V_adr, errors, current) and
    each later one the output of the stage before it; the last stage's
    output is the plant's input ``u``. A stage may ask the law for more
    (its exact rates) through the controller it was built with.

    Attributes
    ----------
    signals : tuple of Signal
        What :meth:`outputs` returns.
    """

    signals: tuple[Signal, ...]

    def __call__(self, t: float, x: Sequence[float], upstream: Any) -> Any:
        """This stage's output at time ``t`` (s) for the plant state ``x``."""
        ...

    def outputs(self, t: NDArray, states: NDArray, values: list) -> dict[str, NDArray]:
        """Signals at samples, from the stage's outputs ``values`` (one per sample)."""
        ...
