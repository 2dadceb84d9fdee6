"""Reading a scenario's ``[vehicle.dynamics]`` table into a :class:`~auvtrack.vehicles.model.VehicleModel`.

Either a built-in vehicle::

    [vehicle.dynamics]
    model = "bluerov2-heavy"        # see auvtrack.vehicles.names()

(the REMUS 100 also takes ``current_axes = "full"`` (default: J1(eta)^T v_c, the
current the kinematic law assumes) or ``"yaw"`` (turned by the heading only, as published)),
or the numbers (SI units, body axes of the body origin O; matrices about O)::

    [vehicle.dynamics]
    mass = 31.0                     # kg, required
    inertia = [0.11, 4.0, 4.0]      # about the CG, kg m^2: 3 numbers (diagonal) or 3 rows of 3, required
    r_g = [0.0, 0.0, 0.02]          # CG from O, m (default 0)
    r_b = [0.0, 0.0, 0.0]           # centre of buoyancy from O, m (default 0)
    buoyancy = 304.4                # N; or volume = ... (m^3, with rho); default: neutrally buoyant
    rho = 1026.0                    # kg/m^3 (default 1025)
    gravity = 9.81                  # m/s^2 (default 9.81)
    added_mass = [0.8, 29, 29, 0.03, 3.4, 3.4]         # 6 numbers (diagonal) or 6 rows of 6 (default 0)
    linear_damping = [1.6, 3.0, 3.0, 0.6, 10.8, 7.5]   # N s/m, N m s: 6 numbers or 6 rows of 6 (default 0)
    quadratic_damping = [6.1, 147, 147, 0.06, 12.8, 12.8]  # force D_quad (|nu_r| nu_r) (default 0)
    origin = "centre of the hull"   # where O is, in words (optional)

Every problem raises :class:`~auvtrack.errors.ConfigError` with the dotted key,
e.g. ``vehicle.dynamics.mass: must be > 0, got -1``.
"""

from __future__ import annotations

from collections.abc import Mapping

from auvtrack.errors import ConfigError
from auvtrack.scenario.schema import Table
from auvtrack.vehicles.model import VehicleModel
from auvtrack.vehicles.registry import get, names
from auvtrack.vehicles.remus.model import Remus100

__all__ = ["dynamics_from_table", "NUMBER_KEYS", "CURRENT_AXES"]

#: How the REMUS 100 turns the current into body axes: by the heading only (as published) or J1^T v_c.
CURRENT_AXES = ("full", "yaw")
#: Keys of a [vehicle.dynamics] table that gives the numbers instead of a built-in model.
NUMBER_KEYS = ("mass", "inertia", "r_g", "r_b", "buoyancy", "volume", "rho", "gravity", "added_mass",
            "linear_damping", "quadratic_damping", "origin")


def _square(tab: Table, name: str, n: int, default=None):
    """n numbers (a diagonal) or n rows of n numbers, as a list; ``default`` when absent."""
    if not tab.has(name):
        if default is None:
            tab.raw(name)  # raises "missing"
        return default
    value = tab.raw(name)
    if isinstance(value, list) and value and all(isinstance(row, list) for row in value):
        if len(value) != n:
            raise ConfigError(tab.key(name), f"expected {n} rows of {n} numbers, got {len(value)} rows")
        sub = Table({str(i): row for i, row in enumerate(value)}, tab.key(name))
        return [list(sub.vector(str(i), n)) for i in range(n)]
    sub = Table({name: value}, tab.prefix)
    try:
        return list(sub.vector(name, n))
    except ConfigError:
        raise ConfigError(tab.key(name), f"expected {n} numbers (a diagonal) or {n} rows of {n} numbers, "
                          f"got {value!r}") from None


def dynamics_from_table(table: Mapping, prefix: str = "vehicle.dynamics") -> VehicleModel | Remus100:
    """The vehicle model a ``[vehicle.dynamics]`` table describes (see the module for its keys).

    Parameters
    ----------
    table : mapping
        The parsed TOML table.
    prefix : str
        Its dotted name, for messages.

    Returns
    -------
    VehicleModel or Remus100

    Raises
    ------
    ConfigError
        With the dotted key of the offending entry (``vehicle.dynamics.mass``).
    """
    tab = Table(table, prefix)
    if tab.has("model"):
        name = tab.string("model", choices=names())
        model = get(name).model
        if isinstance(model, Remus100):
            model = Remus100(current_axes=tab.string("current_axes", "full", choices=CURRENT_AXES))
        tab.finish({k: f"not used with model = {name!r} (a built-in vehicle has its own numbers)" for k in NUMBER_KEYS}
                   | {"current_axes": "only for model = 'remus100'"})
        return model
    kwargs = {
        "mass": tab.number("mass"),
        "inertia": _square(tab, "inertia", 3),
        "r_g": tab.vector("r_g", 3, (0.0, 0.0, 0.0)),
        "r_b": tab.vector("r_b", 3, (0.0, 0.0, 0.0)),
        "rho": tab.number("rho", 1025.0),
        "gravity": tab.number("gravity", 9.81),
        "added_mass": _square(tab, "added_mass", 6, [0.0] * 6),
        "linear_damping": _square(tab, "linear_damping", 6, [0.0] * 6),
        "quadratic_damping": _square(tab, "quadratic_damping", 6, [0.0] * 6),
        "origin": tab.string("origin", "as given in the scenario file"),
    }
    for name in ("buoyancy", "volume"):
        if tab.has(name):
            kwargs[name] = tab.number(name)
    tab.finish({"model": "give model or the numbers, not both", "current_axes": "only for model = 'remus100'"},
               expected=NUMBER_KEYS)
    try:
        return VehicleModel(**kwargs, name=prefix)
    except ConfigError as err:
        raise ConfigError(tab.key(err.key), err.message) from None


