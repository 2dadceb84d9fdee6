"""The REMUS 100 AUV: Fossen's published 6-DOF model (Fossen 2021, section 8.4.2).

A 1.6 m, 19 cm cylinder-shaped AUV steered by a tail rudder and stern planes
and driven by one propeller. The numbers and equations are those of Fossen's
PythonVehicleSimulator ``remus100.py`` (where MSS ``remus100.m`` differs,
PythonVehicleSimulator's are taken: 31.03 kg, 15 deg fins), so that results
compare with it number for number.

Body origin O is the hull centre (CO); the CG is 2 cm below it,
``r_g = (0, 0, 0.02)`` m, the centre of buoyancy at O, and W = B. The equations
of motion, in body axes of O, relative to the water::

    M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau_hull(nu_r) + tau_act
    nu_dot = nu_r_dot + nu_c_dot

with ``M = M_RB + M_A``, ``C = C_RB + C_A`` (C_A with the published entries
zeroed), linear damping D from time constants, ``tau_hull`` the hull lift/drag
and cross-flow drag, and ``tau_act`` the fins and propeller.

The sea current
---------------
The published model turns the inertial current into body axes by the heading
alone, ``nu_c1 = Rz(psi)^T v_c``, and takes ``nu_c_dot = (r v_c, -r u_c, 0)``:
exact for level flight, an approximation when the vehicle pitches or rolls.
That is the default (``current_axes="yaw"``); ``current_axes="full"`` uses
``nu_c1 = J1(eta)^T v_c`` and ``nu_c1_dot = nu_c1 x omega``, exact for a
constant inertial current at any attitude.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.errors import ConfigError
from auvtrack.rules import finite_floats
from auvtrack.vehicles import torpedo
from auvtrack.vehicles.fins import Fin
from auvtrack.vehicles.hull import CrossFlowDrag, spheroid_k_factors
from auvtrack.vehicles.propeller import Propeller
from auvtrack.vehicles.rigid_body import coriolis_from_mass, rigid_body_mass

__all__ = ["Remus100", "remus100", "CA_ZEROED"]

#: Entries (0-based) of C_A the published model sets to zero: the Munk moment in
#: yaw and the pitch terms that destabilise the model without quadratic
#: rotational damping. Pairs (i, j), (j, i), so C stays skew-symmetric.
CA_ZEROED = ((0, 4), (4, 0), (2, 4), (4, 2), (0, 5), (5, 0), (1, 5), (5, 1))

GRAVITY = 9.81          # m/s^2
RHO = 1026.0            # kg/m^3
LENGTH = 1.6            # m
DIAMETER = 0.19         # m
R_G = (0.0, 0.0, 0.02)  # CG from O = CO, m
R_B = (0.0, 0.0, 0.0)   # CB from O, m
FIN_AREA = 0.00665      # one fin, m^2
FIN_LIMIT = math.radians(15.0)
RPM_LIMIT = 1525.0
FIN_TIME_CONSTANT = 0.1  # s
RPM_TIME_CONSTANT = 1.0  # s


@functools.lru_cache(maxsize=8)
def _unit_coriolis(rigid_body_mass: bytes, added_mass: bytes) -> NDArray:
    """C(e_j) for the six unit vectors e_j (C(nu) is linear in nu), C_A masked: (6, 6, 6), read-only.

    Keyed on the two mass matrices' bytes (float64, 6 x 6): the same masses, the same basis, made once a
    process (it is most of a model's construction, which every run of a sweep repeats).
    """
    m_rb = np.frombuffer(rigid_body_mass).reshape(6, 6)
    m_a = np.frombuffer(added_mass).reshape(6, 6)
    basis = np.empty((6, 6, 6))
    for j, e in enumerate(np.eye(6)):
        c_a = coriolis_from_mass(m_a, e)
        for i, k in CA_ZEROED:
            c_a[i, k] = 0.0
        basis[j] = coriolis_from_mass(m_rb, e) + c_a
    basis.setflags(write=False)
    return basis


class Remus100:
    """The REMUS 100 model: accelerations, actuator forces and actuator dynamics.

    Parameters
    ----------
    current_axes : {"yaw", "full"}, optional
        How the inertial current is turned into body axes: by the heading only,
        as published (default), or by the full attitude (see the module notes).
    fin_limit : float, optional
        Largest rudder and stern-plane angle, rad (15 deg as published).
    rpm_limit : float, optional
        Largest propeller speed, rpm (1525).
    fin_time_constant, rpm_time_constant : float, optional
        First-order lags of the fins (0.1 s) and of the propeller (1 s).

    Attributes
    ----------
    mass : float
        31.03 kg, the water displaced by the spheroid with semi-axes L/2, d/2.
    mass_matrix : ndarray, shape (6, 6)
        M = M_RB + M_A about O.
    rudder, stern_planes : Fin
    propeller : Propeller
    """

    state_names = ("delta_r", "delta_s", "n")

    def __init__(self, *, current_axes: str = "yaw", fin_limit: float = FIN_LIMIT, rpm_limit: float = RPM_LIMIT,
                 fin_time_constant: float = FIN_TIME_CONSTANT, rpm_time_constant: float = RPM_TIME_CONSTANT):
        if current_axes not in ("yaw", "full"):
            raise ConfigError("current_axes", f"must be 'yaw' or 'full', got {current_axes!r}")
        for key, value in (("fin_limit", fin_limit), ("rpm_limit", rpm_limit),
                           ("fin_time_constant", fin_time_constant), ("rpm_time_constant", rpm_time_constant)):
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ConfigError(key, f"must be a positive number, got {value!r}")
        if fin_limit >= math.pi / 2:
            raise ConfigError("fin_limit", f"must be below 90 deg, got {math.degrees(fin_limit):g} deg")
        self.current_axes = current_axes
        self.name = "remus100"
        self.origin = "the centre of the hull (CO); CG 2 cm below it"
        self.length, self.diameter, self.rho = LENGTH, DIAMETER, RHO
        a, b = LENGTH / 2.0, DIAMETER / 2.0
        self.r_g, self.r_b = np.array(R_G), np.array(R_B)

        # Mass and inertia of the spheroid (at the CG), moved to O.
        self.mass = 4.0 / 3.0 * math.pi * RHO * a * b**2
        ix = 0.4 * self.mass * b**2
        iy = 0.2 * self.mass * (a**2 + b**2)
        self.weight = self.buoyancy = self.mass * GRAVITY
        self.rigid_body_mass = rigid_body_mass(self.mass, [ix, iy, iy], self.r_g)
        k1, k2, k_prime = spheroid_k_factors(a, b)
        self.added_mass = np.diag([self.mass * k1, self.mass * k2, self.mass * k2, 0.3 * ix,
                                   k_prime * iy, k_prime * iy])
        self.mass_matrix = self.rigid_body_mass + self.added_mass
        self.mass_inverse = np.linalg.inv(self.mass_matrix)
        self.mass_matrix_inv = self.mass_inverse  # the name VehicleModel uses (a computed-torque law reads either)

        basis = _unit_coriolis(self.rigid_body_mass.tobytes(), self.added_mass.tobytes())
        # shape (36, 6): C(nu) = (basis @ nu).reshape(6, 6)
        self._coriolis_basis = np.ascontiguousarray(basis.reshape(6, 36).T)
        # Q[i, j, k] = C(e_j)[i, k], row-major: C(nu) nu for the compiled quadratic form (vehicles.forces)
        self._quadratic = np.ascontiguousarray(basis.transpose(1, 0, 2)).ravel()

        # Linear damping from time constants (surge, sway, heave: 20 s; yaw: 1 s)
        # and damping ratios (roll 0.3, pitch 0.8) at the restoring frequencies.
        mdiag = np.diag(self.mass_matrix)
        bg = self.weight * (self.r_g[2] - self.r_b[2])
        w_roll, w_pitch = math.sqrt(bg / mdiag[3]), math.sqrt(bg / mdiag[4])
        self.linear_damping = np.array([mdiag[0] / 20.0, mdiag[1] / 20.0, mdiag[2] / 20.0,
                                        2.0 * 0.3 * w_roll * mdiag[3], 2.0 * 0.8 * w_pitch * mdiag[4],
                                        mdiag[5] / 1.0])


        # Hull: wing area 70 % of L d, parasitic drag Cd = 0.42 on the frontal area.
        self.wing_area = 0.7 * LENGTH * DIAMETER
        self.cd0 = 0.42 * math.pi * b**2 / self.wing_area
        self.cross_flow = CrossFlowDrag(LENGTH, DIAMETER, DIAMETER, rho=RHO)

        self.rudder = Fin(area=2 * FIN_AREA, lift_slope=0.5, x=-a, limit=fin_limit, rho=RHO)
        self.stern_planes = Fin(area=2 * FIN_AREA, lift_slope=0.7, x=-a, limit=fin_limit, rho=RHO)
        self.propeller = Propeller(diameter=0.14, rho=RHO, kt0=0.4566, kq0=0.0700, kt_max=0.1798,
                                   kq_max=0.0312, ja_max=0.6632, wake=0.944, thrust_deduction=0.1,
                                   torque_scale=0.1, rpm_limit=rpm_limit)
        self.limits = np.array([fin_limit, fin_limit, rpm_limit])
        self.time_constants = np.array([fin_time_constant, fin_time_constant, rpm_time_constant])
        #: The numbers the compiled statements read (:func:`auvtrack.vehicles.torpedo.pack`), shape (torpedo.SIZE,).
        self.packed = torpedo.pack(self)

    # ------------------------------------------------------------------ current
    def current_velocity(self, eta: ArrayLike, nu: ArrayLike, current: ArrayLike | None,
                         current_rate: ArrayLike | None = None) -> tuple[NDArray, NDArray]:
        """The current in body axes and its rate of change.

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O, NED (m, rad).
        nu : array_like, shape (6,)
            Velocity of O, body axes (m/s, rad/s).
        current : array_like, shape (3,), or None
            Inertial (NED) current velocity, m/s; None for still water.
        current_rate : array_like, shape (3,), optional
            Its time derivative in inertial axes, m/s^2, for a current that
            changes in time (default constant); turned into body axes like the current.

        Returns
        -------
        nu_c1, nu_c1_dot : ndarray, shape (3,)
            Linear current velocity in body axes (m/s) and its time derivative (m/s^2).
        """
        c, c_dot = self._current(eta, nu, current, current_rate)
        return np.array(c), np.array(c_dot)

    def _current(self, eta, nu, current, current_rate=None) -> tuple[tuple[float, ...], tuple[float, ...]]:
        if current is None:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        vx, vy, vz = (float(v) for v in current)
        ax, ay, az = (0.0, 0.0, 0.0) if current_rate is None else (float(v) for v in current_rate)
        c = torpedo.water(self.packed, 0, float(eta[3]), float(eta[4]), float(eta[5]), float(nu[3]), float(nu[4]),
                          float(nu[5]), vx, vy, vz, ax, ay, az)
        return c[:3], c[3:]

    # ------------------------------------------------------------------ forces
    def clip_controls(self, controls: ArrayLike) -> NDArray:
        """Actuator positions clipped to the limits, shape (3,): (delta_r rad, delta_s rad, n rpm)."""
        return np.clip(np.asarray(controls, dtype=float), -self.limits, self.limits)

    def actuator_forces(self, nu: ArrayLike, nu_r: ArrayLike, controls: ArrayLike) -> NDArray:
        """Generalised force of the fins and the propeller about O, body axes, shape (6,).

        Parameters
        ----------
        nu : array_like, shape (6,)
            Velocity of O (its |(u, v, w)| sets the propeller's advance speed).
        nu_r : array_like, shape (6,)
            Velocity relative to the water (it sets the flow over the fins).
        controls : array_like, shape (3,)
            Rudder angle (rad), stern-plane angle (rad), propeller speed (rpm);
            clipped to the limits here.

        Returns
        -------
        ndarray, shape (6,)
            (X, Y, Z, K, M, N) in N and N m.
        """
        nu1 = np.asarray(nu, dtype=float)[:3].tolist()
        nu_r1 = np.asarray(nu_r, dtype=float)[:3].tolist()
        return np.array(self._actuator_tau(nu1, nu_r1, np.asarray(controls, dtype=float)))

    def _actuator_tau(self, nu1, nu_r1, controls) -> tuple[float, ...]:
        u, v, w = nu1
        ur, vr, wr = nu_r1
        return torpedo.actuator_forces(self.packed, 0, float(u), float(v), float(w), float(ur), float(vr), float(wr),
                                       float(controls[0]), float(controls[1]), float(controls[2]))

    def hull_forces(self, eta: ArrayLike, nu_r: ArrayLike) -> NDArray:
        """Everything but the actuators and inertia: ``tau_hull - C nu_r - D nu_r - g``, shape (6,).

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O, NED (only roll and pitch enter, through g).
        nu_r : array_like, shape (6,)
            Velocity relative to the water, body axes.

        Returns
        -------
        ndarray, shape (6,)
            Hull lift/drag and cross-flow drag, minus Coriolis-centripetal,
            linear damping and restoring forces; N and N m.
        """
        return self._hull_tau(np.asarray(eta, dtype=float), np.asarray(nu_r, dtype=float))

    def _hull_tau(self, eta: NDArray, nu_r: NDArray) -> NDArray:
        return np.array(self._hull_list(eta.tolist(), nu_r.tolist()))

    def forces_list(self, eta, nu_r) -> list[float]:
        """``C nu_r + D nu_r + g - tau_hull`` = ``-hull_forces`` on floats: what stands beside tau, 6 floats.

        The bias a computed-torque law cancels (``M nu_r_dot + forces = tau_act``),
        as :meth:`VehicleModel.forces_list`; ``eta``, ``nu_r`` sequences of 6 floats.
        """
        return [-f for f in self._hull_list(eta, nu_r)]

    def _hull_list(self, eta, nu_r) -> list[float]:
        """:meth:`hull_forces` on sequences of floats, as a list: the integrator's hot path (no NumPy)."""
        ur, vr, wr, p, q, r = (float(v) for v in nu_r)
        return list(torpedo.hull_forces(self.packed, 0, float(eta[3]), float(eta[4]), ur, vr, wr, p, q, r))

    def coriolis(self, nu_r: ArrayLike) -> NDArray:
        """C(nu_r) = C_RB + C_A with the published C_A entries zeroed, shape (6, 6)."""
        return (self._coriolis_basis @ np.asarray(nu_r, dtype=float)).reshape(6, 6)

    # ------------------------------------------------------------------ dynamics
    def acceleration(self, eta: ArrayLike, nu: ArrayLike, controls: ArrayLike,
                     current: ArrayLike | None = None, current_rate: ArrayLike | None = None) -> NDArray:
        """Acceleration nu_dot of O in body axes, shape (6,).

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O = CO: (x, y, z) NED in m, (phi, theta, psi) zyx Euler in rad.
        nu : array_like, shape (6,)
            Velocity of O in body axes, (u, v, w) m/s and (p, q, r) rad/s.
        controls : array_like, shape (3,)
            Actual actuator positions: rudder angle (rad), stern-plane angle
            (rad), propeller speed (rpm); clipped to the limits.
        current : array_like, shape (3,), optional
            Inertial (NED) current velocity, m/s; default still water.
        current_rate : array_like, shape (3,), optional
            Its inertial time derivative, m/s^2; default a constant current.

        Returns
        -------
        ndarray, shape (6,)
            ``nu_dot = nu_c_dot + M^-1 (tau_act + hull_forces)``, m/s^2 and rad/s^2.

        Raises
        ------
        ConfigError
            (a ValueError) naming the argument that is not the right number of finite numbers.
        """
        return np.array(self.acceleration_list(
            finite_floats(eta, 6, "eta"), finite_floats(nu, 6, "nu"), finite_floats(controls, 3, "controls"),
            None if current is None else finite_floats(current, 3, "current"),
            None if current_rate is None else finite_floats(current_rate, 3, "current_rate")))

    def acceleration_list(self, eta, nu, controls, current=None, current_rate=None) -> list[float]:
        """:meth:`acceleration` on sequences of floats, returning a list of 6 floats: the fast path."""
        vx, vy, vz = (0.0, 0.0, 0.0) if current is None else (float(v) for v in current)
        ax, ay, az = (0.0, 0.0, 0.0) if current_rate is None else (float(v) for v in current_rate)
        phi, theta, psi = float(eta[3]), float(eta[4]), float(eta[5])
        u, v, w, p, q, r = (float(v) for v in nu)
        return list(torpedo.acceleration(self.packed, 0, phi, theta, psi, u, v, w, p, q, r,
                                         float(controls[0]), float(controls[1]), float(controls[2]),
                                         vx, vy, vz, ax, ay, az))

    def actuator_rates(self, actual: ArrayLike, commanded: ArrayLike) -> NDArray:
        """Rates of the actuator positions: first-order lags towards the clipped command, shape (3,).

        ``x_dot = (clip(x_cmd) - x) / T`` with T = (0.1, 0.1, 1) s: a position
        that starts within the limits stays within them.

        Parameters
        ----------
        actual : array_like, shape (3,)
            (delta_r rad, delta_s rad, n rpm) now.
        commanded : array_like, shape (3,)
            Commanded positions, same units.

        Returns
        -------
        ndarray, shape (3,)
            rad/s, rad/s, rpm/s.
        """
        return (self.clip_controls(commanded) - np.asarray(actual, dtype=float)) / self.time_constants


def remus100(**options) -> Remus100:
    """The REMUS 100 of Fossen (2021) as published; ``options`` are those of :class:`Remus100`."""
    return Remus100(**options)
