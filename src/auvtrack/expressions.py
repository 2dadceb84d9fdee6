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
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NoReturn

import numpy as np
import sympy as sp

from .errors import ConfigError

__all__ = ["T", "FUNCTIONS", "parse", "CompiledVector", "MAX_LENGTH"]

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

_BINARY = {ast.Add: sp.Add, ast.Sub: lambda a, b: a - b, ast.Mult: sp.Mul, ast.Div: lambda a, b: a / b,
           ast.Pow: sp.Pow}


def _describe(node: ast.AST, text: str) -> str:
    piece = ast.get_source_segment(text, node) or type(node).__name__
    return piece if len(piece) <= 40 else piece[:37] + "..."


def parse(text, key: str, parameters: Mapping[str, float] | None = None) -> sp.Expr:
    """Parse one expression of ``t``.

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
        if not math.isfinite(text):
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
    return _Translator(text.strip(), key, names).visit(tree.body, 0)


class _Translator:
    def __init__(self, text: str, key: str, parameters: dict[str, float]):
        self.text, self.key, self.parameters = text, key, parameters

    def fail(self, node: ast.AST, why: str) -> NoReturn:
        raise ConfigError(self.key, f"{why}: {_describe(node, self.text)!r}")

    def visit(self, node: ast.AST, depth: int) -> sp.Expr:
        if depth > MAX_DEPTH:
            self.fail(node, f"expression nested too deeply (more than {MAX_DEPTH} levels)")
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                return self.fail(node, "only numbers are allowed as constants")
            if not math.isfinite(v) or abs(v) > MAX_NUMBER:
                self.fail(node, f"number out of range (|x| <= {MAX_NUMBER:g})")
            return sp.Integer(v) if isinstance(v, int) else sp.Float(v)
        if isinstance(node, ast.Name):
            if node.id == "t":
                return T
            if node.id in self.parameters:
                return sp.Float(self.parameters[node.id])
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            known = ", ".join(["t", *sorted(self.parameters), *CONSTANTS])
            self.fail(node, f"unknown name (known: {known})")
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            inner = self.visit(node.operand, depth + 1)
            return -inner if isinstance(node.op, ast.USub) else inner
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            left = self.visit(node.left, depth + 1)
            right = self.visit(node.right, depth + 1)
            if isinstance(node.op, ast.Pow) and not right.has(T):
                if not right.is_number or abs(float(right)) > MAX_EXPONENT:
                    self.fail(node, f"exponent too large (a constant exponent must be within +-{MAX_EXPONENT})")
            return _BINARY[type(node.op)](left, right)
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                return self.fail(node.func, f"unknown function (allowed: {', '.join(FUNCTIONS)})")
            if node.keywords:
                self.fail(node, "keyword arguments are not allowed")
            func, nargs = FUNCTIONS[node.func.id]
            if len(node.args) != nargs:
                self.fail(node, f"{node.func.id} takes {nargs} argument{'s' if nargs > 1 else ''}")
            return func(*(self.visit(a, depth + 1) for a in node.args))
        self.fail(node, "not allowed in an expression")


def _sign(x):
    return math.copysign(1.0, x) if x != 0 else 0.0


#: What lambdify may need beyond math/NumPy after differentiation.
_MATH_EXTRA: dict[str, Callable[..., float]] = {"sign": _sign, "DiracDelta": lambda x: 0.0,
                                                "Heaviside": lambda x, h=0.5: float(x > 0)}
_NUMPY_EXTRA: dict[str, Callable[..., Any]] = {"DiracDelta": lambda x: np.zeros_like(x),
                                               "Heaviside": lambda x, h=0.5: np.heaviside(x, h)}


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
        rows = []
        for k in range(order + 1):
            for expr, key in zip(exprs, keys):
                d = sp.diff(expr, T, k) if k else expr
                if d.has(sp.Derivative):
                    raise ConfigError(key, f"cannot differentiate {expr} {k} times in closed form")
                rows.append(d)
        self.exprs = tuple(rows)
        self.size = len(exprs)
        try:
            self._scalar = sp.lambdify(T, rows, modules=[_MATH_EXTRA, "math"])
            self._array = sp.lambdify(T, rows, modules=[_NUMPY_EXTRA, "numpy"])
        except Exception as exc:  # a SymPy construct the printers do not support
            raise ConfigError(keys[0], f"cannot compile the expression: {exc}") from None

    def __call__(self, t):
        if isinstance(t, (float, int)):
            return tuple(float(v) for v in self._scalar(float(t)))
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
            except (ValueError, OverflowError, ZeroDivisionError, TypeError) as exc:
                raise ConfigError(keys[self._culprit(t)], f"cannot be evaluated at t = {t:g}: {exc}") from None
            for i, v in enumerate(values):
                if not math.isfinite(v):
                    order = i // self.size
                    what = ("value", "first derivative", "second derivative")[order]
                    raise ConfigError(keys[i % self.size], f"{what} is not finite at t = {t:g}")
