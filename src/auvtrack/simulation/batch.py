"""Many scenarios in worker processes: the integration core without pictures or files.

Scenarios and results pickle (expressions travel as SymPy trees and compile
again once in each worker; a result travels without its dense output), so a
standard :class:`concurrent.futures.ProcessPoolExecutor` is the whole runner.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from auvtrack.results.result import Result
from auvtrack.scenario.reader import Scenario
from auvtrack.simulation.simulate import simulate

__all__ = ["simulate_many", "metrics_of"]


def metrics_of(scenario: Scenario) -> dict[str, Any]:
    """Simulate one scenario and keep only its status and metrics (small to send back)."""
    result = simulate(scenario)
    return {"scenario": result.scenario, "status": result.status, "metrics": result.metrics()}


def simulate_many(
    scenarios: Iterable[Scenario],
    *,
    workers: int | None = None,
    reduce: Callable[[Scenario], Any] | None = None,
    chunksize: int = 1,
) -> list:
    """Simulate scenarios in ``workers`` processes, results in the order given.

    Parameters
    ----------
    scenarios : iterable of Scenario
    workers : int, optional
        Number of processes (default: one per CPU).
    reduce : callable, optional
        A module-level function ``Scenario -> anything picklable`` run in the
        worker in place of :func:`~auvtrack.simulation.simulate.simulate`, e.g.
        :func:`metrics_of` to send back a few numbers instead of whole runs.
    chunksize : int
        Scenarios sent to a worker at a time (larger for many short runs).

    Returns
    -------
    list
        One :class:`~auvtrack.results.result.Result` (or ``reduce``'s value) per scenario.
    """
    work: Callable[[Scenario], Any] = reduce or _simulate
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(work, scenarios, chunksize=chunksize))


def _simulate(scenario: Scenario) -> Result:
    return simulate(scenario)
