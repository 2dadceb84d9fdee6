"""Shared fixtures: simulations are run once per session and reused."""

from __future__ import annotations

import functools

import pytest

import auvtrack


@functools.cache
def _run(name: str, **overrides):
    return auvtrack.simulate(auvtrack.load(name).with_simulation(**overrides))


@pytest.fixture(scope="session")
def run_scenario():
    """``run_scenario(name, **simulation_overrides) -> Result``, cached."""
    return _run
