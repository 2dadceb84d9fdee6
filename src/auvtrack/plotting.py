"""``auvtrack.plotting``: the public name of :mod:`auvtrack.views.plotting` (this module is that one)."""

import importlib
import sys

sys.modules[__name__] = importlib.import_module("auvtrack.views.plotting")
