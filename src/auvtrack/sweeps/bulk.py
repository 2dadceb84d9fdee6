"""The runs of a chunk packed for a compiled kernel in bulk, without building a scenario per run.

When every varied key is one whose place in a kernel's packed arrays is known
(:data:`BULK_KEYS`), the base scenario is built and validated once through the
loader, packed once, and each run's values are written into copies of those
arrays by array operations. Each value is checked by the same rules the loader
applies to that key (vectorised: finite, within the magnitudes every number
obeys, the initial pitch within +-89.9 deg, a gain > 0); a run failing them is
left to the loader, which gives the exact message (an ``invalid`` row).

Tests hold the rows of this path to those of the per-run loader path.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvtrack.errors import ConfigError
from auvtrack.rules import MAX_MAGNITUDE, MIN_MAGNITUDE
from auvtrack.scenario.reader import from_document
from auvtrack.sweeps.spec import SweepSpec

__all__ = ["BULK_KEYS", "Plan", "plan", "packed_runs", "kernels", "kernel_for"]

#: The keys the bulk path writes straight into the packed arrays: dotted key to its number of components.
BULK_KEYS = {"current.velocity": 3, "initial.position": 3, "initial.attitude": 3, "controller.gain": None}
_PITCH_LIMIT = math.radians(89.9)


@dataclass(frozen=True)
class Plan:
    """A base scenario packed once for a compiled kernel.

    Attributes
    ----------
    kernel : module
        :mod:`~auvtrack.sweeps.kernel` or :mod:`~auvtrack.sweeps.dynamic_kernel`: ``pack``,
        ``SLOTS``, ``set_gain``, ``integrate_batch``, ``OUTPUTS``.
    scenario : Scenario
        The base: the sweep's document with its own values (every run differs
        from it only in bulk keys).
    x0, ip, fp : ndarray
        Its packed arrays, shapes (nx,), (N_IP,), (N_FP,).
    """

    kernel: Any
    scenario: Any
    x0: NDArray
    ip: NDArray
    fp: NDArray


def kernels() -> tuple:
    """The compiled kernels, in the order they are tried: modules with ``supports``, ``pack``, ..."""
    from auvtrack.sweeps import autopilot_kernel, dynamic_kernel, fin_kernel, kernel

    return (kernel, dynamic_kernel, fin_kernel, autopilot_kernel)


def kernel_for(scenario) -> Any:
    """The kernel module that makes this scenario, or None (then :func:`~auvtrack.simulate` does)."""
    for module in kernels():
        if module.available() and module.supports(scenario) is None:
            return module
    return None


def plan(spec: SweepSpec) -> Plan | None:
    """The bulk plan of a sweep, or None when a varied key or the scenario needs the per-run path."""
    for v in spec.vary:
        if v.key not in BULK_KEYS or v.size != BULK_KEYS[v.key]:
            return None
    try:
        scenario = from_document(spec.base, spec.name)
    except ConfigError:
        return None
    module = kernel_for(scenario)
    if module is None:
        return None
    if any(v.key not in module.SLOTS and not (v.key == "controller.gain" and hasattr(module, "set_gain"))
           for v in spec.vary):
        return None  # a key this kernel does not write in bulk (none of the autopilot's): each run packed alone
    x0, ip, fp = module.pack(scenario)
    from auvtrack.sweeps._water_numba import PLANT_WATER

    if ip[PLANT_WATER] != 0 and any(v.key == "current.velocity" for v in spec.vary):
        return None  # its packed water holds the current with the rest: each run packed on its own
    return Plan(module, scenario, x0, ip, fp)


def _valid_numbers(values: NDArray) -> NDArray:
    """Per row: every entry finite and within the magnitudes the loader accepts (``check_magnitude``)."""
    a = np.abs(values)
    ok = np.isfinite(values) & (a <= MAX_MAGNITUDE) & ((a == 0) | (a >= MIN_MAGNITUDE))
    return ok.reshape(len(values), -1).all(axis=1)


def packed_runs(p: Plan, spec: SweepSpec, indices: Sequence[int],
                values: Sequence[dict[str, Any]]) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The packed arrays of runs ``indices`` (their varied ``values``) and which passed the loader's checks.

    Returns
    -------
    x0 : ndarray, shape (n, nx)
    ip : ndarray, shape (n, N_IP)
    fp : ndarray, shape (n, N_FP)
    ok : ndarray of bool, shape (n,)
        False for a run whose values the loader might refuse: it must be made
        through :meth:`SweepSpec.scenario` (and its row is then ``invalid`` or a
        per-run one).
    """
    n = len(indices)
    x0 = np.repeat(p.x0[None], n, 0)
    ip = np.repeat(p.ip[None], n, 0)
    fp = np.repeat(p.fp[None], n, 0)
    ok = np.ones(n, bool)
    for v in spec.vary:
        column = np.array([row[v.key] for row in values], dtype=float).reshape(n, -1)
        ok &= _valid_numbers(column)
        if v.key == "controller.gain":
            g = column[:, 0]
            ok &= g > 0
            p.kernel.set_gain(p.scenario, fp, np.where(g > 0, g, 1.0))
            continue
        if v.key == "initial.attitude":
            ok &= np.abs(column[:, 1]) < _PITCH_LIMIT
        where, start = p.kernel.SLOTS[v.key]
        target = x0 if where == "x0" else fp
        target[:, start:start + 3] = column
    finish = getattr(p.kernel, "finish", None)
    if finish is not None:  # what follows from the varied values (a fin vehicle's start)
        finish(x0, ip, fp)
    return x0, ip, fp, ok
