"""The library's statements compiled by Numba: one decorator, so that no equation is retyped for speed.

:func:`statement` compiles a plain-float function of the library with Numba (cached on disk, inlined
into the compiled loops that are vectorised, :data:`VECTORISED`; NumPy's float error model). Two uses,
one source:

* the compiled kernels of sweeps call what it returns; in the kinematic block's loop over runs it is
  inlined, so that the vectoriser sees the arithmetic as if it were written in the kernel
  (:mod:`auvtrack.sweeps._kernel_numba`);
* the single-run path calls the compiled function directly where that is faster than Python
  (:mod:`auvtrack.vehicles.forces`: one call of about a microsecond instead of straight-line Python),
  or the original (``.py_func``) where the function is so small that the call itself would dominate
  (:mod:`auvtrack.kinematics.products`).
"""

from __future__ import annotations

from collections.abc import Callable

from numba import njit

from auvtrack.simulation.compiled_cache import freshen

__all__ = ["statement", "called", "VECTORISED", "into_vectorised"]

#: The compiled functions whose loops the compiler vectorises over runs: a statement called in one of them is
#: inlined into it, so that the vectoriser sees its arithmetic (a call stops it). Anywhere else a statement is a
#: call: inlining re-runs Numba's pipeline on the callee at every call site, which made most of the kernels'
#: cold compile, and their run-by-run right-hand sides gain nothing from it.
VECTORISED = frozenset({"kinematic_block"})


def into_vectorised(expr, caller, callee) -> bool:
    """Numba's inlining policy (``njit(inline=...)``) of a statement: inline it into :data:`VECTORISED` only."""
    return caller.func_id.func_qualname in VECTORISED

freshen()  # before anything compiled is loaded from the disk cache


def statement(function: Callable) -> Callable:
    """``function`` compiled by Numba (cached, inlined into :data:`VECTORISED` callers, NumPy's float error model).

    The first call in a process makes sure no cache holds code of an older edit of any compiled file
    (:func:`auvtrack.simulation.compiled_cache.freshen`).
    """
    freshen()
    return njit(cache=True, error_model="numpy", inline=into_vectorised)(function)


def called(function: Callable) -> Callable:
    """``function`` compiled by Numba (cached, NumPy's float error model), called rather than inlined.

    For a statement too large for inlining to pay: one that costs a microsecond where a call costs
    nanoseconds, and that no vectorised loop needs to see through (the dynamic law, the model's
    forces). Numba's inlining re-runs its pipeline on the callee at every call site; a call compiles
    it once.
    """
    freshen()
    return njit(cache=True, error_model="numpy")(function)
