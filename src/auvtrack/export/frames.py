"""Frames of an exported run: Fossen's NED and body axes, ROS's ENU and FLU ones, and quaternions.

auvtrack computes in Fossen's conventions: the inertial frame is North-East-Down (NED), the body
frame Forward-Right-Down (FRD), the attitude the zyx Euler angles ``(phi, theta, psi)`` with
``J1 = Rz(psi) Ry(theta) Rx(phi)`` (body to inertial, :mod:`auvtrack.kinematics.rotations`).
ROS uses East-North-Up (ENU) for world frames (REP 103, "Standard Units of Measure and
Coordinate Conventions"; REP 105, "Coordinate Frames for Mobile Platforms": ``map``) and
Forward-Left-Up (FLU) for the body (REP 103: ``base_link``). The frame names of the export:

``map``
    ENU world frame (REP 105), the root of the tree; same origin as ``map_ned``.
``map_ned``
    the run's NED frame: positions of ``trajectory.csv`` are in it, as written.
``base_link_frd``
    the body frame at the CG (O) with Fossen's axes (FRD): velocities of ``trajectory.csv`` are in it.
``base_link``
    the same origin with REP 103's axes (FLU).
``control_point``
    the control point E, axes parallel to ``base_link``.

Quaternions are ``(x, y, z, w)`` as ``geometry_msgs/Quaternion`` orders them, with ``w >= 0``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.kinematics.rotations import j1

__all__ = ["MAP", "MAP_NED", "BASE_LINK", "BASE_LINK_FRD", "CONTROL_POINT", "NED_TO_ENU", "FRD_TO_FLU",
           "quaternion_from_matrix", "matrix_from_quaternion", "euler_quaternions", "enu_pose"]

MAP, MAP_NED, BASE_LINK, BASE_LINK_FRD, CONTROL_POINT = "map", "map_ned", "base_link", "base_link_frd", \
    "control_point"

#: ``v_ENU = NED_TO_ENU @ v_NED``: east = y, north = x, up = -z (REP 103). A proper rotation (det +1):
#: the rotation of the ``map_ned`` axes in ``map``, pi about (1, 1, 0) / sqrt(2).
NED_TO_ENU: NDArray = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
#: ``v_FLU = FRD_TO_FLU @ v_FRD``: left = -right, up = -down (REP 103); pi about x. Its own inverse.
FRD_TO_FLU: NDArray = np.diag([1.0, -1.0, -1.0])


def quaternion_from_matrix(matrix: ArrayLike) -> NDArray:
    """Unit quaternions of rotation matrices (Shepperd's method: the largest of w, x, y, z is divided by).

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Proper rotation matrices ``R`` (``v_parent = R v_child``).

    Returns
    -------
    ndarray, shape (..., 4)
        ``(x, y, z, w)`` with ``w >= 0``; :func:`matrix_from_quaternion` of it gives ``R`` back to
        rounding (1e-15 per entry).
    """
    m = np.asarray(matrix, dtype=float)
    r = m.reshape(-1, 3, 3)
    trace = r[:, 0, 0] + r[:, 1, 1] + r[:, 2, 2]
    # 4 w^2, 4 x^2, 4 y^2, 4 z^2 from the diagonal; the largest is the best conditioned divisor
    squares = np.stack([1 + trace, 1 + 2 * r[:, 0, 0] - trace, 1 + 2 * r[:, 1, 1] - trace,
                        1 + 2 * r[:, 2, 2] - trace], axis=-1)
    pick = np.argmax(squares, axis=-1)
    skew = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=-1)
    sym = np.stack([r[:, 0, 1] + r[:, 1, 0], r[:, 0, 2] + r[:, 2, 0], r[:, 1, 2] + r[:, 2, 1]], axis=-1)
    # rows: 4 s * (w, x, y, z) for s = the picked component
    products = np.stack([
        np.column_stack([squares[:, 0], skew]),
        np.column_stack([skew[:, 0], squares[:, 1], sym[:, 0], sym[:, 1]]),
        np.column_stack([skew[:, 1], sym[:, 0], squares[:, 2], sym[:, 2]]),
        np.column_stack([skew[:, 2], sym[:, 1], sym[:, 2], squares[:, 3]]),
    ], axis=1)[np.arange(len(r)), pick]
    wxyz = products / (2.0 * np.sqrt(np.take_along_axis(squares, pick[:, None], axis=-1)))
    wxyz *= np.where(wxyz[:, :1] < 0, -1.0, 1.0)
    return np.concatenate([wxyz[:, 1:], wxyz[:, :1]], axis=-1).reshape(m.shape[:-2] + (4,))


def matrix_from_quaternion(quaternion: ArrayLike) -> NDArray:
    """Rotation matrices of unit quaternions ``(x, y, z, w)``, shape ``(..., 4)`` -> ``(..., 3, 3)``."""
    x, y, z, w = np.moveaxis(np.asarray(quaternion, dtype=float), -1, 0)
    rows = ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def euler_quaternions(phi: ArrayLike, theta: ArrayLike, psi: ArrayLike) -> NDArray:
    """Quaternions of zyx Euler angles: the rotation ``J1(phi, theta, psi)`` of FRD body axes in NED.

    Parameters
    ----------
    phi, theta, psi : array_like, shape (n,)
        Roll, pitch and yaw, rad (columns of ``trajectory.csv``).

    Returns
    -------
    ndarray, shape (n, 4)
        ``(x, y, z, w)``, ``w >= 0``: the orientation of ``base_link_frd`` in ``map_ned``.
    """
    return quaternion_from_matrix(j1(np.column_stack([phi, theta, psi])))


def enu_pose(position_ned: ArrayLike, attitude: ArrayLike) -> tuple[NDArray, NDArray]:
    """The pose of the FLU body frame in ENU from a NED position and zyx Euler angles (REP 103).

    Parameters
    ----------
    position_ned : array_like, shape (..., 3)
        ``(x, y, z)``: north, east, down, m.
    attitude : array_like, shape (..., 3)
        ``(phi, theta, psi)``, rad, of the FRD body axes in NED.

    Returns
    -------
    position : ndarray, shape (..., 3)
        ``(east, north, up)`` = ``(y, x, -z)``, m.
    quaternion : ndarray, shape (..., 4)
        Orientation of ``base_link`` (FLU) in ``map`` (ENU): ``NED_TO_ENU @ J1 @ FRD_TO_FLU``; a vehicle
        level on heading psi has the ENU yaw ``pi/2 - psi``.
    """
    position = np.asarray(position_ned, dtype=float) @ NED_TO_ENU.T
    return position, quaternion_from_matrix(NED_TO_ENU @ j1(attitude) @ FRD_TO_FLU)
