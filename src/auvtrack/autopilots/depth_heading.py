"""Fossen's depth and heading autopilots for the REMUS 100 (PythonVehicleSimulator's ``depthHeadingAutopilot``).

The control users compare against (Fossen 2021, sections 15.3 and 16.3):

- depth, by successive loop closure: a first-order low-pass reference model
  ``z_d`` (natural frequency 0.02 rad/s), a PI outer loop giving the wanted pitch
  ``theta_d = Kp_z ((z - z_d) + 1/T_z int (z - z_d))``, and a PID pitch loop on
  the stern planes with heave-velocity feedback::

      delta_s = Kp_theta ssa(theta - theta_d) + Kd_theta q + Ki_theta int ssa(theta - theta_d) + K_w w

  (a nose-up pitch error gives a positive stern-plane angle, which pitches the
  nose down: Z_s < 0 at the tail);
- heading, by integral sliding mode on a Nomoto model ``T r_dot + r = K delta_r``
  (Fossen 2021, eq. 16.479), with a third-order reference model
  ``(psi_d, r_d, a_d)`` whose rate is limited to 5 deg/s::

      e = ssa(psi - psi_d),  sigma = (r - r_d) + 2 lambda e + lambda^2 int e
      delta_r = (T r_r_dot + r_r - K_d sigma - K_sigma sat(sigma / phi_b)) / K
      r_r = r_d - 2 lambda e - lambda^2 int e,  r_r_dot = a_d - 2 lambda (r - r_d) - lambda^2 e

- the propeller at a constant speed.

:class:`DepthHeadingAutopilot` is the published discrete-time controller,
sampled at 50 Hz with its states advanced by forward Euler (the depth filter
exactly) in the published order; :meth:`DepthHeadingAutopilot.continuous` gives
the same law in continuous time, its seven states integrated with the plant by
an adaptive integrator.

Angles in rad, depth in m (NED z, positive down), propeller in rpm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvtrack.errors import ConfigError
from auvtrack.rules import is_number, number
from auvtrack.simulation.compiled import statement

__all__ = ["DepthHeadingGains", "DepthHeadingAutopilot", "ssa", "law", "rates", "jerk", "wanted_pitch", "depth_filter",
           "sample_step", "SIZE"]

#: Order of the controller's states.
STATE_NAMES = ("z_d", "z_int", "theta_int", "psi_int", "psi_d", "r_d", "a_d")

#: The packed autopilot (:attr:`DepthHeadingAutopilot.packed`), as the statements below read it from P[o:]:
#: the setpoints (depth m, heading rad, propeller rpm), then the gains in :class:`DepthHeadingGains`' order.
DEPTH, HEADING, RPM = 0, 1, 2
(WN_DEPTH, KP_Z, T_Z, KP_THETA, KD_THETA, KI_THETA, K_W, WN_HEADING, ZETA_HEADING, R_MAX, LAM, PHI_B, K_D,
 K_SIGMA, K_NOMOTO, T_NOMOTO) = range(3, 19)
SIZE = 19


def ssa(angle: float) -> float:
    """Smallest signed angle, in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


_ssa = statement(ssa)


def wanted_pitch(P, o, z, z_d, z_int):
    """The pitch the PI depth loop asks of the pitch loop, ``theta_d = Kp_z ((z - z_d) + z_int / T_z)`` (rad).

    Floats (compiled, in :func:`law`), or arrays of samples (the outputs, :meth:`DepthHeadingAutopilot.references`).
    """
    return P[o + KP_Z] * ((z - z_d) + z_int / P[o + T_Z])


_wanted_pitch = statement(wanted_pitch)


@statement
def law(P, o, z, theta, psi, w, q, r, z_d, z_int, theta_int, psi_int, psi_d, r_d, a_d, pitched, theta_c, q_c):
    """The autopilots' outputs at the controller's states, and the errors those states integrate.

    Parameters
    ----------
    P : array of float
        The packed autopilot at ``P[o:o + SIZE]`` (:attr:`DepthHeadingAutopilot.packed`).
    z, theta, psi : float
        Depth (m, NED), pitch and heading (rad) of O.
    w, q, r : float
        Heave velocity (m/s, body axes over ground), pitch and yaw rates (rad/s).
    z_d, ..., a_d : float
        The seven states (:data:`STATE_NAMES`).
    pitched : bool
        ``(theta_c, q_c)`` (rad, rad/s) replaces the depth loop's wanted pitch and its zero rate: a 3-D
        guidance law steering the pitch loop directly (MSS ``SIMremus100.m``, ALOS 3-D).

    Returns
    -------
    tuple of float
        ``(delta_r, delta_s, z - z_d, e_theta, e_psi)``: rudder and stern-plane commands (rad, unclipped), and
        the depth, pitch and heading errors (m, rad, rad).
    """
    if pitched:
        theta_d, q_d = theta_c, q_c
    else:
        theta_d, q_d = _wanted_pitch(P, o, z, z_d, z_int), 0.0
    lam = P[o + LAM]
    e_theta = _ssa(theta - theta_d)
    delta_s = -P[o + KP_THETA] * e_theta - P[o + KD_THETA] * (q - q_d) - P[o + KI_THETA] * theta_int - P[o + K_W] * w
    e_psi, e_r = _ssa(psi - psi_d), r - r_d
    r_r_dot = a_d - 2.0 * lam * e_r - lam * lam * e_psi
    r_r = r_d - 2.0 * lam * e_psi - lam * lam * psi_int
    sigma = e_r + 2.0 * lam * e_psi + lam * lam * psi_int
    switch = min(1.0, max(-1.0, sigma / P[o + PHI_B]))
    delta_r = (P[o + T_NOMOTO] * r_r_dot + r_r - P[o + K_D] * sigma - P[o + K_SIGMA] * switch) / P[o + K_NOMOTO]
    return delta_r, -delta_s, z - z_d, e_theta, e_psi


@statement
def jerk(P, o, psi_d, r_d, a_d):
    """The third-order heading reference model's jerk, rad/s^3:
    ``wn^3 (psi_ref - psi_d) - (2 zeta + 1) wn^2 r_d - (2 zeta + 1) wn a_d``."""
    wn, zeta = P[o + WN_HEADING], P[o + ZETA_HEADING]
    return wn * wn * wn * (P[o + HEADING] - psi_d) - (2 * zeta + 1) * wn * wn * r_d - (2 * zeta + 1) * wn * a_d


@statement
def depth_filter(P, o, h, z_d):
    """The depth reference model ``z_d' = wn (depth - z_d)`` advanced exactly over ``h`` s: m."""
    decay = math.exp(-h * P[o + WN_DEPTH])
    return decay * z_d + (1.0 - decay) * P[o + DEPTH]


@statement
def sample_step(P, o, h, z, theta, psi, w, q, r, z_d, z_int, theta_int, psi_int, psi_d, r_d, a_d):
    """One sample of the published discrete controller (PythonVehicleSimulator's ``depthHeadingAutopilot``).

    The depth filter is advanced first, exactly (:func:`depth_filter`); the
    outputs come from the measured state and those states (:func:`law`); then the other states are advanced
    by forward Euler over the sample time ``h`` (s), in the published order, the reference yaw rate held within
    ``+-r_max``.

    Returns
    -------
    tuple of float
        ``(delta_r, delta_s, z_d, z_int, theta_int, psi_int, psi_d, r_d, a_d)``: the commands (rad, unclipped)
        and the seven states after the sample.
    """
    z_d = depth_filter(P, o, h, z_d)
    delta_r, delta_s, e_z, e_theta, e_psi = law(P, o, z, theta, psi, w, q, r, z_d, z_int, theta_int, psi_int,
                                                psi_d, r_d, a_d, False, 0.0, 0.0)
    j = jerk(P, o, psi_d, r_d, a_d)
    r_max = P[o + R_MAX]
    return (delta_r, delta_s, z_d, z_int + h * e_z, theta_int + h * e_theta, psi_int + h * e_psi, psi_d + h * r_d,
            min(r_max, max(-r_max, r_d + h * a_d)), a_d + h * j)


@statement
def rates(P, o, z_d, psi_d, r_d, a_d, e_z, e_theta, e_psi):
    """The rates of the continuous controller's seven states (:data:`STATE_NAMES`), from :func:`law`'s errors.

    The reference yaw rate ``r_d`` stops at ``+-r_max``: its rate is zero while at the limit and pushed outwards.
    """
    r_max = P[o + R_MAX]
    at_limit = (r_d >= r_max and a_d > 0.0) or (r_d <= -r_max and a_d < 0.0)
    return (P[o + WN_DEPTH] * (P[o + DEPTH] - z_d), e_z, e_theta, e_psi, r_d, 0.0 if at_limit else a_d,
            jerk(P, o, psi_d, r_d, a_d))


@dataclass(frozen=True)
class DepthHeadingGains:
    """Gains and reference models of the published REMUS 100 autopilots.

    Parameters
    ----------
    wn_depth : float
        Natural frequency of the depth low-pass reference model, rad/s.
    kp_z, t_z : float
        PI depth loop: proportional gain (rad/m) and integral time (s).
    kp_theta, kd_theta, ki_theta : float
        PID pitch loop on the stern planes (rad/rad, rad s/rad, rad/(rad s)).
    k_w : float
        Heave-velocity feedback, rad s/m.
    wn_heading, zeta_heading : float
        Third-order heading reference model: natural frequency (rad/s) and damping ratio.
    r_max : float
        Largest reference yaw rate, rad/s.
    lam, phi_b : float
        Sliding-surface bandwidth (rad/s) and boundary-layer thickness (rad/s).
    k_d, k_sigma : float
        Sliding-mode damping and switching gains.
    k_nomoto, t_nomoto : float
        Nomoto gain (r_max / delta_max, 1/s) and time constant (s) of the yaw model.
    """

    wn_depth: float = 0.02
    kp_z: float = 0.1
    t_z: float = 100.0
    kp_theta: float = 5.0
    kd_theta: float = 2.0
    ki_theta: float = 0.3
    k_w: float = 5.0
    wn_heading: float = 0.1
    zeta_heading: float = 1.0
    r_max: float = math.radians(5.0)
    lam: float = 0.1
    phi_b: float = 0.1
    k_d: float = 0.5
    k_sigma: float = 0.05
    k_nomoto: float = 5.0 / 20.0
    t_nomoto: float = 1.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if not (is_number(value) and math.isfinite(value) and value > 0):
                raise ConfigError(f"controller.gains.{f.name}", f"must be a positive number, got {value!r}")
            object.__setattr__(self, f.name, number(value, f"controller.gains.{f.name}", positive=True))


class DepthHeadingAutopilot:
    """Depth (PI + PID) and heading (integral sliding mode) autopilots of the REMUS 100.

    Parameters
    ----------
    depth : float
        Wanted depth, m (positive down, 0 to 100 as published).
    heading : float
        Wanted heading, rad.
    rpm : float
        Propeller speed, rpm (0 to 1525).
    sample_time : float, optional
        Sampling period of the discrete controller, s (0.02: 50 Hz as published).
    gains : DepthHeadingGains, optional
        Published values by default.

    Notes
    -----
    Calling the object, ``autopilot(t, eta, nu)``, runs the sampled controller:
    at the first call at or after each sampling instant ``k h`` it takes a
    sample (one published step) and it holds the output in between. Call it at
    non-decreasing times; :meth:`reset` starts again from rest.
    """

    n_states = len(STATE_NAMES)

    def __init__(self, depth: float, heading: float, rpm: float, *, sample_time: float = 0.02,
                 gains: DepthHeadingGains | None = None):
        if not (is_number(depth) and math.isfinite(depth) and 0.0 <= depth <= 100.0):
            raise ConfigError("depth", f"must be between 0 and 100 m, got {depth!r}")
        if not (is_number(heading) and math.isfinite(heading)):
            raise ConfigError("heading", f"must be a finite angle, got {heading!r}")
        if not (is_number(rpm) and math.isfinite(rpm) and 0.0 <= rpm <= 1525.0):
            raise ConfigError("rpm", f"must be between 0 and 1525 rpm, got {rpm!r}")
        if not (is_number(sample_time) and math.isfinite(sample_time) and sample_time > 0.0):
            raise ConfigError("sample_time", f"must be a positive number of seconds, got {sample_time!r}")
        if gains is not None and not isinstance(gains, DepthHeadingGains):
            raise ConfigError("gains", f"expected DepthHeadingGains, got {type(gains).__name__}")
        self.depth, self.heading = float(depth), number(heading, "heading")
        self.rpm, self.sample_time = float(rpm), float(sample_time)
        self.gains = gains or DepthHeadingGains()
        #: The setpoints and gains as the statements read them (:data:`SIZE`: depth, heading, rpm, the gains).
        self.packed = np.array([self.depth, self.heading, self.rpm, *(getattr(self.gains, f.name)
                                                                      for f in fields(self.gains))])
        # the statements loaded (or compiled) now, not in a run's budget: 0.4 s from the disk cache, once a process
        sample_step(self.packed, 0, self.sample_time, *(0.0,) * 13)
        rates(self.packed, 0, *(0.0,) * 7)
        self.reset()

    # ------------------------------------------------------------------ the law
    def _law(self, eta, nu, s, pitch: tuple[float, float] | None = None) -> tuple[float, float, float, float, float]:
        """:func:`law` at the pose ``eta`` (6), velocity ``nu`` (6) and the present states s (7).

        ``pitch = (theta_d, q_d)`` (rad, rad/s) replaces the depth loop's wanted pitch (and its zero rate).
        """
        theta_c, q_c = (0.0, 0.0) if pitch is None else pitch
        return law(self.packed, 0, float(eta[2]), float(eta[4]), float(eta[5]), float(nu[2]), float(nu[4]),
                   float(nu[5]), float(s[0]), float(s[1]), float(s[2]), float(s[3]), float(s[4]), float(s[5]),
                   float(s[6]), pitch is not None, float(theta_c), float(q_c))

    def references(self, eta: ArrayLike, state: ArrayLike) -> tuple:
        """What the loops track at the states ``state``: ``(z_d, theta_d, psi_d)``.

        ``z_d`` (m, NED) and ``psi_d`` (rad) are the reference models' outputs;
        ``theta_d`` (rad) is the pitch the PI depth loop asks of the pitch loop
        at the pose ``eta`` (:func:`wanted_pitch`). ``eta`` (6, ...) and ``state`` (7, ...) may hold
        many samples along their last axis; the results then are arrays (...).
        """
        e, s = np.asarray(eta, dtype=float), np.asarray(state, dtype=float)
        return s[0], wanted_pitch(self.packed, 0, e[2], s[0], s[1]), s[4]

    # ------------------------------------------------------------------ discrete
    def reset(self) -> None:
        """Back to rest: every state zero, no sample taken yet."""
        self.state = np.zeros(self.n_states)
        self.sample_state = np.zeros(self.n_states)
        self._last_sample = -1
        self._held = np.array([0.0, 0.0, self.rpm])

    def step(self, eta: ArrayLike, nu: ArrayLike) -> NDArray:
        """One published sample: the controls from the measured state, then the states advanced by h.

        Parameters
        ----------
        eta : array_like, shape (6,)
            Pose of O, NED (m, rad).
        nu : array_like, shape (6,)
            Velocity of O, body axes (m/s, rad/s).

        Returns
        -------
        ndarray, shape (3,)
            Commanded rudder angle (rad), stern-plane angle (rad), propeller speed (rpm), unclipped.
        """
        s = self.state
        e, v = cast(Any, eta), cast(Any, nu)  # indexed as they come (lists from the loop): no copy a sample
        out = sample_step(self.packed, 0, self.sample_time, float(e[2]), float(e[4]), float(e[5]),
                          float(v[2]), float(v[4]), float(v[5]), float(s[0]), float(s[1]), float(s[2]),
                          float(s[3]), float(s[4]), float(s[5]), float(s[6]))
        self.sample_state = np.array([out[2], *s[1:]])  # the states this sample's outputs came from
        s[:] = out[2:]
        self._held = np.array([out[0], out[1], self.rpm])
        return self._held.copy()

    def guided_step(self, eta: ArrayLike, nu: ArrayLike, heading: tuple[float, float],
                    pitch: tuple[float, float] | None = None, rudder_limit: float = math.inf) -> NDArray:
        """One sample with the heading reference given from outside instead of the third-order reference model.

        A guidance law (LOS, ILOS, ALOS, filtered by :func:`auvtrack.guidance.observer.los_observer`) sets
        ``heading = (psi_d, r_d)`` (rad, rad/s; ``a_d = 0``), as MSS's ``SIMremus100.m`` feeds its ALOS cases
        into the same sliding-mode heading law. The depth loop follows ``self.depth`` through its low-pass
        reference model, unless ``pitch = (theta_d, q_d)`` commands the pitch loop directly (3-D ALOS); the
        depth integral then rests. The integrals advance by forward Euler, as in :meth:`step`, except the
        heading integral while the rudder command is beyond ``rudder_limit`` (rad; conditional integration,
        an anti-windup the published law lacks: in a LOS turn of 90 deg the rudder sits at its stop for
        tens of seconds, and the wound-up integral, weighted lam^2, then keeps it there: the vehicle circles).

        Returns
        -------
        ndarray, shape (3,)
            Commanded rudder (rad), stern planes (rad), propeller (rpm), unclipped.
        """
        h, s = self.sample_time, self.state
        if pitch is None:
            s[0] = depth_filter(self.packed, 0, h, float(s[0]))
        s[4], s[5], s[6] = heading[0], heading[1], 0.0
        delta_r, delta_s, e_z, e_theta, e_psi = self._law(eta, nu, s, pitch)
        self.sample_state = s.copy()
        if pitch is None:
            s[1] += h * e_z
        s[2] += h * e_theta
        if abs(delta_r) <= rudder_limit:
            s[3] += h * e_psi
        self._held = np.array([delta_r, delta_s, self.rpm])
        return self._held.copy()

    def __call__(self, t: float, eta: ArrayLike, nu: ArrayLike) -> NDArray:
        """Sampled controller: a new sample at each ``k h``, the last output held in between (shape (3,))."""
        k = math.floor(t / self.sample_time + 1e-9)
        if k > self._last_sample:
            self._last_sample = k
            return self.step(eta, nu)
        return self._held.copy()

    # ------------------------------------------------------------------ continuous
    def initial_state(self) -> NDArray:
        """States of the continuous-time controller at rest, shape (7,): see ``STATE_NAMES``."""
        return np.zeros(self.n_states)

    def continuous(self, eta: ArrayLike, nu: ArrayLike, state: ArrayLike) -> tuple[NDArray, NDArray]:
        """The same law in continuous time: controls and the rates of its states.

        The published discrete controller is the forward-Euler (depth filter:
        exact) discretisation of this one. The reference yaw rate ``r_d`` stops
        at ``+-r_max`` (its rate is zero while at the limit and pushed outwards).

        Parameters
        ----------
        eta, nu : array_like, shape (6,)
            Pose (NED) and velocity (body axes) of O.
        state : array_like, shape (7,)
            ``(z_d, z_int, theta_int, psi_int, psi_d, r_d, a_d)``.

        Returns
        -------
        controls : ndarray, shape (3,)
            Commanded rudder (rad), stern planes (rad), propeller (rpm).
        rates : ndarray, shape (7,)
            Time derivatives of the states.
        """
        s = np.asarray(state, dtype=float)
        delta_r, delta_s, e_z, e_theta, e_psi = self._law(eta, nu, s)
        made = rates(self.packed, 0, float(s[0]), float(s[4]), float(s[5]), float(s[6]), e_z, e_theta, e_psi)
        return np.array([delta_r, delta_s, self.rpm]), np.array(made)
