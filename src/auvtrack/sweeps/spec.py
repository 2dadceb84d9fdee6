"""The ``[sweep]`` table: which scenario keys vary (:mod:`.vary`), how many samples, which seed.

A sweep is ``n_grid * runs`` runs. Run ``K`` is grid point ``K // runs`` (the
product of the grid lists, the last list varying fastest) and sample
``K % runs`` of the distributions. Sample ``s`` is drawn from its own stream,
``numpy.random.SeedSequence(seed, spawn_key=(s,))`` (the ``s``-th child of
``SeedSequence(seed).spawn``), so that run ``K`` can be re-made alone, in any
chunk, on any worker; every grid point sees the same draws (common random
numbers), so that grid points are compared on the same currents and starts.

A run's values override the parsed TOML document at their dotted keys
(:mod:`.keys`), and the run's scenario is built from that document by the same
loader as a file, so that every run is validated exactly like a file.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError
from auvtrack.scenario.reader import AnyScenario, from_document
from auvtrack.scenario.schema import Table
from auvtrack.simulation import interrupts
from auvtrack.sweeps.keys import MISSING, get_key, set_key, with_values
from auvtrack.sweeps.vary import Vary, parse_vary

__all__ = ["Vary", "SweepSpec", "parse_sweep", "set_key", "get_key", "with_values", "MAX_RUNS", "MAX_TRIALS"]

#: Most runs one sweep may have (at about 2-10 ms a run, an hour or more of work).
MAX_RUNS = 1_000_000
#: Most values :meth:`SweepSpec.check` loads a scenario for (about 15 ms each): beyond, a spread subset of each grid.
MAX_TRIALS = 2_000

def _whole(value, least: int) -> bool:
    return bool(isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and value >= least)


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

    Raises
    ------
    ConfigError
        On construction (a file, a constructor call or ``dataclasses.replace``
        alike), naming the full dotted key: ``sweep.vary`` empty or with a key
        twice, ``sweep.runs`` not a whole number >= 1 or given for a pure grid,
        ``sweep.seed`` not a whole number >= 0, more than :data:`MAX_RUNS` runs.
    """

    base: dict
    name: str
    vary: tuple[Vary, ...]
    runs: int = 1
    seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.base, dict):
            raise ConfigError("", f"the scenario document must be a dict, got {type(self.base).__name__}")
        if "sweep" in self.base:
            raise ConfigError("sweep", "the base document must not hold the [sweep] table itself")
        if not isinstance(self.name, str) or not self.name:
            raise ConfigError("", f"the scenario name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.vary, tuple) or not all(isinstance(v, Vary) for v in self.vary):
            raise ConfigError("sweep.vary", "must be a tuple of Vary")
        if not self.vary:
            raise ConfigError("sweep.vary", "empty: give at least one key to vary")
        keys = [v.key for v in self.vary]
        twice = next((k for k in keys if keys.count(k) > 1), None)
        if twice is not None:
            raise ConfigError(f'sweep.vary."{twice}"', "given twice")
        if not _whole(self.runs, 1):
            raise ConfigError("sweep.runs", f"expected a whole number >= 1, got {self.runs!r}")
        if self.runs != 1 and not self.random:
            raise ConfigError("sweep.runs", "given, but no key in [sweep.vary] has a distribution to sample "
                              "(omit runs for a pure grid)")
        if not _whole(self.seed, 0):
            raise ConfigError("sweep.seed", f"expected a whole number >= 0, got {self.seed!r}")
        if self.total > MAX_RUNS:
            sizes = " x ".join(str(len(v.params)) for v in self.grid)
            raise ConfigError("sweep", f"{self.total:,} runs ({sizes or 1} grid point(s) x {self.runs} sample(s)) "
                              f"exceeds the cap of {MAX_RUNS:,} runs per sweep: split it into several sweeps")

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

    def scenario(self, k: int) -> AnyScenario:
        """Build run ``k``'s scenario through the loader (validated like a file).

        Raises
        ------
        ConfigError
            The run's values make an invalid scenario (e.g. a normal sample of
            a gain below zero).
        """
        return from_document(self.document(k), self.name)

    def describe(self) -> str:
        """One line for ``auvtrack check``: the size of the sweep and what varies."""
        parts = []
        for v in self.vary:
            shape = "" if v.size is None else f", {v.size} components"
            what = f"grid of {len(v.params)}" if v.kind == "grid" else v.kind
            parts.append(f"{v.key} ({what}{shape})")
        return (f"sweep: {self.n_grid} grid point(s) x {self.runs} sample(s) = {self.total} runs, seed {self.seed}; "
                f"varied: {', '.join(parts)}")

    def trials(self) -> list[tuple[Vary, str, Any]]:
        """The values :meth:`check` loads a scenario for: each grid value, uniform end and normal mean.

        At most :data:`MAX_TRIALS` in all: a grid beyond its share is checked
        at an evenly spread subset that holds its first, last, least and
        greatest values (the others are checked as their runs are built: an
        ``invalid`` row each).
        """
        every = [(v, what, value) for v in self.vary for what, value in v.trial_values()]
        if len(every) <= MAX_TRIALS:
            return every
        share = max(4, MAX_TRIALS // len(self.vary))
        out = []
        for v in self.vary:
            mine = [(v, what, value) for what, value in v.trial_values()]
            if len(mine) > share:
                keep = set(np.linspace(0, len(mine) - 1, share).round().astype(int).tolist())
                if v.size is None and all(isinstance(p, (int, float)) and not isinstance(p, bool) for p in v.params):
                    keep.update((int(np.argmin(v.params)), int(np.argmax(v.params))))
                mine = [mine[i] for i in sorted(keep)]
            out.extend(mine)
        return out

    def check(self, progress: Callable[[int, int], None] | None = None) -> None:
        """Refuse a varied key or value that cannot make a valid scenario, before anything runs.

        Each grid value, each end of a uniform and each mean of a normal
        (:meth:`trials`) is set alone into the base document, which must then
        load and pass the checks ``run`` makes before it starts (the step and
        row budgets). Ctrl-C and SIGTERM are acted on between two values.

        Parameters
        ----------
        progress : callable, optional
            Called as ``progress(done, total)`` after each value.
        """
        from auvtrack.simulation.budget import check_work

        check_work(from_document(with_values(self.base, {}), self.name))
        for v in self.vary:
            current = get_key(self.base, v.key, v.where)
            if current is not MISSING and isinstance(current, list) and current \
                    and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in current):
                if v.size != len(current):
                    given = "a number" if v.size is None else f"{v.size} components"
                    raise ConfigError(v.where, f"wrong shape: {v.key} is a list of {len(current)} numbers in the "
                                      f"scenario, the sweep gives {given}")
            elif current is not MISSING and isinstance(current, (int, float)) and not isinstance(current, bool) \
                    and v.size is not None:
                raise ConfigError(v.where, f"wrong shape: {v.key} is a number in the scenario, the sweep gives "
                                  f"{v.size} components")
        trials = self.trials()
        for i, (v, what, value) in enumerate(trials):
            interrupts.checkpoint()
            try:
                check_work(from_document(with_values(self.base, {v.key: value}), self.name))
            except ConfigError as exc:
                if exc.key == v.key and exc.message.startswith("unknown key"):
                    raise ConfigError(v.where, exc.message) from None
                detail = exc.message if exc.key in (v.key, v.where) else str(exc)
                raise ConfigError(v.where, f"{detail} (with its {what})") from None
            if progress is not None:
                progress(i + 1, len(trials))


def _strides(sizes: list[int]) -> list[int]:
    strides, acc = [], 1
    for n in reversed(sizes):
        strides.append(acc)
        acc *= n
    return strides[::-1]


def _check_keys(base: dict, items: tuple[Vary, ...], name: str) -> None:
    """A misspelt varied key first (with its suggestion), before what it would otherwise cause (``sweep.runs``)."""
    for v in items:
        try:
            from_document(with_values(base, {v.key: v.trial_values()[0][1]}), name)
        except ConfigError as exc:
            if exc.message.startswith("unknown key") and (exc.key == v.key or v.key.startswith(f"{exc.key}.")
                                                          or exc.key.startswith(f"{v.key.split('.')[0]}.")):
                raise ConfigError(v.where, _whole_suggestion(exc.key, exc.message)) from None


def _whole_suggestion(key: str, message: str) -> str:
    """``message`` with its "did you mean 'x'" given as a whole dotted key under ``key``'s table."""
    parent = key.rpartition(".")[0]
    if not parent:
        return message
    return re.sub(r"did you mean '([^']+)'", lambda m: f"did you mean '{parent}.{m.group(1)}'", message)


def parse_sweep(document: dict, name: str = "scenario", *, check: bool = True,
                progress: Callable[[int, int], None] | None = None) -> SweepSpec:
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
    progress : callable, optional
        Passed to :meth:`SweepSpec.check`.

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
    items = tuple(parse_vary(key, value) for key, value in vary_table.data.items())
    if not items:
        raise ConfigError("sweep.vary", "empty: give at least one key to vary")
    base = {k: v for k, v in document.items() if k != "sweep"}
    _check_keys(base, items, name)  # always: cheap, and it must come before "sweep.runs: missing"
    has_random = any(v.kind != "grid" for v in items)
    if table.has("runs"):
        runs = table.raw("runs")
        if not _whole(runs, 1):
            raise ConfigError("sweep.runs", f"expected a whole number >= 1, got {runs!r}")
        if not has_random:
            raise ConfigError("sweep.runs", "given, but no key in [sweep.vary] has a distribution to sample "
                              "(omit runs for a pure grid)")
    elif has_random:
        raise ConfigError("sweep.runs", "missing: the number of samples of the distributions (per grid point)")
    else:
        runs = 1
    spec = SweepSpec(base=base, name=name, vary=items, runs=runs, seed=table.raw("seed", 0))
    if check:
        spec.check(progress)
    return spec
