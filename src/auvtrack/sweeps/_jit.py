"""The library's statements compiled for the kernels: one decorator, so that no equation is retyped here.

:func:`statement` compiles a plain-float function of the library (for example
:func:`auvtrack.kinematics.products.rotate`) with Numba, inlined into the kernel that calls it
(``inline="always"``: the vectoriser then sees its arithmetic as if written in the kernel).
Python keeps calling the original; the kernels call what this returns.
"""

from __future__ import annotations

from collections.abc import Callable

from numba import njit

__all__ = ["statement"]


def statement(function: Callable) -> Callable:
    """``function`` compiled by Numba for the kernels (cached, inlined, NumPy's float error model)."""
    return njit(cache=True, error_model="numpy", inline="always")(function)
