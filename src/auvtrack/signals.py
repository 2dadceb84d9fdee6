"""Signal names, units, frames and display labels: the one place that says what a column means.

A :class:`Signal` describes one named time series of a run (a column of
``trajectory.csv``). Parts of the closed loop (the plant, the controllers)
declare the signals they produce; a :class:`~auvtrack.results.result.Result` carries
the tuple of its own signals, so that a dynamic plant or a thruster stage adds
columns without editing a global list.

:data:`KNOWN` holds the signals of the kinematic cascade in their canonical
column order; :func:`describe` finds the description of a name read back from a
file (an unknown name gets a plain description, unit ``""``).

A run with navigation in the loop adds the columns of :mod:`auvtrack.navigation.columns` (the
estimate ``x_hat ... r_hat``, its errors and standard deviations, the biases, ``nees``); its
``nis_<sensor>`` columns are NaN between that sensor's updates, by design: with the ``*_cmd`` of the
velocities nobody actuates, the only NaN a run writes under status "ok".

This module imports nothing heavy: the command line and the pictures read it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

__all__ = [
    "Signal",
    "GUIDANCE_SIGNALS",
    "GUIDANCE_NAMES",
    "OCEAN_SIGNALS",
    "OCEAN_NAMES",
    "QUATERNION_NAMES",
    "QUATERNION_SIGNALS",
    "KNOWN",
    "KINEMATIC_COLUMNS",
    "OUTPUT_NAMES",
    "VELOCITY_NAMES",
    "ACTUATOR_NAMES",
    "ACTUATORS",
    "POSITIONS",
    "ANGLES",
    "LINEAR",
    "ANGULAR",
    "SYMBOL",
    "describe",
    "ordered",
    "signals_for",
    "metric_label",
    "format_metric",
]

VELOCITY_NAMES = ("u", "v", "w", "p", "q", "r")
OUTPUT_NAMES = ("x", "y", "z", "phi", "theta", "psi")
POSITIONS, ANGLES = OUTPUT_NAMES[:3], OUTPUT_NAMES[3:]
LINEAR, ANGULAR = VELOCITY_NAMES[:3], VELOCITY_NAMES[3:]
#: Display symbols of the Euler angles (plots, legends).
SYMBOL = {"phi": "φ", "theta": "θ", "psi": "ψ"}
_GREEK = SYMBOL


@dataclass(frozen=True)
class Signal:
    """What one column of a run holds.

    Attributes
    ----------
    name : str
        Column name (``"xe"``, ``"err_psi"``).
    unit : str
        SI unit (``"m"``, ``"rad/s"``, ``"N"``), ``""`` for a pure number.
    frame : str
        ``"inertial"`` (NED), ``"body"``, or ``""`` for a time or a scalar.
    description : str
        One line for humans.
    label : str
        Short label for plot axes and legends.
    """

    name: str
    unit: str
    frame: str
    description: str
    label: str = ""

    @property
    def display(self) -> str:
        """The label, or the name when no label is given."""
        return self.label or self.name


def _make() -> tuple[Signal, ...]:
    s = [Signal("t", "s", "", "time", "t")]
    units = ("m", "m", "m", "rad", "rad", "rad")
    for n, u in zip(OUTPUT_NAMES, units):
        s.append(Signal(n, u, "inertial", f"{n} of the CG pose (NED, zyx Euler)", _GREEK.get(n, n)))
    for n in ("x", "y", "z"):
        s.append(Signal(f"{n}e", "m", "inertial", f"{n} of the control point E", f"{n} of E"))
    for n, u in zip(OUTPUT_NAMES, units):
        s.append(Signal(f"{n}e_ref" if n in "xyz" else f"{n}_ref", u, "inertial",
                        f"reference {n} of E (angles on the branch nearest the vehicle's)",
                        f"{_GREEK.get(n, n)} reference"))
    for n, u in zip(VELOCITY_NAMES, ("m/s",) * 3 + ("rad/s",) * 3):
        s.append(Signal(n, u, "body", f"{n}: CG velocity relative to the water (V_adr on the actuated entries, "
                        "eq. 38)", n))
    for n in ("u", "v", "w"):
        s.append(Signal(f"{n}_c", "m/s", "body", f"sea current, body axes ({n} component)", f"{n}_c"))
    for n, u in zip(OUTPUT_NAMES, units):
        s.append(Signal(f"err_{n}", u, "inertial", f"tracking error eta_d - eta_E in {n} (eq. 22; angles wrapped "
                        "to [-pi, pi])", _GREEK.get(n, n)))
    return tuple(s)


#: The signals of the kinematic cascade, in the column order of ``trajectory.csv``.
KNOWN: tuple[Signal, ...] = _make()

#: Fin and propeller columns of a vehicle steered by a rudder and stern planes (the REMUS 100):
#: actual positions, then the commands (within the limits).
ACTUATOR_NAMES = ("delta_r", "delta_s", "n_rpm", "delta_r_cmd", "delta_s_cmd", "n_rpm_cmd")
ACTUATORS: tuple[Signal, ...] = (
    Signal("delta_r", "rad", "body", "rudder angle, actual (positive turns the bow to starboard)", "δ_r"),
    Signal("delta_s", "rad", "body", "stern-plane angle, actual (positive pitches the nose down)", "δ_s"),
    Signal("n_rpm", "rpm", "", "propeller speed, actual", "n"),
    Signal("delta_r_cmd", "rad", "body", "rudder angle commanded (within the limit)", "δ_r commanded"),
    Signal("delta_s_cmd", "rad", "body", "stern-plane angle commanded (within the limit)", "δ_s commanded"),
    Signal("n_rpm_cmd", "rpm", "", "propeller speed commanded (within the limit)", "n commanded"),
)
#: The attitude of a run with ``simulation.attitude = "quaternion"`` (issue 21): q of the CG pose, scalar first
#: (Fossen 2021, sec. 2.2.2; R(q) = J1), and the attitude error as one rotation angle.
QUATERNION_NAMES = ("q0", "q1", "q2", "q3")
QUATERNION_SIGNALS: tuple[Signal, ...] = tuple(
    Signal(n, "", "inertial", f"{n} of the CG attitude's unit quaternion (scalar first; body to NED)", n)
    for n in QUATERNION_NAMES) + (
    Signal("err_rot", "rad", "", "rotation angle of the attitude error q_d^* (x) q, in [0, pi] (shortest rotation)",
           "attitude error angle"),)
_BY_NAME = {s.name: s for s in KNOWN + ACTUATORS + QUATERNION_SIGNALS}
_RANK = {s.name: i for i, s in enumerate(KNOWN)}

#: Column names of a kinematic run, in order.
KINEMATIC_COLUMNS: tuple[str, ...] = tuple(s.name for s in KNOWN)


def describe(name: str) -> Signal:
    """The :class:`Signal` of a known column; a plain one (no unit, no frame) for any other name."""
    return _BY_NAME.get(name) or Signal(name, "", "", name)


def ordered(names: Iterable[str]) -> list[str]:
    """Names in canonical order: known signals first in :data:`KNOWN` order, others as given after them."""
    names = list(dict.fromkeys(names))
    known = sorted((n for n in names if n in _RANK), key=_RANK.__getitem__)
    return known + [n for n in names if n not in _RANK]


def signals_for(names: Sequence[str], extra: Iterable[Signal] = ()) -> tuple[Signal, ...]:
    """Descriptions of ``names``, taking those in ``extra`` before the known ones."""
    given = {s.name: s for s in extra}
    return tuple(given.get(n) or describe(n) for n in names)


def metric_label(key: str, components: Sequence[str] = ()) -> tuple[str, str]:
    """Label and unit of one entry of :meth:`Result.metrics` (``"position_error_m"``, ``"psi_error_rad"``)."""
    if key == "position_error_m":
        return f"position error of E ({', '.join(components)})" if components else "position error of E", "m"
    return f"{key.split('_')[0]} error", "rad"


def format_metric(key: str, metric: dict) -> str:
    """``"position error of E (x, y, z): final 1e-09 m, max over the last 90 %: 2e-09 m"``."""
    label, unit = metric_label(key, metric.get("components", ()))
    return (f"{label}: final {metric['final']:.3g} {unit}, "
            f"max over the last 90 %: {metric['max_last_90pct']:.3g} {unit}")


#: The columns a path-following run adds to trajectory.csv.
GUIDANCE_SIGNALS = (
    Signal("y_e", "m", "inertial", "cross-track error of O on the active leg (positive to starboard of the path)",
           "y_e"),
    Signal("z_e", "m", "inertial", "vertical-track error of O on the active leg (positive below the path; 2-D laws: "
           "below the leg's start)", "z_e"),
    Signal("leg", "", "", "active leg k (waypoint k to k+1; n-1: the hold leg after the last waypoint)", "leg"),
    Signal("psi_d", "rad", "inertial", "heading commanded by the guidance law (before the LOS observer)", "ψ_d"),
    Signal("theta_d", "rad", "inertial", "pitch commanded: by alos3d, else the depth loop's wanted pitch", "θ_d"),
    Signal("beta_hat", "rad", "inertial", "estimate of the horizontal crab angle (alos, alos3d; ilos: none, 0)",
           "β̂"),
    Signal("alpha_hat", "rad", "inertial", "estimate of the vertical crab angle (alos3d; else 0)", "α̂"),
    Signal("beta_c", "rad", "inertial", "actual horizontal crab angle, course over ground minus heading (0 at rest)",
           "β_c"),
    Signal("alpha_c", "rad", "inertial", "actual vertical crab angle, pitch minus flight-path angle (0 at rest)",
           "α_c"),
)

#: Their names, in column order.
GUIDANCE_NAMES = tuple(s.name for s in GUIDANCE_SIGNALS)


#: The columns a run in a non-constant ocean adds (:mod:`auvtrack.ocean`): the water at O in NED, then, with
#: waves, the elevation of the sea surface above O.
OCEAN_SIGNALS = (
    Signal("vc_n", "m/s", "inertial", "water velocity at O (current plus wave orbital velocity), north", "v_c north"),
    Signal("vc_e", "m/s", "inertial", "water velocity at O (current plus wave orbital velocity), east", "v_c east"),
    Signal("vc_d", "m/s", "inertial", "water velocity at O (current plus wave orbital velocity), down", "v_c down"),
    Signal("eta_w", "m", "inertial", "wave elevation of the sea surface above O (positive up; only with waves)",
           "η_w"),
)

#: Their names, in column order.
OCEAN_NAMES = tuple(s.name for s in OCEAN_SIGNALS)
