"""The topics of an exported run: which the run's columns give, and their messages.

Every kind of run has the pose, velocity, control point, reference, current and errors (the
kinematic columns); a dynamic run adds the forces and moments tau and the velocities asked for, a
run with thrusters their thrusts, a fin vehicle its actuators and velocities over ground, a
path-following run its guidance. A topic whose columns a run does not have is not written.

Per sample (stamped with the sample's simulation time ``t``):

=====================  ==================================  ======================================================
topic                  type                                 columns of ``trajectory.csv``
=====================  ==================================  ======================================================
``/tf``                ``tf2_msgs/TFMessage``              x, y, z, phi, theta, psi (``map_ned`` -> ``base_link_frd``)
``/odom``              ``nav_msgs/Odometry``               x .. psi; u, v, w, p, q, r (twist in ``base_link_frd``)
``/control_point/pose`` ``geometry_msgs/PoseStamped``      xe, ye, ze; phi, theta, psi
``/reference/pose``    ``geometry_msgs/PoseStamped``       xe_ref, ye_ref, ze_ref; phi_ref, theta_ref, psi_ref
``/current``           ``geometry_msgs/Vector3Stamped``    u_c, v_c, w_c (``base_link_frd``)
``/errors``            ``std_msgs/Float64MultiArray``      err_x .. err_psi
``/wrench``            ``geometry_msgs/WrenchStamped``     tau_X .. tau_N (``base_link_frd``)
``/velocity_command``  ``geometry_msgs/TwistStamped``      u_cmd .. r_cmd (NaN: not actuated)
``/ground_velocity``   ``geometry_msgs/Vector3Stamped``    u_g, v_g, w_g
``/water``             ``geometry_msgs/Vector3Stamped``    vc_n, vc_e, vc_d: the water at O (``map_ned``)
``/waves``             ``std_msgs/Float64MultiArray``      eta_w: the sea surface's elevation above O, m (waves)
``/thrusters``         ``std_msgs/Float64MultiArray``      thrust_1 .. thrust_n
``/actuators``         ``std_msgs/Float64MultiArray``      delta_r, delta_s, n_rpm and their commands
``/guidance``          ``std_msgs/Float64MultiArray``      y_e, z_e, leg, psi_d, theta_d, beta_hat, ... alpha_c
``/saturated``         ``std_msgs/Bool``                   saturated
=====================  ==================================  ======================================================

With navigation in the loop (:mod:`auvtrack.navigation.columns`), the filter's side of the run:

===========================  ==============================  ====================================================
topic                        type                            columns of ``trajectory.csv``
===========================  ==============================  ====================================================
``/navigation/odom``         ``nav_msgs/Odometry``           x_hat .. psi_hat; u_hat .. r_hat (what the controller
                                                             read; twist relative to the water, ``base_link_frd``)
``/navigation/errors``       ``std_msgs/Float64MultiArray``  nav_err_x .. nav_err_rz (truth minus estimate)
``/navigation/sd``           ``std_msgs/Float64MultiArray``  sd_x .. sd_bg_z (the filter's standard deviations)
``/navigation/bias``         ``std_msgs/Float64MultiArray``  ba_x .. bg_z (true), ba_x_hat .. bg_z_hat (estimated)
``/navigation/consistency``  ``std_msgs/Float64MultiArray``  nees, nis_<sensor> (NaN in a row without its update)
===========================  ==============================  ====================================================

The filter's covariance is sent as its standard deviations, not in the Odometry's covariance: its
attitude error is a rotation vector in the estimated body axes, which ROS's pose covariance (about the
parent frame's axes) does not express.

Once, at the first sample: ``/reference/path`` (``nav_msgs/Path`` of the reference of E),
``/markers`` (``visualization_msgs/MarkerArray``: the hull as a capsule, the reference and the
travelled path) and ``/summary`` (``std_msgs/String``: summary.json). Frames: :mod:`auvtrack.export.frames`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvtrack.export import messages as m
from auvtrack.export.frames import (
    BASE_LINK,
    BASE_LINK_FRD,
    CONTROL_POINT,
    FRD_TO_FLU,
    MAP,
    MAP_NED,
    NED_TO_ENU,
    euler_quaternions,
    quaternion_from_matrix,
)
from auvtrack.kinematics.rotations import j1
from auvtrack.navigation.columns import BIAS_NAMES, ESTIMATE_NAMES, NIS_NAMES
from auvtrack.navigation.columns import ERROR_NAMES as NAV_ERRORS
from auvtrack.signals import ACTUATOR_NAMES, GUIDANCE_NAMES, OUTPUT_NAMES, VELOCITY_NAMES

__all__ = ["Topic", "topics", "stamps", "HULL_LENGTH", "HULL_DIAMETER", "ERROR_NAMES"]

#: The capsule drawn for the hull: the REMUS 100's 1.6 m x 0.19 m, the hull of the lecture's vehicles too
#: (:mod:`auvtrack.vehicles.spheroid`), centred on O.
HULL_LENGTH, HULL_DIAMETER = 1.6, 0.19
ERROR_NAMES = tuple(f"err_{n}" for n in OUTPUT_NAMES)
_TAU = tuple(f"tau_{n}" for n in "XYZKMN")
_COMMANDS = tuple(f"{n}_cmd" for n in VELOCITY_NAMES)
_IDENTITY = (0.0, 0.0, 0.0, 1.0)
_Q_NED = tuple(quaternion_from_matrix(NED_TO_ENU).tolist())
_Q_FLU = tuple(quaternion_from_matrix(FRD_TO_FLU).tolist())
#: Cylinder of a marker: its axis is z; turned +pi/2 about y it lies along the body's x.
_ALONG_X = (0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5))


@dataclass(frozen=True)
class Topic:
    """One topic of the bag.

    Attributes
    ----------
    name : str
        ``"/odom"``.
    type : str
        ``package/Type`` of its messages (a key of :data:`auvtrack.export.msgdefs.DEFINITIONS`).
    stamps : list of int, shape (k,)
        Log times, ns of simulation time; one per message.
    messages : list of dict, shape (k,)
        The messages (:mod:`auvtrack.export.messages`).
    columns : tuple of str
        The columns of ``trajectory.csv`` its values come from.
    """

    name: str
    type: str
    stamps: list[int]
    messages: list[m.Message]
    columns: tuple[str, ...] = ()


def stamps(t: NDArray) -> list[int]:
    """Simulation times ``t`` (s, shape (n,)) as whole nanoseconds (rounded), the stamps of the messages."""
    return np.rint(np.asarray(t, dtype=float) * m.NANOSECONDS).astype(np.int64).tolist()


def _rows(data: dict[str, NDArray], names: Sequence[str]) -> list[list[float]]:
    return np.column_stack([data[n] for n in names]).tolist()


def _offset(data: dict[str, NDArray], settings: dict) -> list[float]:
    """E from O in body axes (FRD), m: the run's ``settings.control_point``, else from its first row."""
    given = settings.get("control_point") if isinstance(settings, dict) else None
    if isinstance(given, list) and len(given) == 3:
        return [float(v) for v in given]
    first = {k: v[0] for k, v in data.items()}
    moved = np.array([first[n] - first[o] for n, o in (("xe", "x"), ("ye", "y"), ("ze", "z"))])
    return (j1([first["phi"], first["theta"], first["psi"]]).T @ moved).tolist()


def _series(name: str, kind: str, ns: list[int], make, columns: tuple[str, ...], rows) -> Topic:
    return Topic(name, kind, ns, [make(s, *row) for s, *row in zip(ns, *rows)], columns)


def _arrays(data: dict[str, NDArray], ns: list[int]) -> list[Topic]:
    thrusts = tuple(sorted((c for c in data if c.startswith("thrust_")), key=lambda c: int(c[7:])))
    out = []
    for name, columns in (("/errors", ERROR_NAMES), ("/thrusters", thrusts), ("/actuators", ACTUATOR_NAMES),
                          ("/guidance", GUIDANCE_NAMES), ("/waves", ("eta_w",))):
        if columns and all(c in data for c in columns):
            label = ",".join(columns)
            out.append(Topic(name, "std_msgs/Float64MultiArray", ns,
                             [m.float64_array(label, row) for row in _rows(data, columns)], columns))
    return out


def _navigation(data: dict[str, NDArray], ns: list[int]) -> list[Topic]:
    """The filter's topics of a run with navigation in the loop (none without its columns)."""
    if not all(c in data for c in ESTIMATE_NAMES):
        return []
    pose = ESTIMATE_NAMES[:6]
    q = euler_quaternions(*(data[n] for n in pose[3:])).tolist()
    out = [_series("/navigation/odom", "nav_msgs/Odometry", ns,
                   lambda s, p, qi, v: m.odometry(s, MAP_NED, BASE_LINK_FRD, p, qi, v), ESTIMATE_NAMES,
                   (_rows(data, pose[:3]), q, _rows(data, ESTIMATE_NAMES[6:])))]
    groups = (("/navigation/errors", tuple(f"nav_err_{n}" for n in NAV_ERRORS[:9])),
              ("/navigation/sd", tuple(f"sd_{n}" for n in NAV_ERRORS)),
              ("/navigation/bias", BIAS_NAMES + tuple(f"{n}_hat" for n in BIAS_NAMES)),
              ("/navigation/consistency", ("nees",) + tuple(n for n in NIS_NAMES if n in data)))
    for name, columns in groups:
        if all(c in data for c in columns):
            out.append(Topic(name, "std_msgs/Float64MultiArray", ns,
                             [m.float64_array(",".join(columns), row) for row in _rows(data, columns)], columns))
    return out


def _markers(ns: int, reference: list[list[float]], travelled: list[list[float]]) -> m.Message:
    body = HULL_LENGTH - HULL_DIAMETER  # the cylinder between the two half spheres
    hull = (0.95, 0.75, 0.1, 1.0)
    d = HULL_DIAMETER
    return m.marker_array([
        m.marker(ns, BASE_LINK, "hull", 0, m.CYLINDER, q=_ALONG_X, scale=(d, d, body), color=hull),
        m.marker(ns, BASE_LINK, "hull", 1, m.SPHERE, position=(body / 2, 0, 0), scale=(d, d, d), color=hull),
        m.marker(ns, BASE_LINK, "hull", 2, m.SPHERE, position=(-body / 2, 0, 0), scale=(d, d, d), color=hull),
        m.marker(ns, CONTROL_POINT, "control_point", 0, m.SPHERE, scale=(0.08,) * 3, color=(0.85, 0.1, 0.1, 1.0)),
        m.marker(ns, MAP_NED, "reference_path", 0, m.LINE_STRIP, scale=(0.04, 0, 0), color=(0.2, 0.5, 1.0, 0.8),
                 points=reference),
        m.marker(ns, MAP_NED, "travelled_path", 0, m.LINE_STRIP, scale=(0.03, 0, 0), color=(0.9, 0.9, 0.9, 0.8),
                 points=travelled),
    ])


def topics(data: dict[str, NDArray], settings: dict, summary: str) -> list[Topic]:
    """The topics of a run, in the order they are written.

    Parameters
    ----------
    data : dict of str to ndarray, shape (n,)
        The columns of ``trajectory.csv`` (``read_saved(folder)["data"]``); SI units, NED and body axes.
    settings : dict
        ``summary.json``'s settings (the control point E from O).
    summary : str
        The text of ``summary.json``, sent as it is on ``/summary``.

    Returns
    -------
    list of Topic
        Those the columns give (see the module's table); each per-sample topic has n messages.
    """
    ns = stamps(data["t"])
    pos, att = _rows(data, ("x", "y", "z")), ("phi", "theta", "psi")
    q = euler_quaternions(*(data[n] for n in att)).tolist()
    e_pos, ref_pos = _rows(data, ("xe", "ye", "ze")), _rows(data, ("xe_ref", "ye_ref", "ze_ref"))
    ref_q = euler_quaternions(data["phi_ref"], data["theta_ref"], data["psi_ref"]).tolist()
    e_flu = (FRD_TO_FLU @ np.array(_offset(data, settings))).tolist()

    def tf(s: int, p: list[float], qi: list[float]) -> m.Message:
        return m.tf_message([m.transform(s, MAP, MAP_NED, (0.0, 0.0, 0.0), _Q_NED),
                             m.transform(s, MAP_NED, BASE_LINK_FRD, p, qi),
                             m.transform(s, BASE_LINK_FRD, BASE_LINK, (0.0, 0.0, 0.0), _Q_FLU),
                             m.transform(s, BASE_LINK, CONTROL_POINT, e_flu, _IDENTITY)])

    pose_columns = ("x", "y", "z") + att
    out = [
        _series("/tf", "tf2_msgs/TFMessage", ns, tf, pose_columns, (pos, q)),
        _series("/odom", "nav_msgs/Odometry", ns, lambda s, p, qi, v: m.odometry(s, MAP_NED, BASE_LINK_FRD, p, qi, v),
                pose_columns + VELOCITY_NAMES, (pos, q, _rows(data, VELOCITY_NAMES))),
        _series("/control_point/pose", "geometry_msgs/PoseStamped", ns,
                lambda s, p, qi: m.pose_stamped(s, MAP_NED, p, qi), ("xe", "ye", "ze") + att, (e_pos, q)),
        _series("/reference/pose", "geometry_msgs/PoseStamped", ns,
                lambda s, p, qi: m.pose_stamped(s, MAP_NED, p, qi),
                ("xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref"), (ref_pos, ref_q)),
        _series("/current", "geometry_msgs/Vector3Stamped", ns, lambda s, v: m.vector3_stamped(s, BASE_LINK_FRD, v),
                ("u_c", "v_c", "w_c"), (_rows(data, ("u_c", "v_c", "w_c")),)),
    ]
    out += _arrays(data, ns) + _navigation(data, ns)
    for name, kind, make, columns in (
            ("/wrench", "geometry_msgs/WrenchStamped", m.wrench_stamped, _TAU),
            ("/velocity_command", "geometry_msgs/TwistStamped", m.twist_stamped, _COMMANDS),
            ("/ground_velocity", "geometry_msgs/Vector3Stamped", m.vector3_stamped, ("u_g", "v_g", "w_g"))):
        if all(c in data for c in columns):
            out.append(Topic(name, kind, ns, [make(s, BASE_LINK_FRD, row) for s, row in zip(ns, _rows(data, columns))],
                             columns))
    water = ("vc_n", "vc_e", "vc_d")  # the water at O, inertial: in map_ned, as the pose
    if all(c in data for c in water):
        out.append(Topic("/water", "geometry_msgs/Vector3Stamped", ns,
                         [m.vector3_stamped(s, MAP_NED, row) for s, row in zip(ns, _rows(data, water))], water))
    if "saturated" in data:
        out.append(Topic("/saturated", "std_msgs/Bool", ns, [m.boolean(v != 0.0) for v in data["saturated"].tolist()],
                         ("saturated",)))
    first = ns[:1]
    out += [
        Topic("/reference/path", "nav_msgs/Path", first, [m.path(ns[0], MAP_NED, ns, ref_pos, ref_q)],
              ("xe_ref", "ye_ref", "ze_ref", "phi_ref", "theta_ref", "psi_ref")),
        Topic("/markers", "visualization_msgs/MarkerArray", first, [_markers(ns[0], ref_pos, pos)]),
        Topic("/summary", "std_msgs/String", first, [m.string(summary)]),
    ]
    return out
