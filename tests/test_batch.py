"""Scenarios and results cross process boundaries: a pool gives the same numbers as this process."""

from __future__ import annotations

import pickle
import tomllib
from dataclasses import replace

import numpy as np

import auvtrack
from auvtrack.scenario.reader import builtin_text, from_document
from auvtrack.simulation.batch import metrics_of, simulate_many


def _scenarios():
    base = auvtrack.load("exercise3").with_simulation(t_final=2.0, sample=0.5)
    text = builtin_text("exercise3").replace("velocity = [0.1, 0.05, 0.0]",
                                            'velocity = ["0.2*sin(0.1*t)", "0.05 + 0.01*t", 0]')
    expr = from_document(tomllib.loads(text), "expression-current").with_simulation(t_final=2.0, sample=0.5)
    poses = [(-0.5, -2.0 + 0.3 * k, -3.0, 0.0, 0.1 * k, 0.0) for k in range(3)]
    return [replace(base, initial_pose=p) for p in poses] + [expr, auvtrack.load("exercise2").with_simulation(
        t_final=2.0, sample=0.5)]


def test_an_expression_scenario_pickles_and_runs_the_same_after():
    sc = _scenarios()[3]
    back = pickle.loads(pickle.dumps(sc))
    assert auvtrack.simulate(back) == auvtrack.simulate(sc)


def test_a_process_pool_gives_the_results_of_this_process():
    scenarios = _scenarios()
    pooled = simulate_many(scenarios, workers=2)
    assert pooled == [auvtrack.simulate(s) for s in scenarios]
    metrics = simulate_many(scenarios[:2], workers=2, reduce=metrics_of)
    assert [m["metrics"] for m in metrics] == [r.metrics() for r in pooled[:2]]
    assert pooled[0]["y"][0] != pooled[1]["y"][0]  # the runs did differ
    np.testing.assert_array_equal(pooled[2].t, np.arange(5) * 0.5)
