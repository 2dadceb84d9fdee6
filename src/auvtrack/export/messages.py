"""Builders of ROS 2 messages as the plain dicts ``mcap_ros2`` serialises (CDR is its work, not ours).

Every builder takes Python floats (``ndarray.tolist()`` values: float64 exactly, so a value of
``trajectory.csv`` reaches the bag bit for bit) and returns the nested dict of one message of the
type its name says. Field names are those of the definitions in :mod:`auvtrack.export.msgdefs`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["Message", "NANOSECONDS", "stamp", "header", "vector3", "quaternion", "pose", "transform",
           "tf_message", "pose_stamped", "odometry", "vector3_stamped", "twist_stamped", "wrench_stamped",
           "float64_array", "string", "boolean", "path", "marker", "marker_array"]

#: A message: the nested dict of its fields.
Message = dict[str, Any]
NANOSECONDS = 1_000_000_000
_ZEROS36 = [0.0] * 36  # covariance not known: all zeros (REP 103 leaves it to the publisher)


def stamp(ns: int) -> Message:
    """``builtin_interfaces/Time`` of ``ns`` nanoseconds of simulation time (t = 0 at the run's start)."""
    sec, nanosec = divmod(ns, NANOSECONDS)
    return {"sec": sec, "nanosec": nanosec}


def header(ns: int, frame: str) -> Message:
    """``std_msgs/Header``: the stamp and the frame the message's values are in."""
    return {"stamp": stamp(ns), "frame_id": frame}


def vector3(x: float, y: float, z: float) -> Message:
    """``geometry_msgs/Vector3`` (also the fields of a ``Point``)."""
    return {"x": x, "y": y, "z": z}


def quaternion(q: Sequence[float]) -> Message:
    """``geometry_msgs/Quaternion`` of ``(x, y, z, w)``."""
    return {"x": q[0], "y": q[1], "z": q[2], "w": q[3]}


def pose(position: Sequence[float], q: Sequence[float]) -> Message:
    """``geometry_msgs/Pose``: a position (m) and an orientation ``(x, y, z, w)``."""
    return {"position": vector3(*position), "orientation": quaternion(q)}


def transform(ns: int, parent: str, child: str, translation: Sequence[float], q: Sequence[float]) -> Message:
    """``geometry_msgs/TransformStamped``: the pose of ``child`` in ``parent`` (tf's convention)."""
    return {"header": header(ns, parent), "child_frame_id": child,
            "transform": {"translation": vector3(*translation), "rotation": quaternion(q)}}


def tf_message(transforms: list[Message]) -> Message:
    """``tf2_msgs/TFMessage`` of some ``TransformStamped``."""
    return {"transforms": transforms}


def pose_stamped(ns: int, frame: str, position: Sequence[float], q: Sequence[float]) -> Message:
    """``geometry_msgs/PoseStamped``."""
    return {"header": header(ns, frame), "pose": pose(position, q)}


def odometry(ns: int, frame: str, child: str, position: Sequence[float], q: Sequence[float],
             velocity: Sequence[float]) -> Message:
    """``nav_msgs/Odometry``: the pose of ``child`` in ``frame``; its twist ``(u, v, w, p, q, r)``, ``child``'s axes."""
    return {"header": header(ns, frame), "child_frame_id": child,
            "pose": {"pose": pose(position, q), "covariance": _ZEROS36},
            "twist": {"twist": {"linear": vector3(*velocity[:3]), "angular": vector3(*velocity[3:])},
                      "covariance": _ZEROS36}}


def vector3_stamped(ns: int, frame: str, v: Sequence[float]) -> Message:
    """``geometry_msgs/Vector3Stamped``."""
    return {"header": header(ns, frame), "vector": vector3(*v)}


def twist_stamped(ns: int, frame: str, velocity: Sequence[float]) -> Message:
    """``geometry_msgs/TwistStamped`` of ``(u, v, w, p, q, r)``, m/s and rad/s."""
    return {"header": header(ns, frame), "twist": {"linear": vector3(*velocity[:3]), "angular": vector3(*velocity[3:])}}


def wrench_stamped(ns: int, frame: str, tau: Sequence[float]) -> Message:
    """``geometry_msgs/WrenchStamped`` of ``tau = (X, Y, Z, K, M, N)``, N and N m."""
    return {"header": header(ns, frame), "wrench": {"force": vector3(*tau[:3]), "torque": vector3(*tau[3:])}}


def float64_array(labels: str, values: list[float]) -> Message:
    """``std_msgs/Float64MultiArray``: one dimension whose label names the entries (comma-separated)."""
    n = len(values)
    return {"layout": {"dim": [{"label": labels, "size": n, "stride": n}], "data_offset": 0}, "data": values}


def string(text: str) -> Message:
    """``std_msgs/String``."""
    return {"data": text}


def boolean(value: bool) -> Message:
    """``std_msgs/Bool``."""
    return {"data": value}


def path(ns: int, frame: str, stamps: Sequence[int], positions: Sequence[Sequence[float]],
         quaternions: Sequence[Sequence[float]]) -> Message:
    """``nav_msgs/Path``: one ``PoseStamped`` per sample, each with its own stamp."""
    return {"header": header(ns, frame),
            "poses": [pose_stamped(s, frame, p, q) for s, p, q in zip(stamps, positions, quaternions)]}


#: visualization_msgs/Marker types used (the constants of its definition).
SPHERE, CYLINDER, LINE_STRIP = 2, 3, 4


def marker(ns: int, frame: str, namespace: str, ident: int, kind: int, *, position: Sequence[float] = (0, 0, 0),
           q: Sequence[float] = (0.0, 0.0, 0.0, 1.0), scale: Sequence[float] = (1, 1, 1),
           color: Sequence[float] = (0.5, 0.5, 0.5, 1.0), points: Sequence[Sequence[float]] = ()) -> Message:
    """``visualization_msgs/Marker``, added for ever (lifetime 0) and locked to its frame.

    Parameters
    ----------
    kind : int
        :data:`SPHERE`, :data:`CYLINDER` (axis along its z) or :data:`LINE_STRIP` (``points``; ``scale[0]``
        the line width, m).
    scale : sequence of 3 floats
        Size along the marker's axes, m.
    color : sequence of 4 floats
        RGBA in [0, 1].
    """
    return {"header": header(ns, frame), "ns": namespace, "id": ident, "type": kind, "action": 0,
            "pose": pose(position, q), "scale": vector3(*scale),
            "color": dict(zip("rgba", color)), "lifetime": {"sec": 0, "nanosec": 0}, "frame_locked": True,
            "points": [vector3(*p) for p in points]}


def marker_array(markers: list[Message]) -> Message:
    """``visualization_msgs/MarkerArray``."""
    return {"markers": markers}
