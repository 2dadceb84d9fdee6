"""Argument checks shared by the constructors and the scenario reader: one wording for every message.

Each raises :class:`~auvtrack.errors.ConfigError` naming ``key``: the dotted
name of the setting in a scenario file (``"reference.radius"``), which is also
the name of the constructor's argument, so that a value refused in Python and
the same value refused in a file give the same line.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvtrack.errors import ConfigError

__all__ = ["plain_values", "is_number", "number", "vector", "finite_floats", "check_magnitude", "check_magnitudes",
           "check_dissipative",
           "check_dissipative_quadratic", "MAX_MAGNITUDE", "MIN_MAGNITUDE", "Bound", "within", "within_norm",
           "MASS", "GYRATION", "OFFSET", "GRAVITY", "DENSITY", "BUOYANCY_RATIO", "GAIN", "MODEL_FACTOR",
           "T_FINAL", "RTOL", "ATOL", "SPEED", "TURN_RATE", "LOOK_AHEAD", "SWITCH_RADIUS", "THRUST", "SHORTEST_LAG",
           "velocity6"]

_DOF = ("u", "v", "w", "p", "q", "r")

MAX_MAGNITUDE = 1e9  #: largest |number| in a scenario (m, s, 1/s, m/s, ...)
MIN_MAGNITUDE = 1e-15  #: smallest nonzero |number|: below it, products underflow and quotients overflow


def check_magnitude(key: str, v: float) -> float:
    """Refuse a number no scenario means: beyond 1e9 or, unless zero, below 1e-15 in magnitude.

    Such values (waypoints at 1e16 m, a speed of 1e-320 m/s, a direction of
    1e-200) overflow or underflow inside the computation; refusing them where
    every number is read is the one rule that keeps every later computation finite.
    """
    if abs(v) > MAX_MAGNITUDE or (v != 0 and abs(v) < MIN_MAGNITUDE):
        raise ConfigError(key, f"{v:g} is out of range (0, or 1e-15 <= |x| <= 1e9)")
    return v


def check_magnitudes(key: str, values: Any) -> np.ndarray:
    """:func:`check_magnitude` on every finite entry of ``values`` (an array of any shape, as floats), each named
    ``key[i]`` or ``key[i][j]``; returns the array. Non-finite entries are left to the caller's own message;
    what is no array of numbers (a text, a ragged list) is a ConfigError naming ``key``."""
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(key, f"expected numbers, got {values!r}") from None
    for index, v in np.ndenumerate(array):
        if math.isfinite(v):
            check_magnitude(key + "".join(f"[{i}]" for i in index), float(v))
    return array


@dataclass(frozen=True)
class Bound:
    """The physical range of one kind of scalar input, with the reason for it (shown in the refusal).

    Attributes
    ----------
    low, high : float
        Inclusive limits, in ``unit``.
    unit : str
        For the message (``"kg"``).
    why : str
        The physics behind the limits, in a few words (``"from a 1 g micro-robot to ..."``).
    """

    low: float
    high: float
    unit: str
    why: str


# The physical bounds (each refusal names the key, the range and this reason). They leave every real vehicle
# and run alone, and refuse only numbers no sea, hull or controller has: values that used to run "ok" into
# nonsense (a 1e-9 kg vehicle, rtol = 1e9) or into a stiff integration spending the whole wall budget.
MASS = Bound(1e-3, 1e8, "kg", "from a 1 g micro-robot to 100,000 t (the largest submarine displaces 48,000 t)")
#: sqrt(I / m): about a third of a body's size; a vehicle is between a millimetre and a kilometre across.
GYRATION = Bound(1e-4, 1e3, "m", "sqrt(I/m) is about a third of the body's size, and no vehicle is a kilometre "
                 "long")
#: |r_g|, |r_b|, |r_E| from the body origin: points on or near the vehicle.
OFFSET = Bound(0.0, 1e3, "m", "a point on or near the vehicle (no vessel is 500 m long)")
GRAVITY = Bound(0.1, 30.0, "m/s^2", "from Enceladus (0.11) to beyond Jupiter (24.8); Earth's is 9.78-9.83")
DENSITY = Bound(400.0, 2000.0, "kg/m^3", "from Titan's methane seas (about 450) to the densest brines (about 1,300); "
                "sea water is 1,020-1,030")
#: B / W = rho_water / rho_vehicle: mean densities of a hull between 50 and 20,000 kg/m^3 (foam to tungsten).
BUOYANCY_RATIO = Bound(0.05, 20.0, "", "a hull's mean density lies between foam's and tungsten's: "
                       "B/W = rho_water/rho_vehicle within 0.05-20 (a submerged vehicle is within a few % of 1)")
#: Lambda, K_v: a convergence rate. 1e6 1/s is a microsecond, far beyond any thruster or fin (lags of 10 ms
#: and more); 1e-6 1/s is 12 days, longer than any run. Beyond, the loop is only stiffness or nothing.
GAIN = Bound(1e-6, 1e6, "1/s", "a convergence time between a microsecond and 12 days")
#: A controller model's factor on the plant's numbers: off by more than 1e4 it is not a model of this vehicle.
MODEL_FACTOR = Bound(1e-4, 1e4, "", "the controller's model within four orders of magnitude of the plant's")
T_FINAL = Bound(1e-3, 1e8, "s", "from a millisecond to 3 years (a glider's year-long mission is 3.2e7 s)")
#: SciPy raises an rtol below 100 eps (2.2e-14) itself, with a warning; 10 % or more is no error control.
RTOL = Bound(100 * np.finfo(float).eps, 0.1, "", "below 100 eps SciPy overrides it; at 10 % or more the solver "
             "controls no error")
ATOL = Bound(MIN_MAGNITUDE, 0.1, "", "in m, rad and m/s: 0.1 already lets each step err by 10 cm or 6 deg")
#: |u|, |v|, |w| of a vehicle: the fastest underwater vehicles (supercavitating torpedoes) reach about 100 m/s.
SPEED = Bound(0.0, 100.0, "m/s", "the fastest underwater vehicles (supercavitating torpedoes) reach about 100 m/s")
#: |p|, |q|, |r|: 10 rad/s is 1.6 turns a second, beyond any vehicle's rate of turn.
TURN_RATE = Bound(0.0, 10.0, "rad/s", "1.6 turns a second, beyond any vehicle's rate of turn")
#: LOS look-ahead: Fossen recommends 1.5-2.5 vehicle lengths (MSS: 20 m for the 1.6 m REMUS 100).
LOOK_AHEAD = Bound(0.1, 1e4, "m", "below 10 cm the law is bang-bang on centimetres, beyond 10 km it no longer "
                   "steers towards the path")
SWITCH_RADIUS = Bound(0.01, 1e4, "m", "a circle of acceptance between 1 cm and 10 km")
#: |thrust| of one thruster: the largest ship propellers push about 5e6 N.
THRUST = Bound(0.0, 1e7, "N", "the largest ship propellers push about 5e6 N")
#: An actuator's lag or lead other than 0: a millisecond is already faster than any thruster (0.05-0.2 s)
#: or fin (0.1 s); shorter ones only make the integration stiff.
SHORTEST_LAG = 1e-3


def within(value: float, key: str, bound: Bound) -> float:
    """``value`` (a finite float) if it lies within ``bound``, else a ConfigError naming ``key`` and the reason.

    Parameters
    ----------
    value : float
        Already a finite number (:func:`number`).
    key : str
        The dotted key (``"vehicle.dynamics.mass"``).
    bound : Bound
        Its physical range.
    """
    if not bound.low <= value <= bound.high:
        unit = f" {bound.unit}" if bound.unit else ""
        raise ConfigError(key, f"{value:g}{unit} is outside {bound.low:g} to {bound.high:g}{unit}: {bound.why}")
    return value


def within_norm(values: Any, key: str, bound: Bound) -> None:
    """Refuse a vector whose length exceeds ``bound.high`` (``values`` finite), naming ``key``."""
    length = math.sqrt(sum(float(v) ** 2 for v in values))
    if length > bound.high:
        raise ConfigError(key, f"|{key.rsplit('.', 1)[-1]}| = {length:g} {bound.unit} is beyond {bound.high:g} "
                          f"{bound.unit}: {bound.why}")


def velocity6(value: Any, key: str) -> tuple[float, ...]:
    """A 6-DOF velocity ``(u, v, w, p, q, r)``, m/s and rad/s, within what a vehicle moves at.

    Parameters
    ----------
    value : sequence of 6 numbers
        As :func:`vector`.
    key : str
        Its dotted key (``"initial.velocity"``); an entry beyond :data:`SPEED` or :data:`TURN_RATE` is
        refused as ``key[i]``.
    """
    nu = vector(value, 6, key)
    for i, v in enumerate(nu):
        bound = SPEED if i < 3 else TURN_RATE
        if abs(v) > bound.high:
            raise ConfigError(f"{key}[{i}]", f"{v:g} {bound.unit} is beyond +-{bound.high:g} {bound.unit}: {bound.why}")
    return nu


def plain_values(document: Any) -> Any:
    """``document`` (a parsed TOML or JSON value) if every number in it is a float's and every text is text.

    TOML and JSON allow integers of any length: 10**400 is no float (``float()`` raised OverflowError, which
    ended in an internal error); JSON allows lone surrogates (``"\\ud800"``), which are no text
    (writing them raised UnicodeEncodeError). Walked with a stack, so a deeply nested document the parser
    accepted is no RecursionError here.

    Raises
    ------
    ConfigError
        Naming the full dotted key (``sweep.vary."controller.gain"[1]``) and what is wrong.
    """
    stack: list[tuple[str, Any]] = [("", document)]
    while stack:
        key, value = stack.pop()
        if isinstance(value, dict):
            # reversed onto the stack, so that the first value at fault in the document's order is the one named
            stack.extend(reversed([(f"{key}.{_part(name)}" if key else _part(name), v) for name, v in value.items()]))
        elif isinstance(value, list):
            stack.extend(reversed([(f"{key}[{i}]", v) for i, v in enumerate(value)]))
        elif isinstance(value, int) and not isinstance(value, bool):
            try:
                float(value)
            except OverflowError:
                raise ConfigError(key, f"an integer of {_digits(value)} digits is beyond any number this tool "
                                       "computes with (a float: at most 1.8e308)") from None
        elif isinstance(value, str):
            try:
                value.encode("utf-8")
            except UnicodeEncodeError as exc:
                raise ConfigError(key, f"not text: a lone surrogate {value[exc.start]!a} at character "
                                       f"{exc.start}") from None
    return document


def _digits(n: int) -> str:
    """How many decimal digits ``n`` has (about, beyond the 4300 digits Python converts to text)."""
    try:
        return str(len(str(abs(n))))
    except ValueError:
        return f"about {int(n.bit_length() * math.log10(2)) + 1}"


def _part(name: str) -> str:
    """A table's key as one part of a dotted key: quoted where it holds a dot or is empty."""
    return f'"{name}"' if "." in name or not name else name


def is_number(value: Any) -> bool:
    """An int or a float (a bool is not a number here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def number(value: Any, key: str, *, positive: bool = False, minimum: float | None = None) -> float:
    """``value`` as a finite float, optionally > 0 or >= ``minimum``."""
    if not is_number(value):
        raise ConfigError(key, f"expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(key, f"must be finite, got {v}")
    check_magnitude(key, v)
    if positive and v <= 0:
        raise ConfigError(key, f"must be > 0, got {v:g}")
    if minimum is not None and v < minimum:
        raise ConfigError(key, f"must be >= {minimum:g}, got {v:g}")
    return v


def vector(value: Any, n: int, key: str) -> tuple[float, ...]:
    """``value`` as ``n`` finite floats (any sequence, a NumPy array included), each of a sane magnitude."""
    return tuple(check_magnitude(f"{key}[{i}]", v) for i, v in enumerate(finite_floats(value, n, key)))


def finite_floats(value: Any, n: int, key: str) -> list[float]:
    """``value`` as a list of ``n`` finite floats (any sequence, a NumPy array included); no magnitude rule.

    For states handed to a model (``eta``, ``nu``, ``controls``), where tiny values are legitimate.
    """
    dtype = getattr(value, "dtype", None)
    if dtype is not None and dtype.kind in "iuf" and getattr(value, "shape", None) == (n,):
        items = [float(v) for v in value.tolist()]  # a NumPy vector: its numbers are numbers
    else:
        try:
            items = list(value)
        except TypeError:
            items = []
        if not all(is_number(v) or _is_numpy_number(v) for v in items):
            items = []
        items = [float(v) for v in items]
    if len(items) != n or not all(map(math.isfinite, items)):
        raise ConfigError(key, f"expected {n} finite numbers, got {value!r}")
    return items


def _is_numpy_number(v: Any) -> bool:
    return type(v).__module__ == "numpy" and hasattr(v, "dtype") and v.dtype.kind in "iuf" and v.ndim == 0


def _direction(nu) -> str:
    return "[" + ", ".join(f"{v:.3g}" for v in np.asarray(nu, dtype=float).tolist()) + "] (u v w p q r)"


def check_dissipative(matrix: Any, key: str) -> None:
    """Refuse a linear damping matrix that injects energy: ``(D + D^T) / 2`` must be positive semi-definite.

    The damping's power is ``-nu^T D nu = -nu^T ((D + D^T) / 2) nu``: a negative eigenvalue of the
    symmetric part is a velocity along which the water pushes the vehicle on. A non-negative diagonal
    does not rule it out (``[[1, 5], [5, 1]]`` has eigenvalue -4 along (1, -1) / sqrt 2).

    Parameters
    ----------
    matrix : array_like, shape (n, n)
        Finite.
    key : str
        Its name in messages (``"linear_damping"``).
    """
    d = np.asarray(matrix, dtype=float)
    sym = 0.5 * (d + d.T)
    values, vectors = np.linalg.eigh(sym)
    scale = float(np.abs(values).max()) if values.size else 0.0
    if values.size and values[0] < -1e-12 * scale:
        raise ConfigError(key, f"injects energy: its symmetric part (D + D^T)/2 must be positive semi-definite, "
                          f"but its smallest eigenvalue is {values[0]:.4g}, along nu = {_direction(vectors[:, 0])}")


@functools.lru_cache(maxsize=4)
def _unit_directions(n: int) -> Any:
    """Directions on the unit sphere of R^n: the axes, every pair of axes at 1 deg steps, and 4,000 more."""
    angles = np.radians(np.arange(360.0))
    rows = [np.eye(n)]
    for i in range(n):
        for j in range(i + 1, n):
            pair = np.zeros((angles.size, n))
            pair[:, i], pair[:, j] = np.cos(angles), np.sin(angles)
            rows.append(pair)
    extra = np.random.default_rng(0).standard_normal((4000, n))
    rows.append(extra / np.linalg.norm(extra, axis=1, keepdims=True))
    out = np.vstack(rows)
    out.flags.writeable = False
    return out


def check_dissipative_quadratic(matrix: Any, key: str) -> None:
    """Refuse a quadratic damping ``D_quad`` whose force ``D_quad (|nu| nu)`` injects energy along some ``nu``.

    Its power ``-nu^T D_quad (|nu| nu)`` is of degree 3 in ``nu``, so no eigenvalue decides it; it is
    checked on directions of the unit sphere (:func:`_unit_directions`: every pair of axes finely, and
    many others), which catches every matrix that injects energy in a plane of two axes.
    """
    d = np.asarray(matrix, dtype=float)
    nu = _unit_directions(d.shape[0])
    power = np.einsum("ki,ij,kj->k", nu, d, np.abs(nu) * nu)
    k = int(np.argmin(power))
    if power[k] < -1e-12 * max(float(np.abs(d).max()), 1e-300):
        raise ConfigError(key, f"injects energy: nu^T D_quad (|nu| nu) = {power[k]:.4g} < 0 along the unit "
                          f"nu = {_direction(nu[k])} (the damping must take energy out along every velocity)")
