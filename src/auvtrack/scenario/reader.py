"""Scenarios: everything one run needs, read and validated from a TOML document.

The built-in scenarios are TOML files shipped in ``auvtrack/scenario/builtin/``;
:func:`load` takes a built-in name or a path to a file of the same schema, and
:func:`from_document` dispatches once on ``controller.type``: the lecture's law
(:mod:`auvtrack.scenario.kinematic`) or a setpoint autopilot (:mod:`auvtrack.scenario.setpoint`).
"""

from __future__ import annotations

from auvtrack.scenario import guided, kinematic, setpoint
from auvtrack.scenario.autopilot import controller_type
from auvtrack.scenario.bundled import builtin_names, builtin_text
from auvtrack.scenario.document import parse_toml, read_document, source_text
from auvtrack.scenario.kinematic import Scenario
from auvtrack.scenario.sections import ATTITUDES, PATHS, vehicle_analysis
from auvtrack.scenario.setpoint import SetpointScenario
from auvtrack.scenario.settings import TOP_KEYS, SimulationSettings

__all__ = ["AnyScenario", "Scenario", "SetpointScenario", "SimulationSettings", "load", "read_document", "source_text",
           "parse_toml", "builtin_names", "builtin_text", "from_document", "vehicle_analysis", "PATHS", "ATTITUDES",
           "TOP_KEYS"]

#: Every kind of scenario the loader builds: the lecture's law (kinematic or with dynamics) or an autopilot.
AnyScenario = Scenario | SetpointScenario | guided.PathFollowingScenario | guided.ManoeuvreScenario


def load(name_or_path: str) -> AnyScenario:
    """Load a built-in scenario by name, or a TOML file by path.

    Raises
    ------
    ConfigError
        Unknown name, unreadable or malformed file, invalid settings.
    """
    return from_document(*read_document(name_or_path))


def from_document(document: dict, name: str = "scenario") -> AnyScenario:
    """Validate a TOML document (as a dict) and build its scenario: the one dispatch on ``controller.type``.

    ``"kinematic"`` (the default) gives a :class:`~auvtrack.scenario.kinematic.Scenario`,
    ``"depth-heading"`` a :class:`~auvtrack.scenario.setpoint.SetpointScenario`, ``"path-following"`` a
    :class:`~auvtrack.scenario.guided.PathFollowingScenario`, ``"manoeuvre"`` a
    :class:`~auvtrack.scenario.guided.ManoeuvreScenario`.

    Raises
    ------
    ConfigError
        The first problem found, naming its key.
    """
    kind = controller_type(document)
    if kind == "kinematic":
        return kinematic.from_document(document, name)
    if kind == "path-following":
        return guided.path_following_document(document, name)
    if kind == "manoeuvre":
        return guided.manoeuvre_document(document, name)
    return setpoint.from_document(document, name)
