"""Scenario documents written back as TOML read back equal (the report shows them so)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from auvtrack.scenario.reader import builtin_names, builtin_text
from auvtrack.scenario.toml_text import dumps

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples" / "scenarios").glob("*.toml"))
TEXTS = [builtin_text(n) for n in builtin_names()] + [p.read_text() for p in EXAMPLES]


@pytest.mark.parametrize("text", TEXTS, ids=builtin_names() + [p.stem for p in EXAMPLES])
def test_every_shipped_scenario_round_trips(text):
    document = tomllib.loads(text)
    assert tomllib.loads(dumps(document)) == document


def test_awkward_values_round_trip():
    document = {"description": 'quote " backslash \\ tab \t ünïcode φ', "max_step": float("inf"),
                "a key": {"x-y": [[1, 2.5], [-0.0, 1e-300]], "flag": False, "n": -3},
                "vehicle": {"thruster": [{"position": [0.0, 1.0, 2.0]}, {"position": [3.0, 4.0, 5.0],
                                                                          "extra": {"k": "v"}}]}}
    assert tomllib.loads(dumps(document)) == document
