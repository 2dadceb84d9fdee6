"""Safe expressions of time for references and currents, with exact derivatives.

A user's string (``"2*sin(w*t) + 0.1*t"``) is parsed by Python's :mod:`ast`
(which only parses, it runs nothing) and checked against a whitelist: numbers,
``t``, named parameters, ``+ - * / **``, unary minus, and the functions of
:data:`FUNCTIONS`. The tree is translated node by node into SymPy, never
through ``eval``, ``exec``, ``sympify`` or ``parse_expr``. SymPy differentiates
it; :func:`sympy.lambdify` then compiles the validated SymPy tree (not the
user's text) once, to a :mod:`math` function for the integrator and a NumPy one
for arrays.
"""

from __future__ import annotations

import ast
import functools
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NoReturn

import numpy as np
import sympy as sp

from auvtrack.errors import ConfigError, EvaluationError

__all__ = ["T", "FUNCTIONS", "parse", "CompiledVector", "EvaluationError", "MAX_LENGTH"]

T = sp.Symbol("t", real=True)

#: The functions an expression may call, with their number of arguments.
FUNCTIONS: dict[str, tuple[Callable[..., sp.Expr], int]] = {
    "sin": (sp.sin, 1), "cos": (sp.cos, 1), "tan": (sp.tan, 1),
    "asin": (sp.asin, 1), "acos": (sp.acos, 1), "atan": (sp.atan, 1), "atan2": (sp.atan2, 2),
    "sinh": (sp.sinh, 1), "cosh": (sp.cosh, 1), "tanh": (sp.tanh, 1),
    "exp": (sp.exp, 1), "log": (sp.log, 1), "sqrt": (sp.sqrt, 1), "abs": (sp.Abs, 1),
}
CONSTANTS = {"pi": sp.pi, "e": sp.E}
MAX_LENGTH = 1000  #: characters
MAX_DEPTH = 100  #: nesting of the syntax tree
MAX_EXPONENT = 64  #: largest |n| in a constant power ``a ** n``
MAX_NUMBER = 1e15  #: largest |literal|

MAX_CALL_DEPTH = 12  #: functions of t nested in each other: sin(exp(sin(t))) is 3
MAX_COMPILED_NODES = 10_000  #: size of an expression's tree and its derivatives together

_BINARY = {ast.Add: sp.Add, ast.Sub: lambda a, b: a - b, ast.Mult: sp.Mul, ast.Div: lambda a, b: a / b,
           ast.Pow: sp.Pow}
_FLOAT_BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
                 ast.Div: lambda a, b: a / b, ast.Pow: lambda a, b: a ** b}
_MATH: dict[str, Callable[..., float]] = {
    "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin, "acos": math.acos,
    "atan": math.atan, "atan2": math.atan2, "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh,
    "exp": math.exp, "log": math.log, "sqrt": math.sqrt, "abs": abs}


def _describe(node: ast.AST, text: str) -> str:
    piece = ast.get_source_segment(text, node) or type(node).__name__
    return piece if len(piece) <= 40 else piece[:37] + "..."


def _symbolic(v: float | sp.Expr) -> sp.Expr:
    """A folded constant as SymPy: whole numbers exact (``t**2`` stays ``t**2``), others as Float."""
    if not isinstance(v, float):
        return v
    if v.is_integer() and abs(v) < 2**53:
        return sp.Integer(int(v))
    return sp.Float(v)


def parse(text, key: str, parameters: Mapping[str, float] | None = None) -> sp.Expr:
    """Parse one expression of ``t``.

    Parts without ``t`` are computed at once in floating point, so that every
    constant is a float (``10**64**...`` is refused as out of range instead of
    being built as an exact integer of millions of digits); functions of ``t``
    may be nested :data:`MAX_CALL_DEPTH` deep; the derivatives are bounded by
    :class:`CompiledVector`. Every expression is thus accepted or refused in
    well under a second.

    Parameters
    ----------
    text : str or number
        The expression; a number is taken as a constant.
    key : str
        Setting name for error messages (``"reference.x"``).
    parameters : mapping of str to float, optional
        Named constants usable in the expression.

    Returns
    -------
    sympy.Expr

    Raises
    ------
    ConfigError
        Naming the key and the offending piece.
    """
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ConfigError(key, f"expected a number or an expression string in t, got {text!r}")
    if not isinstance(text, str):
        if not math.isfinite(text) or abs(text) > 1e300:
            raise ConfigError(key, f"must be finite, got {text}")
        return sp.Float(text) if isinstance(text, float) else sp.Integer(text)
    if len(text) > MAX_LENGTH:
        raise ConfigError(key, f"expression too long ({len(text)} characters, at most {MAX_LENGTH})")
    if not text.strip():
        raise ConfigError(key, "empty expression")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ConfigError(key, f"invalid expression {text!r}: {exc.msg}") from None
    except (ValueError, RecursionError, MemoryError):
        raise ConfigError(key, "invalid expression") from None
    names = dict(parameters or {})
    return _symbolic(_Translator(text.strip(), key, names).visit(tree.body, 0, 0))


class _Translator:
    """AST to SymPy; subtrees without t are folded to Python floats on the way."""

    def __init__(self, text: str, key: str, parameters: dict[str, float]):
        self.text, self.key, self.parameters = text, key, parameters

    def fail(self, node: ast.AST, why: str) -> NoReturn:
        raise ConfigError(self.key, f"{why}: {_describe(node, self.text)!r}")

    def constant(self, node: ast.AST, compute) -> float:
        try:
            v = compute()
        except OverflowError:
            self.fail(node, "constant out of range (|x| <= 1e300)")
        except ZeroDivisionError:
            self.fail(node, "division by zero in this constant")
        except (ArithmeticError, ValueError):
            self.fail(node, "this constant is outside the function's domain")
        if isinstance(v, complex):
            self.fail(node, "this constant is not a real number")
        v = float(v)
        if not math.isfinite(v) or abs(v) > 1e300:
            self.fail(node, "constant out of range (|x| <= 1e300)")
        return v

    def visit(self, node: ast.AST, depth: int, calls: int):
        if depth > MAX_DEPTH:
            self.fail(node, f"expression nested too deeply (more than {MAX_DEPTH} levels)")
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                return self.fail(node, "only numbers are allowed as constants")
            if not math.isfinite(v) or abs(v) > MAX_NUMBER:
                self.fail(node, f"number out of range (|x| <= {MAX_NUMBER:g})")
            return float(v)
        if isinstance(node, ast.Name):
            if node.id == "t":
                return T
            if node.id in self.parameters:
                return float(self.parameters[node.id])
            if node.id in CONSTANTS:
                return float(CONSTANTS[node.id])
            known = ", ".join(["t", *sorted(self.parameters), *CONSTANTS])
            self.fail(node, f"unknown name (known: {known})")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            inner = self.visit(node.operand, depth + 1, calls)
            return -inner if isinstance(node.op, ast.USub) else inner
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            left = self.visit(node.left, depth + 1, calls)
            right = self.visit(node.right, depth + 1, calls)
            if isinstance(node.op, ast.Pow) and isinstance(right, float) and abs(right) > MAX_EXPONENT:
                self.fail(node, f"exponent too large (a constant exponent must be within +-{MAX_EXPONENT})")
            if isinstance(left, float) and isinstance(right, float):
                return self.constant(node, lambda: _FLOAT_BINARY[type(node.op)](left, right))
            return _BINARY[type(node.op)](_symbolic(left), _symbolic(right))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                return self.fail(node.func, f"unknown function (allowed: {', '.join(FUNCTIONS)})")
            if node.keywords:
                self.fail(node, "keyword arguments are not allowed")
            func, nargs = FUNCTIONS[node.func.id]
            if len(node.args) != nargs:
                self.fail(node, f"{node.func.id} takes {nargs} argument{'s' if nargs > 1 else ''}")
            args = [self.visit(a, depth + 1, calls + 1) for a in node.args]
            if all(isinstance(a, float) for a in args):
                return self.constant(node, lambda: _MATH[node.func.id](*args))
            if calls + 1 > MAX_CALL_DEPTH:
                self.fail(node, f"functions of t nested too deeply (at most {MAX_CALL_DEPTH})")
            return func(*(_symbolic(a) for a in args))
        self.fail(node, "not allowed in an expression")


def _tree_size(expr: sp.Expr, limit: int) -> int:
    """Nodes of ``expr``'s tree, counted up to just past ``limit``."""
    n = 0
    for _ in sp.preorder_traversal(expr):
        n += 1
        if n > limit:
            break
    return n


def _sign(x):
    return math.copysign(1.0, x) if x != 0 else 0.0


def _dirac(x):
    return 0.0


def _heaviside(x, h=0.5):
    return float(x > 0)


def _dirac_array(x):
    return np.zeros_like(x)


def _heaviside_array(x, h=0.5):
    return np.heaviside(x, h)


#: What lambdify may need beyond math/NumPy after differentiation.
_MATH_EXTRA: dict[str, Callable[..., float]] = {"sign": _sign, "DiracDelta": _dirac, "Heaviside": _heaviside}
_NUMPY_EXTRA: dict[str, Callable[..., Any]] = {"DiracDelta": _dirac_array, "Heaviside": _heaviside_array}


@functools.lru_cache(maxsize=256)
def _compiled(exprs: tuple[sp.Expr, ...], order: int, keys: tuple[str, ...]) -> tuple[tuple[sp.Expr, ...], Any, Any]:
    """``(rows, scalar, array)`` of :class:`CompiledVector`: the expressions and their derivatives up to ``order``
    (values first), and their functions of a float and of an array.

    Made once per process for the same expressions: SymPy's differentiation and ``lambdify`` cost 10-30 ms an
    expression, and a scenario, a sweep's cases or a check build the same reference again and again. (What is
    refused is not kept: ``lru_cache`` keeps no exception.)
    """
    rows: list[sp.Expr] = []
    sizes: list[int] = []
    total, n = 0, len(exprs)
    for k in range(order + 1):
        for i, (expr, key) in enumerate(zip(exprs, keys)):
            if k >= 2:  # a derivative grows about as much as the one before did: refuse before building it
                before, last = sizes[i + (k - 2) * n], sizes[i + (k - 1) * n]
                if total + last * last / max(before, 1) > MAX_COMPILED_NODES:
                    _too_complex(key, k)
            d = sp.diff(rows[i + (k - 1) * n], T) if k else expr
            if d.has(sp.Derivative):
                raise ConfigError(key, f"cannot differentiate {expr} {k} times in closed form")
            sizes.append(_tree_size(d, MAX_COMPILED_NODES))
            total += sizes[-1]
            if total > MAX_COMPILED_NODES:
                _too_complex(key, k)
            rows.append(d)
    try:
        scalar = sp.lambdify(T, rows, modules=[_MATH_EXTRA, "math"])
        array = sp.lambdify(T, rows, modules=[_NUMPY_EXTRA, "numpy"])
    except Exception as exc:  # a SymPy construct the printers do not support
        raise ConfigError(keys[0], f"cannot compile the expression: {exc}") from None
    return tuple(rows), scalar, array


def _too_complex(key: str, k: int) -> NoReturn:
    what = "it" if k == 0 else ("its derivative" if k == 1 else "its second derivative")
    raise ConfigError(key, f"expression too complex: with {what}, more than {MAX_COMPILED_NODES} terms to "
                      "compile; simplify it")


class CompiledVector:
    """Several expressions of t and their derivatives, compiled once.

    Parameters
    ----------
    exprs : sequence of sympy.Expr
        The expressions, in order.
    order : int
        Highest derivative to provide (0, 1 or 2).
    keys : sequence of str
        Setting names, for messages.

    Calling it with a float returns a flat tuple of floats: the values, then
    the first derivatives, then the second; with an array of shape (n,), a
    tuple of arrays of shape (n,).
    """

    def __init__(self, exprs: Sequence[sp.Expr], order: int, keys: Sequence[str]):
        self.exprs, self._scalar, self._array = _compiled(tuple(exprs), order, tuple(keys))
        self.size = len(exprs)
        self._keys = tuple(keys)

    def __call__(self, t):
        if isinstance(t, (float, int)):
            try:
                return tuple(float(v) for v in self._scalar(float(t)))  # a complex value is a TypeError
            except (ArithmeticError, ValueError, TypeError) as exc:
                raise EvaluationError(self._keys[self._culprit(float(t))], float(t), exc) from None
        t = np.asarray(t, dtype=float)
        with np.errstate(all="ignore"):
            return tuple(np.broadcast_to(np.asarray(v, dtype=float), t.shape) for v in self._array(t))

    def _culprit(self, t: float) -> int:
        """Index (mod size) of the first expression that is not finite at ``t``, found symbolically."""
        for i, expr in enumerate(self.exprs):
            value = expr.subs(T, t).evalf()
            if not (value.is_real and value.is_finite):
                return i % self.size
        return 0

    def check_finite(self, times: Sequence[float], keys: Sequence[str]) -> None:
        """Refuse expressions that are not finite (or not defined) at some of ``times``."""
        for t in times:
            try:
                values = self(float(t))
            except EvaluationError as exc:
                raise ConfigError(exc.key, exc.why) from None
            for i, v in enumerate(values):
                if not math.isfinite(v):
                    order = i // self.size
                    what = ("value", "first derivative", "second derivative")[order]
                    raise ConfigError(keys[i % self.size], f"{what} is not finite at t = {t:g}")
