"""The library's statements compiled by Numba: one decorator, so that no equation is retyped for speed.

:func:`statement` compiles a plain-float function of the library with Numba (cached on disk, inlined
into any compiled caller, NumPy's float error model). Two uses, one source:

* the compiled kernels of sweeps call what it returns, inlined: the vectoriser sees the arithmetic as
  if it were written in the kernel (:mod:`auvtrack.sweeps._kernel_numba`);
* the single-run path calls the compiled function directly where that is faster than Python
  (:mod:`auvtrack.vehicles.forces`: one call of about a microsecond instead of straight-line Python),
  or the original (``.py_func``) where the function is so small that the call itself would dominate
  (:mod:`auvtrack.kinematics.products`).
"""

from __future__ import annotations

from collections.abc import Callable

from numba import njit

from auvtrack.simulation.compiled_cache import freshen

__all__ = ["statement"]

freshen()  # before anything compiled is loaded from the disk cache


def statement(function: Callable) -> Callable:
    """``function`` compiled by Numba (cached, inlined into compiled callers, NumPy's float error model).

    The first call in a process makes sure no cache holds code of an older edit of any compiled file
    (:func:`auvtrack.simulation.compiled_cache.freshen`).
    """
    freshen()
    return njit(cache=True, error_model="numpy", inline="always")(function)
