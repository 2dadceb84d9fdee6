"""The ``[sweep]`` table: which scenario keys vary, over a grid or a distribution.

A sweep is ``n_grid * runs`` runs. Run ``K`` is grid point ``K // runs`` (the
product of the grid lists, the last list varying fastest) and sample
``K % runs`` of the distributions. Sample ``s`` is drawn from its own stream,
``numpy.random.SeedSequence(seed, spawn_key=(s,))`` (the ``s``-th child of
``SeedSequence(seed).spawn``), so that run ``K`` can be re-made alone, in any
chunk, on any worker; every grid point sees the same draws (common random
numbers), so that grid points are compared on the same currents and starts.

A run's values override the parsed TOML document at their dotted keys, and the
run's scenario is built from that document by the same loader as a file, so
that every run is validated exactly like a file.
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import Scenario, from_document
from auvtrack.scenario.schema import Table

__all__ = ["Vary", "SweepSpec", "parse_sweep", "set_key", "get_key", "MAX_RUNS"]

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_-]*)((?:\[\d+\])*)$")
_MISSING = object()
DISTRIBUTIONS = ("uniform", "normal")
#: Most runs one sweep may have (at about 2-10 ms a run, an hour or more of work).
MAX_RUNS = 1_000_000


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
    """

    key: str
    kind: str
    params: tuple
    size: int | None

    @property
    def where(self) -> str:
        return f'sweep.vary."{self.key}"'

    def columns(self) -> list[str]:
        """Column names of this key in ``runs.parquet``: the key, or ``key[i]`` per component."""
        return [self.key] if self.size is None else [f"{self.key}[{i}]" for i in range(self.size)]

    def trial_values(self) -> list[tuple[str, Any]]:
        """Values that must each make a valid scenario, with what they are (for messages)."""
        if self.kind == "grid":
            return [(f"grid value {_show(v)}", v) for v in self.params]
        if self.kind == "uniform":
            return [(f"low end {_show(self.params[0])}", self.params[0]),
                    (f"high end {_show(self.params[1])}", self.params[1])]
        return [(f"mean {_show(self.params[0])}", self.params[0])]

    def draw(self, rng: np.random.Generator):
        """A sample of the distribution: float, or tuple of floats for a vector key."""
        a, b = (np.asarray(p, dtype=float) for p in self.params)
        value = rng.uniform(a, b) if self.kind == "uniform" else rng.normal(a, b)
        return float(value) if self.size is None else tuple(float(v) for v in value)


@dataclass(frozen=True)
class SweepSpec:
    """A validated ``[sweep]`` table together with the scenario document it varies.

    Attributes
    ----------
    base : dict
        The scenario document without its ``[sweep]`` table.
    name : str
        Scenario name (file stem or built-in name).
    vary : tuple of Vary
        In the order of the file.
    runs : int
        Samples of the distributions per grid point (1 for a pure grid).
    seed : int
        Root of the random streams.
    """

    base: dict
    name: str
    vary: tuple[Vary, ...]
    runs: int = 1
    seed: int = 0

    @property
    def grid(self) -> tuple[Vary, ...]:
        return tuple(v for v in self.vary if v.kind == "grid")

    @property
    def random(self) -> tuple[Vary, ...]:
        return tuple(v for v in self.vary if v.kind != "grid")

    @property
    def n_grid(self) -> int:
        return math.prod(len(v.params) for v in self.grid)

    @property
    def total(self) -> int:
        """Number of runs of the sweep."""
        return self.n_grid * self.runs

    def columns(self) -> list[str]:
        """Names of the varied-value columns, in file order."""
        return [c for v in self.vary for c in v.columns()]

    def values(self, k: int) -> dict[str, Any]:
        """The varied values of run ``k``: dotted key to value (float, str, or tuple for a vector)."""
        if not isinstance(k, int) or isinstance(k, bool) or not 0 <= k < self.total:
            raise ConfigError("sweep", f"run index must be a whole number in 0 .. {self.total - 1}, got {k!r}")
        g, s = divmod(k, self.runs)
        out: dict[str, Any] = {}
        grid = self.grid
        sizes = [len(v.params) for v in grid]
        for v, n, stride in zip(grid, sizes, _strides(sizes)):
            out[v.key] = v.params[(g // stride) % n]
        if self.random:
            rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(s,)))
            for v in self.random:
                out[v.key] = v.draw(rng)
        return {v.key: out[v.key] for v in self.vary}

    def row_values(self, k: int, values: dict[str, Any] | None = None) -> dict[str, Any]:
        """The varied values of run ``k`` (or the given ``values(k)``) as columns: vectors split into components."""
        row: dict[str, Any] = {}
        for v, value in zip(self.vary, (self.values(k) if values is None else values).values()):
            row.update(zip(v.columns(), [value] if v.size is None else value))
        return row

    def document(self, k: int) -> dict:
        """The scenario document of run ``k``: the base with the run's values set."""
        return with_values(self.base, self.values(k))

    def scenario(self, k: int) -> Scenario:
        """Build run ``k``'s scenario through the loader (validated like a file).

        Raises
        ------
        ConfigError
            The run's values make an invalid scenario (e.g. a normal sample of
            a gain below zero).
        """
        scenario = from_document(self.document(k), self.name)
        if not isinstance(scenario, Scenario):
            raise ConfigError("controller.type", "a [sweep] varies scenarios of the kinematic law (the default "
                              "controller.type = 'kinematic'), not of an autopilot")
        return scenario

    def describe(self) -> str:
        """One line for ``auvtrack check``: the size of the sweep and what varies."""
        parts = []
        for v in self.vary:
            shape = "" if v.size is None else f", {v.size} components"
            what = f"grid of {len(v.params)}" if v.kind == "grid" else v.kind
            parts.append(f"{v.key} ({what}{shape})")
        return (f"sweep: {self.n_grid} grid point(s) x {self.runs} sample(s) = {self.total} runs, seed {self.seed}; "
                f"varied: {', '.join(parts)}")

    def check(self) -> None:
        """Refuse a varied key or value that cannot make a valid scenario, before anything runs.

        Each grid value, each end of a uniform and each mean of a normal is
        set alone into the base document, which must then load.
        """
        from_document(with_values(self.base, {}), self.name)
        for v in self.vary:
            current = get_key(self.base, v.key, v.where)
            if current is not _MISSING and isinstance(current, list) and _is_number_list(current):
                if v.size != len(current):
                    given = "a number" if v.size is None else f"{v.size} components"
                    raise ConfigError(v.where, f"wrong shape: {v.key} is a list of {len(current)} numbers in the "
                                      f"scenario, the sweep gives {given}")
            elif current is not _MISSING and _is_number(current) and v.size is not None:
                raise ConfigError(v.where, f"wrong shape: {v.key} is a number in the scenario, the sweep gives "
                                  f"{v.size} components")
            for what, value in v.trial_values():
                document = with_values(self.base, {v.key: value})
                try:
                    from_document(document, self.name)
                except ConfigError as exc:
                    if exc.key == v.key and exc.message.startswith("unknown key"):
                        raise ConfigError(v.where, exc.message) from None
                    detail = exc.message if exc.key == v.key else str(exc)
                    raise ConfigError(v.where, f"{detail} (with its {what})") from None


def _strides(sizes: list[int]) -> list[int]:
    strides, acc = [], 1
    for n in reversed(sizes):
        strides.append(acc)
        acc *= n
    return strides[::-1]


def _show(value) -> str:
    return repr(list(value)) if isinstance(value, tuple) else repr(value)


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_number_list(v) -> bool:
    return isinstance(v, list) and bool(v) and all(_is_number(x) for x in v)


def _segments(key: str, where: str) -> list[str | int]:
    if not isinstance(key, str) or not key:
        raise ConfigError(where, "expected a dotted scenario key such as \"controller.gain\"")
    out: list[str | int] = []
    for part in key.split("."):
        m = _SEGMENT.match(part)
        if not m:
            raise ConfigError(where, f"not a dotted scenario key: {part!r} (expected e.g. \"controller.gain\" or "
                              "\"vehicle.thruster[0].max_thrust\")")
        out.append(m.group(1))
        out.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    if out[0] == "sweep":
        raise ConfigError(where, "the [sweep] table itself cannot be varied")
    return out


def get_key(document: dict, key: str, where: str = "sweep.vary"):
    """The value at a dotted key of a document, or a sentinel when absent."""
    node: Any = document
    for seg in _segments(key, where):
        if isinstance(seg, int):
            if not isinstance(node, list) or seg >= len(node):
                return _MISSING
            node = node[seg]
        elif isinstance(node, dict) and seg in node:
            node = node[seg]
        else:
            return _MISSING
    return node


def set_key(document: dict, key: str, value, where: str = "sweep.vary") -> None:
    """Set ``value`` at a dotted key of ``document`` in place, creating missing tables.

    Raises
    ------
    ConfigError
        A part of the key names something that is not a table (or a list, for ``[i]``).
    """
    segs = _segments(key, where)
    node: Any = document
    for i, seg in enumerate(segs):
        last = i == len(segs) - 1
        shown = key if last else ".".join(str(s) for s in segs[: i + 1])
        if isinstance(seg, int):
            if not isinstance(node, list) or seg >= len(node):
                raise ConfigError(where, f"{shown}: no entry [{seg}] in the scenario")
        elif not isinstance(node, dict):
            raise ConfigError(where, f"{shown}: its parent is not a table in the scenario")
        if last:
            node[seg] = list(value) if isinstance(value, tuple) else value
        else:
            if isinstance(seg, str) and seg not in node:
                node[seg] = {}
            node = node[seg]


def with_values(base: dict, values: dict[str, Any]) -> dict:
    """A copy of ``base`` with each dotted key set to its value.

    The tables and lists on the path to each key are copied; the rest is
    shared with ``base``, which is never changed (the loader only reads).
    """
    document = dict(base)
    for key, value in values.items():
        node: Any = document
        for seg in _segments(key, f'sweep.vary."{key}"')[:-1]:
            try:
                child = node[seg]
            except (KeyError, IndexError, TypeError):
                break  # set_key names what is missing
            if not isinstance(child, (dict, list)):
                break
            node[seg] = child = copy.copy(child)
            node = child
        set_key(document, key, value, f'sweep.vary."{key}"')
    return document


def parse_sweep(document: dict, name: str = "scenario", *, check: bool = True) -> SweepSpec:
    """Read and validate the ``[sweep]`` table of a scenario document.

    Parameters
    ----------
    document : dict
        A parsed scenario file holding a ``[sweep]`` table.
    name : str
        Scenario name for the runs.
    check : bool
        Also load a scenario for each grid value, uniform end and normal mean
        (:meth:`SweepSpec.check`).

    Raises
    ------
    ConfigError
        One line naming the key: no ``[sweep]``, misspelt key, wrong type,
        impossible range, wrong shape, a value the scenario refuses.
    """
    if "sweep" not in document:
        raise ConfigError("sweep", "missing: the scenario has no [sweep] table")
    table = Table(document["sweep"], "sweep")
    table.used.update(("vary", "runs", "seed"))
    table.finish()  # a misspelt key first ("rnus"), not the "runs: missing" it would otherwise cause
    vary_table = table.table("vary", required=True)
    items = tuple(_vary(key, value) for key, value in vary_table.data.items())
    if not items:
        raise ConfigError("sweep.vary", "empty: give at least one key to vary")
    has_random = any(v.kind != "grid" for v in items)
    if table.has("runs"):
        runs = table.raw("runs")
        if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
            raise ConfigError("sweep.runs", f"expected a whole number >= 1, got {runs!r}")
        if not has_random:
            raise ConfigError("sweep.runs", "given, but no key in [sweep.vary] has a distribution to sample "
                              "(omit runs for a pure grid)")
    elif has_random:
        raise ConfigError("sweep.runs", "missing: the number of samples of the distributions (per grid point)")
    else:
        runs = 1
    seed = table.raw("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise ConfigError("sweep.seed", f"expected a whole number >= 0, got {seed!r}")
    table.finish()
    base = {k: v for k, v in document.items() if k != "sweep"}
    spec = SweepSpec(base=base, name=name, vary=items, runs=runs, seed=seed)
    if spec.total > MAX_RUNS:
        sizes = " x ".join(str(len(v.params)) for v in spec.grid)
        raise ConfigError("sweep", f"{spec.total:,} runs ({sizes or 1} grid point(s) x {runs} sample(s)) exceeds the "
                          f"cap of {MAX_RUNS:,} runs per sweep: split it into several sweeps")
    if check:
        spec.check()
    return spec


def _vary(key: str, value) -> Vary:
    where = f'sweep.vary."{key}"'
    _segments(key, where)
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
    size: int | None
    pa: tuple[float, ...]
    pb: tuple[float, ...]
    if _is_number(a) and _is_number(b):
        size, pa, pb = None, (float(a),), (float(b),)
    elif _is_number_list(a) and _is_number_list(b):
        if len(a) != len(b):
            raise ConfigError(f"{where}.{kind}", f"wrong shape: {first} has {len(a)} components, {second} {len(b)}")
        size, pa, pb = len(a), tuple(float(x) for x in a), tuple(float(x) for x in b)
    else:
        raise ConfigError(f"{where}.{kind}", f"expected [{first}, {second}] as two numbers or two lists of numbers "
                          f"(per component), got {raw!r}")
    for i, (x, y) in enumerate(zip(pa, pb)):
        at = "" if size is None else f" (component {i})"
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ConfigError(f"{where}.{kind}", f"must be finite{at}, got {raw!r}")
        if kind == "uniform" and x > y:
            raise ConfigError(f"{where}.{kind}", f"impossible range{at}: lo = {x:g} > hi = {y:g}")
        if kind == "normal" and y < 0:
            raise ConfigError(f"{where}.{kind}", f"impossible spread{at}: sd = {y:g} < 0")
    params = (pa[0], pb[0]) if size is None else (pa, pb)
    return Vary(key, kind, params, size)


def _grid(key: str, values: list, where: str) -> Vary:
    if not values:
        raise ConfigError(where, "an empty grid: give at least one value")
    if all(_is_number(v) for v in values):
        if not all(math.isfinite(v) for v in values):
            raise ConfigError(where, f"grid values must be finite, got {values!r}")
        return Vary(key, "grid", tuple(values), None)
    if all(_is_number_list(v) for v in values):
        sizes = {len(v) for v in values}
        if len(sizes) != 1:
            raise ConfigError(where, f"wrong shape: grid vectors of different lengths {sorted(sizes)}")
        if not all(math.isfinite(x) for v in values for x in v):
            raise ConfigError(where, f"grid values must be finite, got {values!r}")
        return Vary(key, "grid", tuple(tuple(float(x) for x in v) for v in values), sizes.pop())
    if all(isinstance(v, str) for v in values) or all(isinstance(v, bool) for v in values):
        return Vary(key, "grid", tuple(values), None)
    raise ConfigError(where, f"grid values must all be numbers, all lists of numbers, all strings or all "
                      f"true/false, got {values!r}")
