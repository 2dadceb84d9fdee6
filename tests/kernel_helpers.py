"""Shared checks of the compiled sweep kernels against simulate."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvtrack
from auvtrack.sweeps import kernel
from auvtrack.sweeps._kernel_numba import vectorised


def assert_compiled_run_is_simulates(sc: auvtrack.Scenario, pack, atol: float = 1e-6, exact: float = 1e-14) -> dict:
    """One run of ``sc`` packed by ``pack`` in the kernel: SciPy's steps, E's final position and metrics.

    A kernel that sums as SciPy does, through the same BLAS calls, on a right-hand side that is Python's
    bit for bit (the vehicles', and the kinematic law evaluated run by run: angles controlled, waypoints,
    moving water) takes the same steps to the last digit, and its E ends within 1e-14 m of simulate's,
    whatever ``atol`` says (the last sample is the dense output's, which ``OdeSolution`` evaluates for a
    step's samples together, as one matrix product, and the kernel one by one). The vectorised kinematic
    block (E's position alone on a spiral) keeps ``atol``; ``exact`` replaces 1e-14 where a run is known to
    end a few hundred ulps apart (same steps, same nfev) when NumPy's and SciPy's OpenBLAS builds choose
    different kernels. Returns the kernel's outputs
    (:data:`~auvtrack.sweeps.kernel.OUTPUTS`) and the metrics of simulate.
    """
    alone = auvtrack.simulate(sc)
    x0, ip, fp = pack(sc)
    if not vectorised(ip):
        atol = min(atol, exact)
    out = dict(zip(kernel.OUTPUTS, kernel.integrate_batch(x0[None], ip[None], fp[None])[0]))
    assert out["status"] == 0 and out["t_end"] == sc.simulation.t_final
    assert (out["nfev"], out["steps"]) == (alone.nfev, alone.steps)
    np.testing.assert_allclose([out["xe_end"], out["ye_end"], out["ze_end"]],
                               [alone["xe"][-1], alone["ye"][-1], alone["ze"][-1]], rtol=0, atol=atol)
    m = alone.metrics()
    assert out["pos_final"] == pytest.approx(m["position_error_m"]["final"], rel=1e-6, abs=1e-12)
    assert out["pos_max"] == pytest.approx(m["position_error_m"]["max_last_90pct"], rel=1e-6, abs=1e-12)
    return {**out, "metrics": m}


def unlimited(sc):
    """The scenario's Python loop and packed arrays with the thrust limits removed (both take B^+ tau)."""
    from auvtrack.sweeps import dynamic_kernel
    from auvtrack.sweeps._dynamic_numba import ALLOC

    loop = sc.closed_loop()
    alloc = loop.stages[1]
    alloc._bounds = tuple((-math.inf, math.inf) for _ in alloc._bounds)
    x0, ip, fp = dynamic_kernel.pack(sc)
    fp[ALLOC + 96:ALLOC + 112] = np.repeat([-np.inf, np.inf], 8)
    return loop, x0, ip, fp
