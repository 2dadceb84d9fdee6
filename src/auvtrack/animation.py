"""``auvtrack.animation``: the public name of :mod:`auvtrack.views.animation` (this module is that one)."""

import importlib
import sys

sys.modules[__name__] = importlib.import_module("auvtrack.views.animation")
