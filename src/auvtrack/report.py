"""``auvtrack.report``: the public name of :mod:`auvtrack.views.report` (this module is that one)."""

import importlib
import sys

sys.modules[__name__] = importlib.import_module("auvtrack.views.report")
