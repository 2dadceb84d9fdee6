"""The values of one varied key: a grid, a uniform or a normal distribution.

A :class:`Vary` validates itself when it is made (by a file's ``[sweep.vary]``
entry, by a constructor call, or by ``dataclasses.replace``), and every refusal
names the entry's full dotted key, ``sweep.vary."KEY"`` (``.uniform`` or
``.normal`` for a distribution's ends).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.scenario.schema import Table
from auvtrack.sweeps.keys import segments

__all__ = ["Vary", "parse_vary", "KINDS", "DISTRIBUTIONS"]

DISTRIBUTIONS = ("uniform", "normal")
#: What a varied key may be: a grid of values, or a distribution to sample.
KINDS = ("grid", *DISTRIBUTIONS)


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _is_number_list(v) -> bool:
    return isinstance(v, (list, tuple)) and bool(v) and all(_is_number(x) for x in v)


def show(value) -> str:
    """A value as the file would write it (a vector as a list)."""
    return repr(list(value)) if isinstance(value, tuple) else repr(value)


@dataclass(frozen=True)
class Vary:
    """One varied key.

    Attributes
    ----------
    key : str
        Dotted scenario key (``"current.velocity"``, ``"vehicle.thruster[0].max_thrust"``).
    kind : str
        ``"grid"``, ``"uniform"`` or ``"normal"``.
    params : tuple
        Grid: its values. Uniform: ``(lo, hi)``. Normal: ``(mean, sd)``. Each
        value a float, or a tuple of floats for a vector key.
    size : int or None
        Number of components of a vector key; None for a scalar.

    Raises
    ------
    ConfigError
        On construction, naming ``sweep.vary."KEY"``: an unknown kind, an empty
        or mixed grid, values that are not finite, ``lo > hi``, ``sd < 0``, a
        vector of the wrong length.
    """

    key: str
    kind: str
    params: tuple
    size: int | None

    def __post_init__(self) -> None:
        segments(self.key, "sweep.vary")
        where = self.where
        if self.kind not in KINDS:
            raise ConfigError(where, f"kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        if self.size is not None and (not isinstance(self.size, int) or isinstance(self.size, bool) or self.size < 1):
            raise ConfigError(where, f"size must be None (a number) or a whole number >= 1, got {self.size!r}")
        if not isinstance(self.params, tuple):
            raise ConfigError(where, f"params must be a tuple, got {type(self.params).__name__}")
        if self.kind == "grid":
            self._check_grid(where)
        else:
            self._check_distribution(f"{where}.{self.kind}")

    def _check_grid(self, where: str) -> None:
        values = self.params
        if not values:
            raise ConfigError(where, "an empty grid: give at least one value")
        if self.size is None:
            if all(_is_number(v) for v in values):
                bad = next((v for v in values if not math.isfinite(v)), None)
                if bad is not None:
                    raise ConfigError(where, f"grid values must be finite, got {show(bad)}")
                return
            if all(isinstance(v, str) for v in values) or all(isinstance(v, bool) for v in values):
                return
            if all(_is_number_list(v) for v in values):
                raise ConfigError(where, "size is None, but the grid values are vectors")
            raise ConfigError(where, "grid values must all be numbers, all lists of numbers, all strings or all "
                              f"true/false, got {_short(values)}")
        if not all(_is_number_list(v) for v in values):
            raise ConfigError(where, f"grid values must all be lists of {self.size} numbers, got {_short(values)}")
        sizes = sorted({len(v) for v in values} | {self.size})
        if len(sizes) != 1:
            raise ConfigError(where, f"wrong shape: grid vectors of different lengths {sizes}")
        bad = next((v for v in values if not all(math.isfinite(x) for x in v)), None)
        if bad is not None:
            raise ConfigError(where, f"grid values must be finite, got {show(bad)}")

    def _check_distribution(self, where: str) -> None:
        first, second = ("lo", "hi") if self.kind == "uniform" else ("mean", "sd")
        if len(self.params) != 2:
            raise ConfigError(where, f"expected ({first}, {second}), got {len(self.params)} values")
        a, b = self.params
        if self.size is None:
            if not (_is_number(a) and _is_number(b)):
                raise ConfigError(where, f"expected [{first}, {second}] as two numbers, got {show(self.params)}")
            pairs = [(float(a), float(b))]
        else:
            if not (_is_number_list(a) and _is_number_list(b)):
                raise ConfigError(where, f"expected [{first}, {second}] as two lists of {self.size} numbers, "
                                  f"got {show(self.params)}")
            if len(a) != len(b):
                raise ConfigError(where, f"wrong shape: {first} has {len(a)} components, {second} {len(b)}")
            if len(a) != self.size:
                raise ConfigError(where, f"wrong shape: size is {self.size}, {first} and {second} have {len(a)} "
                                  "components")
            pairs = [(float(x), float(y)) for x, y in zip(a, b)]
        for i, (x, y) in enumerate(pairs):
            at = "" if self.size is None else f" (component {i})"
            if not (math.isfinite(x) and math.isfinite(y)):
                raise ConfigError(where, f"must be finite{at}, got [{x!r}, {y!r}]")
            if self.kind == "uniform" and x > y:
                raise ConfigError(where, f"impossible range{at}: lo = {x:g} > hi = {y:g}")
            if self.kind == "normal" and y < 0:
                raise ConfigError(where, f"impossible spread{at}: sd = {y:g} < 0")

    @property
    def where(self) -> str:
        """The full dotted key of this entry in a file: ``sweep.vary."KEY"``."""
        return f'sweep.vary."{self.key}"'

    def columns(self) -> list[str]:
        """Column names of this key in ``runs.parquet``: the key, or ``key[i]`` per component."""
        return [self.key] if self.size is None else [f"{self.key}[{i}]" for i in range(self.size)]

    def trial_values(self) -> list[tuple[str, Any]]:
        """Values that must each make a valid scenario, with what they are (for messages)."""
        if self.kind == "grid":
            return [(f"grid value {show(v)}", v) for v in self.params]
        if self.kind == "uniform":
            return [(f"low end {show(self.params[0])}", self.params[0]),
                    (f"high end {show(self.params[1])}", self.params[1])]
        return [(f"mean {show(self.params[0])}", self.params[0])]

    def draw(self, rng: np.random.Generator):
        """A sample of the distribution: float, or tuple of floats for a vector key."""
        a, b = (np.asarray(p, dtype=float) for p in self.params)
        # sd = -0.0 is a spread of nought (NumPy refused it as 'scale < 0': an internal error)
        value = rng.uniform(a, b) if self.kind == "uniform" else rng.normal(a, np.abs(b))
        return float(value) if self.size is None else tuple(float(v) for v in value)


def _short(values) -> str:
    text = show(tuple(values[:4]) if isinstance(values, tuple) else values)
    return text[:-1] + ", ...]" if len(values) > 4 else text


def parse_vary(key: str, value) -> Vary:
    """The :class:`Vary` of one ``[sweep.vary]`` entry of a file: a list (grid) or a distribution table.

    Raises
    ------
    ConfigError
        Naming ``sweep.vary."KEY"``: not a list or a table, a misspelt
        distribution, a wrong shape, values the :class:`Vary` refuses.
    """
    where = f'sweep.vary."{key}"'
    segments(key, where)
    if isinstance(value, list):
        return _grid(key, value, where)
    if not isinstance(value, dict):
        raise ConfigError(where, "expected a list of values (a grid) or {uniform = [lo, hi]} or "
                          f"{{normal = [mean, sd]}}, got {value!r}")
    tab = Table(value, where)
    given = [d for d in DISTRIBUTIONS if tab.has(d)]
    tab.used.update(DISTRIBUTIONS)
    tab.finish()
    if len(given) != 1:
        raise ConfigError(where, "give exactly one of uniform = [lo, hi], normal = [mean, sd]")
    kind = given[0]
    raw = value[kind]
    first, second = ("lo", "hi") if kind == "uniform" else ("mean", "sd")
    if not isinstance(raw, list) or len(raw) != 2:
        raise ConfigError(f"{where}.{kind}", f"expected [{first}, {second}], got {raw!r}")
    a, b = raw
    if _is_number(a) and _is_number(b):
        return Vary(key, kind, (float(a), float(b)), None)
    if _is_number_list(a) and _is_number_list(b):
        if len(a) != len(b):
            raise ConfigError(f"{where}.{kind}", f"wrong shape: {first} has {len(a)} components, {second} {len(b)}")
        return Vary(key, kind, (tuple(float(x) for x in a), tuple(float(x) for x in b)), len(a))
    raise ConfigError(f"{where}.{kind}", f"expected [{first}, {second}] as two numbers or two lists of numbers "
                      f"(per component), got {raw!r}")


def _grid(key: str, values: list, where: str) -> Vary:
    if values and all(_is_number_list(v) for v in values):
        sizes = {len(v) for v in values}
        if len(sizes) != 1:
            raise ConfigError(where, f"wrong shape: grid vectors of different lengths {sorted(sizes)}")
        return Vary(key, "grid", tuple(tuple(float(x) for x in v) for v in values), sizes.pop())
    if values and all(_is_number(v) for v in values):
        return Vary(key, "grid", tuple(values), None)
    return Vary(key, "grid", tuple(values), None)
