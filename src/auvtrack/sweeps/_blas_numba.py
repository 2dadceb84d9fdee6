"""BLAS products for compiled code without reference counting: Numba's own ``np.dot`` calls, made directly.

``np.dot(a, b, out)`` in Numba returns ``out``, which needs Numba's reference counting (NRT); the
integrator is compiled without it (each array view it makes would cost two atomic operations: a
quarter more time for the kinematic sweeps). These intrinsics emit the same call ``np.dot`` emits
(:func:`numba.np.linalg.call_xxgemv`, ``call_xxgemm``, ``call_xxdot``: the BLAS of
``scipy.linalg.cython_blas``, the routines NumPy's ``np.dot`` reaches for the same operands), and
return nothing. Operands: float64 arrays, ``a`` of :func:`gemv` Fortran- or C-ordered, the rest
C-ordered or, for a matrix, Fortran-ordered as NumPy would pass it; shapes are the caller's to get right.
"""

from __future__ import annotations

from numba import types
from numba.core import cgutils
from numba.core.typing import signature
from numba.extending import intrinsic
from numba.np.arrayobj import make_array
from numba.np.linalg import call_xxdot, call_xxgemm, call_xxgemv


@intrinsic
def gemv(typingctx, a, x, out):
    """out = a @ x: ``np.dot(a, x, out)`` for a (m, n) matrix, x (n,), out (m,)."""
    if not (isinstance(a, types.Array) and a.ndim == 2 and a.layout in "CF"):
        return None

    def codegen(context, builder, sig, args):
        m = make_array(sig.args[0])(context, builder, args[0])
        v = make_array(sig.args[1])(context, builder, args[1])
        o = make_array(sig.args[2])(context, builder, args[2])
        shapes = cgutils.unpack_tuple(builder, m.shape)
        call_xxgemv(context, builder, sig.args[0].layout == "C", sig.args[0], shapes, m.data, v.data, o.data)
        return context.get_dummy_value()

    return signature(types.none, a, x, out), codegen


@intrinsic
def gemm(typingctx, a, b, out):
    """out = a @ b: ``np.dot(a, b, out)`` for a (m, k), b (k, n), out (m, n) C-ordered."""
    if not all(isinstance(t, types.Array) and t.ndim == 2 for t in (a, b, out)):
        return None

    def codegen(context, builder, sig, args):
        x, y, o = (make_array(t)(context, builder, v) for t, v in zip(sig.args, args))
        call_xxgemm(context, builder, sig.args[0], cgutils.unpack_tuple(builder, x.shape), x.data,
                    sig.args[1], cgutils.unpack_tuple(builder, y.shape), y.data,
                    sig.args[2], cgutils.unpack_tuple(builder, o.shape), o.data)
        return context.get_dummy_value()

    return signature(types.none, a, b, out), codegen


@intrinsic
def dot(typingctx, x, y):
    """``np.dot(x, y)`` of two vectors (n,): a float."""
    if not (isinstance(x, types.Array) and x.ndim == 1):
        return None

    def codegen(context, builder, sig, args):
        a = make_array(sig.args[0])(context, builder, args[0])
        b = make_array(sig.args[1])(context, builder, args[1])
        n = cgutils.unpack_tuple(builder, a.shape)[0]
        result = cgutils.alloca_once(builder, context.get_value_type(types.float64))
        call_xxdot(context, builder, False, types.float64, n, a.data, b.data, result)
        return builder.load(result)

    return signature(types.float64, x, y), codegen
