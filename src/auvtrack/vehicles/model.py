"""Fossen's 6-DOF model of a submerged vehicle in relative velocity.

    eta_dot = J(eta) nu
    M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau
    nu_dot = nu_r_dot + nu_c_dot

with ``nu_r = nu - nu_c`` the velocity relative to the water and
``nu_c = (J1(eta)^T v_c, 0, 0, 0)`` the sea current in body axes (``v_c`` its
inertial NED velocity). Differentiating ``nu_c`` along the motion
(``d/dt J1^T = -S(omega) J1^T``) gives

    nu_c_dot = (-omega x nu_c1 + J1^T dv_c/dt, 0, 0, 0),

which is ``(-omega x nu_c1, 0)`` for a constant current.

- ``M = M_RB + M_A``, symmetric positive definite (validated).
- ``C(nu_r) = C_RB(nu_r) + C_A(nu_r)``, both from Fossen's Theorem 3.2 ("m2c"),
  which is linear in the mass matrix, so ``C = m2c(M, nu_r)``: skew-symmetric.
- ``D(nu_r) = D_lin + D_quad diag(|nu_r|)``; with diagonal ``D_quad`` this is
  ``D_lin + diag(d_quad |nu_r|)``.
- ``g(eta)``: weight ``W = m g`` at ``r_g`` and buoyancy ``B`` at ``r_b``
  (:func:`~auvtrack.vehicles.rigid_body.restoring_forces`).

Axes: body axes of the body origin O (x forward, y starboard, z down); forces
N, moments N m about O, velocities m/s and rad/s. Where O is depends on the
vehicle; every model states it in :attr:`VehicleModel.origin`.

The right-hand side is evaluated 10^4 to 10^5 times per run, so the per-call
methods work on Python floats with ``M^-1`` and the entries of every matrix
precomputed at construction; the matrix-valued methods (:meth:`coriolis`,
:meth:`damping`) are for tests, documentation and controllers that want them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.errors import ConfigError
from auvtrack.kinematics.products import body_current_rate, rotate_back
from auvtrack.kinematics.rotations import j1_entries
from auvtrack.rules import (
    DENSITY,
    GRAVITY,
    GYRATION,
    MASS,
    OFFSET,
    check_magnitudes,
    finite_floats,
    within,
    within_norm,
)
from auvtrack.vehicles import forces
from auvtrack.vehicles.rigid_body import coriolis_from_mass, restoring_forces, rigid_body_mass

__all__ = ["VehicleModel"]


def _matrix6(value, name: str, *, nonnegative_diagonal: bool = True) -> NDArray:
    """A 6x6 matrix from a 6-vector (diagonal) or a 6x6 array; finite."""
    a = check_magnitudes(name, value)
    if a.shape == (6,):
        a = np.diag(a)
    if a.shape != (6, 6):
        raise ConfigError(name, f"expected 6 numbers (a diagonal) or a 6x6 matrix, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(name, "must be finite")
    if nonnegative_diagonal and np.any(np.diag(a) < 0):
        raise ConfigError(name, f"diagonal must be >= 0, got {np.diag(a).tolist()}")
    return a


def _vector3(value, name: str) -> NDArray:
    a = check_magnitudes(name, value)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ConfigError(name, f"expected 3 finite numbers, got {value!r}")
    within_norm(a.tolist(), name, OFFSET)  # r_g, r_b: points of this vehicle, not kilometres away
    return a


def _check_inertia(inertia: NDArray, mass: float) -> None:
    """Refuse an inertia no body has: principal moments breaking the triangle rule, or a size out of range.

    For any distribution of mass the principal moments obey ``I_1 + I_2 >= I_3`` (``I_x + I_y = integral of
    (x^2 + y^2 + 2 z^2) dm >= I_z``; equal for a flat body), and ``sqrt(I / m)``, the radius of gyration,
    is about a third of the body's size (:data:`auvtrack.rules.GYRATION`).
    """
    moments = np.linalg.eigvalsh(inertia)
    if moments[0] + moments[1] < moments[2] * (1 - 1e-9):
        raise ConfigError("inertia", f"principal moments {', '.join(f'{v:.4g}' for v in moments)} kg m^2 break "
                          f"the triangle rule I_1 + I_2 >= I_3 that every body obeys")
    for value in (moments[0], moments[2]):
        try:
            within(math.sqrt(value / mass), "inertia", GYRATION)
        except ConfigError as err:
            raise ConfigError("inertia", f"radius of gyration sqrt(I/m) = {err.message}") from None


def _positive(value, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, f"must be a number > 0, got {value!r}") from None
    if not (v > 0 and math.isfinite(v)):
        raise ConfigError(name, f"must be > 0, got {value!r}")
    return v


class VehicleModel:
    """Fossen's 6-DOF model of one vehicle: M, C(nu_r), D(nu_r), g(eta).

    Parameters
    ----------
    mass : float
        m, kg, > 0.
    inertia : array_like, shape (3,) or (3, 3)
        Inertia tensor about the CG, body axes, kg m^2 (a diagonal may be
        given); symmetric positive definite.
    r_g, r_b : array_like, shape (3,)
        CG and centre of buoyancy from the body origin O, body axes, m.
    buoyancy : float, optional
        B, N. Default: ``rho * gravity * volume`` when ``volume`` is given,
        else ``W = m g`` (neutrally buoyant). Not both.
    volume : float, optional
        Displaced volume, m^3.
    rho : float
        Water density, kg/m^3 (used with ``volume``).
    gravity : float
        g, m/s^2.
    added_mass : array_like, shape (6,) or (6, 6)
        M_A about O, kg, kg m, kg m^2 (a diagonal may be given).
    linear_damping : array_like, shape (6,) or (6, 6)
        D_lin, N s/m and N m s (about O); diagonal >= 0.
    quadratic_damping : array_like, shape (6,) or (6, 6)
        D_quad: the damping force is ``D_quad (|nu_r| * nu_r)`` (elementwise
        product), N s^2/m^2 and N m s^2; diagonal >= 0.
    origin : str
        Where O is on this vehicle, in words ("the CG", "the centre of the
        hull, CO"); shown in descriptions.
    name : str
        For messages.

    Raises
    ------
    ConfigError
        Naming the argument when a value is invalid: ``mass`` not > 0,
        ``inertia`` or ``added_mass`` making M not symmetric positive
        definite, a negative damping diagonal, both ``buoyancy`` and
        ``volume``; or a number no vehicle has (:mod:`auvtrack.rules`'
        physical bounds): ``mass`` outside 1 g to 100,000 t, an ``inertia``
        whose principal moments break ``I_1 + I_2 >= I_3`` or whose radius of
        gyration is outside 0.1 mm to 1 km, ``r_g`` or ``r_b`` more than 1 km
        from O, ``gravity`` outside 0.1-30 m/s^2, ``rho`` outside
        400-2,000 kg/m^3.

    Notes
    -----
    The methods that take ``eta``, ``nu``, ``nu_r``, ``tau`` accept any
    sequence of 6 floats (lists are fastest) and return arrays of shape (6,).
    """

    def __init__(self, mass: float, inertia: ArrayLike, r_g: ArrayLike = (0.0, 0.0, 0.0),
                 r_b: ArrayLike = (0.0, 0.0, 0.0), *, buoyancy: float | None = None, volume: float | None = None,
                 rho: float = 1025.0, gravity: float = 9.81, added_mass: ArrayLike = (0.0,) * 6,
                 linear_damping: ArrayLike = (0.0,) * 6, quadratic_damping: ArrayLike = (0.0,) * 6,
                 origin: str = "unspecified", name: str = ""):
        self.name = name
        self.origin = origin
        self.mass = within(_positive(mass, "mass"), "mass", MASS)
        self.gravity = within(_positive(gravity, "gravity"), "gravity", GRAVITY)
        self.rho = within(_positive(rho, "rho"), "rho", DENSITY)
        inertia = check_magnitudes("inertia", inertia)
        if inertia.shape == (3,):
            inertia = np.diag(inertia)
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise ConfigError("inertia", f"expected 3 numbers (a diagonal) or a 3x3 matrix, got shape {inertia.shape}")
        if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12) or np.any(np.linalg.eigvalsh(inertia) <= 0):
            raise ConfigError("inertia", "must be symmetric positive definite")
        _check_inertia(inertia, self.mass)
        self.inertia = inertia
        self.r_g = _vector3(r_g, "r_g")
        self.r_b = _vector3(r_b, "r_b")
        self.weight = self.mass * self.gravity
        if buoyancy is not None and volume is not None:
            raise ConfigError("buoyancy", "give buoyancy or volume, not both")
        self.volume = None if volume is None else _positive(volume, "volume")  #: m^3, or None: B given
        if self.volume is not None:
            self.buoyancy = self.rho * self.gravity * self.volume
        elif buoyancy is not None:
            self.buoyancy = _positive(buoyancy, "buoyancy")
        else:
            self.buoyancy = self.weight
        self.rigid_body_mass = rigid_body_mass(self.mass, inertia, self.r_g)
        self.added_mass = _matrix6(added_mass, "added_mass")
        m = self.rigid_body_mass + self.added_mass
        if not np.allclose(m, m.T, rtol=1e-9, atol=1e-12):
            raise ConfigError("added_mass", "must be symmetric (M = M_RB + M_A must be)")
        m = 0.5 * (m + m.T)
        if np.linalg.eigvalsh(m)[0] <= 0:
            raise ConfigError("added_mass", "M = M_RB + M_A must be positive definite")
        self.mass_matrix = m
        self.mass_matrix_inv = np.linalg.inv(m)
        self.linear_damping = _matrix6(linear_damping, "linear_damping")
        self.quadratic_damping = _matrix6(quadratic_damping, "quadratic_damping")
        from auvtrack.rules import check_dissipative, check_dissipative_quadratic  # damping takes energy out

        check_dissipative(self.linear_damping, "linear_damping")
        check_dissipative_quadratic(self.quadratic_damping, "quadratic_damping")
        for a in (self.mass_matrix, self.mass_matrix_inv, self.linear_damping, self.quadratic_damping,
                  self.rigid_body_mass, self.added_mass, self.inertia, self.r_g, self.r_b):
            a.flags.writeable = False
        self._compile()

    def _compile(self) -> None:
        """The model's numbers packed for the compiled equations of motion (:mod:`.forces`)."""
        w, b = self.weight, self.buoyancy
        self.packed = forces.pack(self.mass_matrix, self.mass_matrix_inv, self.linear_damping,
                                  self.quadratic_damping, w - b, w * self.r_g - b * self.r_b)
        self.packed.flags.writeable = False
        self.relative_acceleration_list((0.0,) * 6, (0.0,) * 6, (0.0,) * 6)  # compiled now, not in a run's budget

    # ----------------------------------------------------------------- matrices
    def coriolis(self, nu_r: ArrayLike) -> NDArray:
        """C(nu_r) = C_RB + C_A by Fossen's Theorem 3.2, shape (6, 6), skew-symmetric."""
        return coriolis_from_mass(self.mass_matrix, np.asarray(nu_r, dtype=float))

    def damping(self, nu_r: ArrayLike) -> NDArray:
        """D(nu_r) = D_lin + D_quad diag(|nu_r|), shape (6, 6)."""
        return self.linear_damping + self.quadratic_damping * np.abs(np.asarray(nu_r, dtype=float))

    def restoring(self, eta: ArrayLike) -> NDArray:
        """g(eta), body axes, shape (6,): weight at r_g and buoyancy at r_b (only phi, theta enter)."""
        return restoring_forces(np.asarray(eta, dtype=float)[3:6], self.weight, self.buoyancy, self.r_g, self.r_b)

    def potential_energy(self, eta: ArrayLike) -> float:
        """Potential energy of weight and buoyancy, J (an additive constant aside).

        ``U = -(W - B) z - e3^T J1(eta) (W r_g - B r_b)`` (NED: z down), whose
        rate along any motion is ``nu^T g(eta)``: with ``g`` on the left of the
        equations of motion, ``1/2 nu^T M nu + U`` changes only by the work of
        tau and the damping.
        """
        eta = np.asarray(eta, dtype=float)
        phi, theta = eta[3], eta[4]
        third_row = np.array([-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi)])
        return float(-(self.weight - self.buoyancy) * eta[2]
                     - third_row @ (self.weight * self.r_g - self.buoyancy * self.r_b))

    # ------------------------------------------------------- per-call kernels
    def forces_list(self, eta: Sequence[float], nu_r: Sequence[float]) -> list[float]:
        """``C(nu_r) nu_r + D(nu_r) nu_r + g(eta)`` as a list of 6 floats (N, N m): the fast kernel.

        Parameters
        ----------
        eta : sequence of 6 floats
            Pose of O (x, y, z, phi, theta, psi), NED, m and rad.
        nu_r : sequence of 6 floats
            Velocity of O relative to the water, body axes, m/s and rad/s.
        """
        phi, theta = float(eta[3]), float(eta[4])
        u, v, w, p, q, r = map(float, nu_r)
        return list(forces.forces(self.packed, 0, math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                                  u, v, w, p, q, r))

    def relative_acceleration_list(self, eta: Sequence[float], nu_r: Sequence[float],
                                   tau: Sequence[float]) -> list[float]:
        """``nu_r_dot = M^-1 (tau - C nu_r - D nu_r - g)`` as a list of 6 floats: the fast kernel."""
        phi, theta = float(eta[3]), float(eta[4])
        u, v, w, p, q, r = map(float, nu_r)
        t0, t1, t2, t3, t4, t5 = map(float, tau)
        return list(forces.relative_acceleration(self.packed, 0, math.cos(phi), math.sin(phi), math.cos(theta),
                                                 math.sin(theta), u, v, w, p, q, r, t0, t1, t2, t3, t4, t5))

    def acceleration_list(self, eta: Sequence[float], nu: Sequence[float], tau: Sequence[float],
                          current_inertial: Sequence[float] | None = None,
                          current_rate_inertial: Sequence[float] | None = None) -> list[float]:
        """:meth:`acceleration` on lists of floats, returning a list: the kernel a right-hand side calls.

        ``None`` for a current (or its rate) means zero and skips its arithmetic.
        """
        if current_inertial is None and current_rate_inertial is None:
            return self.relative_acceleration_list(eta, nu, tau)
        cf, sf = math.cos(eta[3]), math.sin(eta[3])
        ct, st = math.cos(eta[4]), math.sin(eta[4])
        cp, sp = math.cos(eta[5]), math.sin(eta[5])
        R = j1_entries(cf, sf, ct, st, cp, sp)
        p, q, r = nu[3], nu[4], nu[5]
        c0, c1, c2 = (0.0, 0.0, 0.0) if current_inertial is None else rotate_back(R, *current_inertial)  # nu_c1
        a0, a1, a2 = (0.0, 0.0, 0.0) if current_rate_inertial is None else rotate_back(R, *current_rate_inertial)
        nu_r = [nu[0] - c0, nu[1] - c1, nu[2] - c2, p, q, r]
        d0, d1, d2 = body_current_rate(p, q, r, c0, c1, c2, a0, a1, a2)
        acc = self.relative_acceleration_list(eta, nu_r, tau)
        return [acc[0] + d0, acc[1] + d1, acc[2] + d2, acc[3], acc[4], acc[5]]

    # ------------------------------------------------------------ array API
    def forces(self, eta: ArrayLike, nu_r: ArrayLike) -> NDArray:
        """The non-tau part of the equations of motion, ``C(nu_r) nu_r + D(nu_r) nu_r + g(eta)``.

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O (x, y, z, phi, theta, psi), NED, m and rad.
        nu_r : array_like, shape (6,)
            Velocity of O relative to the water, body axes, m/s and rad/s.

        Returns
        -------
        ndarray, shape (6,)
            Body axes, N and N m about O.
        """
        return np.array(self.forces_list(finite_floats(eta, 6, "eta"), finite_floats(nu_r, 6, "nu_r")))

    def relative_acceleration(self, eta: ArrayLike, nu_r: ArrayLike, tau: ArrayLike) -> NDArray:
        """``nu_r_dot = M^-1 (tau - C(nu_r) nu_r - D(nu_r) nu_r - g(eta))``, shape (6,), m/s^2 and rad/s^2."""
        return np.array(self.relative_acceleration_list(finite_floats(eta, 6, "eta"), finite_floats(nu_r, 6, "nu_r"),
                                                        finite_floats(tau, 6, "tau")))

    def acceleration(self, eta: ArrayLike, nu: ArrayLike, tau: ArrayLike,
                     current_inertial: ArrayLike = (0.0, 0.0, 0.0),
                     current_rate_inertial: ArrayLike = (0.0, 0.0, 0.0)) -> NDArray:
        """Body-axis acceleration ``nu_dot = nu_r_dot + nu_c_dot`` of O over ground.

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O (x, y, z, phi, theta, psi), NED, m and rad.
        nu : array_like, shape (6,)
            Velocity of O over ground, body axes (u, v, w, p, q, r), m/s and rad/s.
        tau : array_like, shape (6,)
            Generalized force of the actuators, body axes, N and N m about O.
        current_inertial : array_like, shape (3,)
            Sea current ``v_c`` at the vehicle, inertial NED, m/s.
        current_rate_inertial : array_like, shape (3,)
            Its rate ``dv_c/dt`` along the vehicle's path, inertial NED, m/s^2
            (zero for a constant, uniform current).

        Returns
        -------
        ndarray, shape (6,)
            ``nu_dot``, m/s^2 and rad/s^2, with ``nu_r = nu - (J1^T v_c, 0)``
            and ``nu_c_dot = (-omega x J1^T v_c + J1^T dv_c/dt, 0)``.
        """
        vc = finite_floats(current_inertial, 3, "current_inertial")
        vcd = finite_floats(current_rate_inertial, 3, "current_rate_inertial")
        return np.array(self.acceleration_list(finite_floats(eta, 6, "eta"), finite_floats(nu, 6, "nu"),
                                               finite_floats(tau, 6, "tau"),
                                               vc if any(vc) else None, vcd if any(vcd) else None))

    def kinetic_energy(self, nu_r: ArrayLike) -> float:
        """``1/2 nu_r^T M nu_r``, J (rigid body plus the added mass's fluid)."""
        nu_r = np.asarray(nu_r, dtype=float)
        return float(0.5 * nu_r @ self.mass_matrix @ nu_r)

    def scaled(self, mass: float = 1.0, added_mass: float = 1.0, damping: float = 1.0,
               buoyancy: float = 1.0) -> VehicleModel:
        """A copy with scaled numbers, e.g. a controller's imperfect model of the plant.

        Parameters
        ----------
        mass : float
            Factor on m and the inertia (so W scales too; r_g unchanged).
        added_mass : float
            Factor on M_A.
        damping : float
            Factor on D_lin and D_quad.
        buoyancy : float
            Factor on B.

        Raises
        ------
        ConfigError
            Naming the factor when it is not > 0.
        """
        factors = {"mass": mass, "added_mass": added_mass, "damping": damping, "buoyancy": buoyancy}
        for key, value in factors.items():
            _positive(value, key)
        return VehicleModel(self.mass * mass, self.inertia * mass, self.r_g, self.r_b,
                            buoyancy=self.buoyancy * buoyancy, rho=self.rho, gravity=self.gravity,
                            added_mass=self.added_mass * added_mass, linear_damping=self.linear_damping * damping,
                            quadratic_damping=self.quadratic_damping * damping, origin=self.origin,
                            name=f"{self.name} (scaled)" if self.name else "scaled")

    def describe(self) -> str:
        """A few lines: name, where O is, mass, W and B, the diagonal of M."""
        return (f"{self.name or 'vehicle'}: O at {self.origin}; m = {self.mass:g} kg, W = {self.weight:.2f} N, "
                f"B = {self.buoyancy:.2f} N, r_g = {self.r_g.tolist()}, r_b = {self.r_b.tolist()} m\n"
                f"diag(M) = {np.round(np.diag(self.mass_matrix), 4).tolist()}")
