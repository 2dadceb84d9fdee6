"""One-line checks of user settings, raising :class:`auvtrack.errors.ConfigError` with the dotted key."""

from __future__ import annotations

import math
import numbers

from auvtrack.errors import ConfigError
from auvtrack.rules import check_magnitude


def number(key: str, value: object, unit: str, *, positive: bool = False, nonnegative: bool = False) -> float:
    """``value`` as a finite float of a sane magnitude (:func:`auvtrack.rules.check_magnitude`), or a ConfigError
    naming ``key``.

    Parameters
    ----------
    key : str
        Dotted key (``"guidance.look_ahead_h"``).
    value : object
        What the user gave.
    unit : str
        Unit named in the message (``"metres"``).
    positive, nonnegative : bool
        Require ``> 0`` or ``>= 0``.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(key, f"must be a number ({unit}), not {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, f"must be a finite number ({unit}), not {v}")
    if positive and v <= 0.0:
        raise ConfigError(key, f"must be > 0 ({unit}), not {v:g}")
    if nonnegative and v < 0.0:
        raise ConfigError(key, f"must be >= 0 ({unit}), not {v:g}")
    return check_magnitude(key, v)  # every number of a scenario (kappa = 1e300 ran, a waypoint at 1e300 overflowed)
