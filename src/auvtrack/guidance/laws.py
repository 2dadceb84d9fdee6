"""Line-of-sight guidance laws on a straight leg, and their settings.

Each law maps the track errors of the active leg (:mod:`auvtrack.guidance.track`),
its path angles, the law's estimator states and its gains to the commanded
angles and the **time derivatives** of the estimator states. The estimates
(``y_int``, ``beta_hat``, ``alpha_hat``) are continuous-time states of the closed
loop: the simulation integrates them with the vehicle (MSS integrates them
with forward Euler at the guidance sample time instead; the continuous form is
the one the stability proofs are written for).

Angles in rad, lengths in m, NED. The commanded heading is not wrapped
(``pi_h`` is in (-pi, pi] and each correction below pi/2); compare it with the
heading through the smallest signed angle.

- LOS: ``psi_d = pi_h - atan(y_e / Delta_h)`` (Fossen 2021, *Handbook of Marine Craft
  Hydrodynamics and Motion Control*, 2nd ed., Ch. 12).
- ILOS (Borhaug, Pavlov, Pettersen (2008), Proc. 47th IEEE CDC, 4984-4991)::

      psi_d  = pi_h - atan((y_e + kappa y_int) / Delta_h)
      y_int' = Delta_h y_e / (Delta_h^2 + (y_e + kappa y_int)^2)

- ALOS (Fossen (2023), IEEE TCST 31(6), 2887-2894)::

      psi_d     = pi_h - beta_hat - atan(y_e / Delta_h)
      beta_hat' = gamma_h Delta_h y_e / sqrt(Delta_h^2 + y_e^2)

- ALOS 3-D (Fossen & Aguiar (2024), Automatica 163, 111556)::

      psi_d      = pi_h - beta_hat - atan(y_e / Delta_h)
      theta_d    = pi_v + alpha_hat + atan(z_e / Delta_v)
      beta_hat'  = gamma_h Delta_h / sqrt(Delta_h^2 + y_e^2) Proj(beta_hat, y_e)
      alpha_hat' = gamma_v Delta_v / sqrt(Delta_v^2 + z_e^2) Proj(alpha_hat, z_e)

The statements use only ``math``, so Numba compiles them unchanged;
:func:`alos3d` calls :func:`projection`, so compile that first and bind the
compiled one to this module's ``projection`` (Numba resolves globals at compile time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from auvtrack.errors import ConfigError
from auvtrack.guidance._checks import number
from auvtrack.guidance.track import SWITCHING_RULES, Waypoints
from auvtrack.rules import LOOK_AHEAD, SWITCH_RADIUS, within

__all__ = ["LAWS", "LAW_STATES", "los", "ilos", "alos", "alos3d", "projection", "GuidanceSettings"]

LAWS = ("los", "ilos", "alos", "alos3d")
#: Names of each law's estimator states, in the order the law takes them and returns their rates.
LAW_STATES: dict[str, tuple[str, ...]] = {"los": (), "ilos": ("y_int",), "alos": ("beta_hat",),
                                          "alos3d": ("beta_hat", "alpha_hat")}


def los(y_e: float, pi_h: float, delta_h: float) -> float:
    """Proportional LOS: the commanded heading ``psi_d`` (rad).

    Parameters
    ----------
    y_e : float
        Cross-track error, m.
    pi_h : float
        Horizontal path angle, rad.
    delta_h : float
        Look-ahead distance, m, > 0.
    """
    return pi_h - math.atan(y_e / delta_h)


def ilos(y_e: float, y_int: float, pi_h: float, delta_h: float, kappa: float) -> tuple[float, float]:
    """Integral LOS (Borhaug, Pavlov, Pettersen 2008): ``(psi_d, y_int_dot)``.

    Parameters
    ----------
    y_e : float
        Cross-track error, m.
    y_int : float
        Integral state, s (its rate is dimensionless; ``kappa * y_int`` is metres).
    pi_h : float
        Horizontal path angle, rad.
    delta_h : float
        Look-ahead distance, m, > 0.
    kappa : float
        Integral gain, m/s, >= 0.

    Returns
    -------
    psi_d : float
        Commanded heading, rad.
    y_int_dot : float
        ``d y_int / dt``, 1.
    """
    shifted = y_e + kappa * y_int
    psi_d = pi_h - math.atan(shifted / delta_h)
    y_int_dot = delta_h * y_e / (delta_h * delta_h + shifted * shifted)
    return psi_d, y_int_dot


def alos(y_e: float, beta_hat: float, pi_h: float, delta_h: float, gamma_h: float) -> tuple[float, float]:
    """Adaptive LOS in the horizontal plane (Fossen 2023): ``(psi_d, beta_hat_dot)``.

    Parameters
    ----------
    y_e : float
        Cross-track error, m.
    beta_hat : float
        Estimate of the horizontal crab angle, rad.
    pi_h : float
        Horizontal path angle, rad.
    delta_h : float
        Look-ahead distance, m, > 0.
    gamma_h : float
        Adaptation gain, rad/(m s), >= 0.

    Returns
    -------
    psi_d : float
        Commanded heading, rad.
    beta_hat_dot : float
        ``d beta_hat / dt``, rad/s.
    """
    psi_d = pi_h - beta_hat - math.atan(y_e / delta_h)
    beta_hat_dot = gamma_h * delta_h * y_e / math.sqrt(delta_h * delta_h + y_e * y_e)
    return psi_d, beta_hat_dot


def projection(estimate: float, tau: float, bound: float, epsilon: float) -> float:
    """Smooth projection ``Proj(theta_hat, tau)`` keeping an estimate within ``bound + epsilon``.

    Inside ``|theta_hat| <= bound``, or when the update points inward
    (``theta_hat tau <= 0``), the update ``tau`` passes unchanged; beyond the
    bound and pointing outward it is scaled by ``1 - c``,
    ``c = min(1, (theta_hat^2 - M^2) / (M_hat^2 - M^2))``, ``M_hat = M + epsilon``,
    which falls continuously from 1 at ``|theta_hat| = M`` to 0 at ``M_hat``
    (Fossen & Aguiar (2024), Automatica 163; Krstic, Kanellakopoulos, Kokotovic
    (1995), Nonlinear and Adaptive Control Design, App. E). MSS's ``ALOS3D.m``
    computes ``c = (M_hat^2 - M^2) / (M_hat^2 - M^2) = 1``, freezing the estimate at
    ``M`` instead.

    Parameters
    ----------
    estimate : float
        ``theta_hat``, rad.
    tau : float
        The unprojected update (its unit).
    bound : float
        ``M``, rad, > 0.
    epsilon : float
        Width of the band where the update fades, rad, > 0.

    Returns
    -------
    float
        The projected update.
    """
    if abs(estimate) > bound and estimate * tau > 0.0:
        outer = bound + epsilon
        c = min(1.0, (estimate * estimate - bound * bound) / (outer * outer - bound * bound))
        return (1.0 - c) * tau
    return tau


def alos3d(y_e: float, z_e: float, beta_hat: float, alpha_hat: float, pi_h: float, pi_v: float,
           delta_h: float, delta_v: float, gamma_h: float, gamma_v: float, bound: float,
           epsilon: float) -> tuple[float, float, float, float]:
    """3-D adaptive LOS (Fossen & Aguiar 2024): ``(psi_d, theta_d, beta_hat_dot, alpha_hat_dot)``.

    Parameters
    ----------
    y_e, z_e : float
        Cross-track and vertical-track errors, m (``z_e > 0`` below the path).
    beta_hat, alpha_hat : float
        Estimates of the horizontal and vertical crab angles, rad.
    pi_h, pi_v : float
        Horizontal and vertical path angles, rad.
    delta_h, delta_v : float
        Look-ahead distances, m, > 0.
    gamma_h, gamma_v : float
        Adaptation gains, rad/(m s), >= 0.
    bound, epsilon : float
        Projection bound ``M`` and band width, rad (:func:`projection`).

    Returns
    -------
    psi_d, theta_d : float
        Commanded heading and pitch, rad.
    beta_hat_dot, alpha_hat_dot : float
        Rates of the estimates, rad/s.
    """
    psi_d = pi_h - beta_hat - math.atan(y_e / delta_h)
    theta_d = pi_v + alpha_hat + math.atan(z_e / delta_v)
    beta_hat_dot = gamma_h * delta_h / math.sqrt(delta_h * delta_h + y_e * y_e) * projection(
        beta_hat, y_e, bound, epsilon)
    alpha_hat_dot = gamma_v * delta_v / math.sqrt(delta_v * delta_v + z_e * z_e) * projection(
        alpha_hat, z_e, bound, epsilon)
    return psi_d, theta_d, beta_hat_dot, alpha_hat_dot


@dataclass(frozen=True)
class GuidanceSettings:
    """The ``[guidance]`` settings of path following, validated.

    Parameters
    ----------
    law : {"los", "ilos", "alos", "alos3d"}
        Guidance law; ``alos3d`` also commands pitch, the others leave depth to the depth autopilot.
    look_ahead : float or None
        Look-ahead distance in both planes, m (> 0); or give ``look_ahead_h`` and/or
        ``look_ahead_v`` (not both forms). Default 20 m in each plane (MSS's
        ``SIMremus100.m`` ALOS case). Once built, None: the object holds the two it stands for.
    look_ahead_h, look_ahead_v : float or None
        Horizontal and vertical look-ahead distances, m, within 0.1 m and 10 km
        (:data:`auvtrack.rules.LOOK_AHEAD`).
    kappa : float
        ILOS integral gain, m/s, >= 0. Default 0.25 m/s: linearised about the
        leg, the ILOS loop of a vehicle at speed U is ``y_e'' + (U/Delta) y_e' +
        (U kappa/Delta^2) y_e = 0``, with damping ratio ``sqrt(U/kappa)/2``: about
        1.2 at 1.5 m/s and 1.4 at 2 m/s, settling in about a minute with
        ``Delta = 20`` m. (Fossen's ``SIMotter.m`` uses 0.001, which is stable but
        takes ``Delta/kappa``, hours, to remove the offset.)
    gamma_h, gamma_v : float
        ALOS adaptation gains, rad/(m s), >= 0; default 0.001 (MSS's REMUS case).
    switch_radius : float
        Switch radius, m, within 1 cm and 10 km; default 5 m. Checked against the legs by :class:`Waypoints`.
    switching : {"circle", "along-track"} or None
        Switching rule; None picks MSS's: ``along-track`` for the 2-D laws (the
        depth held elsewhere does not stop a switch), ``circle`` for ``alos3d``.
    projection_bound_deg : float
        ``M`` of the projection of ``alos3d``, deg, in (0, 90); default 20.
    projection_epsilon_deg : float
        Band over which the projection fades the update, deg, > 0; default 1
        (the estimates stay within ``M + epsilon``).

    Raises
    ------
    auvtrack.errors.ConfigError
        Naming the dotted key (``guidance.law``, ``guidance.look_ahead_h``, ...).
    """

    law: str = "alos"
    look_ahead: float | None = None
    look_ahead_h: float | None = None
    look_ahead_v: float | None = None
    kappa: float = 0.25
    gamma_h: float = 0.001
    gamma_v: float = 0.001
    switch_radius: float = 5.0
    switching: str | None = None
    projection_bound_deg: float = 20.0
    projection_epsilon_deg: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.law, str) or self.law not in LAWS:
            raise ConfigError("guidance.law", f"must be one of {', '.join(LAWS)}, not {self.law!r}")
        default = 20.0
        if self.look_ahead is not None:
            if self.look_ahead_h is not None or self.look_ahead_v is not None:
                raise ConfigError("guidance.look_ahead", "give look_ahead, or look_ahead_h and look_ahead_v, "
                                                         "not both")
            default = within(number("guidance.look_ahead", self.look_ahead, "metres", positive=True),
                             "guidance.look_ahead", LOOK_AHEAD)
            # held as the two it stands for, so that dataclasses.replace of a built object (which passes every
            # field) does not give both forms: replace(settings) raised 'not both' with nothing changed
            object.__setattr__(self, "look_ahead", None)
        for key in ("look_ahead_h", "look_ahead_v"):
            value = getattr(self, key)
            if value is not None:
                value = within(number(f"guidance.{key}", value, "metres", positive=True), f"guidance.{key}",
                               LOOK_AHEAD)
            object.__setattr__(self, key, default if value is None else value)
        for key, unit in (("kappa", "m/s"), ("gamma_h", "rad/(m s)"), ("gamma_v", "rad/(m s)")):
            object.__setattr__(self, key, number(f"guidance.{key}", getattr(self, key), unit, nonnegative=True))
        radius = number("guidance.switch_radius", self.switch_radius, "metres", positive=True)
        object.__setattr__(self, "switch_radius", within(radius, "guidance.switch_radius", SWITCH_RADIUS))
        if self.switching is None:
            object.__setattr__(self, "switching", "circle" if self.law == "alos3d" else "along-track")
        elif self.switching not in SWITCHING_RULES:
            raise ConfigError("guidance.switching", f"must be one of {', '.join(SWITCHING_RULES)}, "
                                                    f"not {self.switching!r}")
        bound = number("guidance.projection_bound_deg", self.projection_bound_deg, "degrees", positive=True)
        if bound >= 90.0:
            raise ConfigError("guidance.projection_bound_deg", f"must be below 90 degrees, not {bound:g}")
        eps = number("guidance.projection_epsilon_deg", self.projection_epsilon_deg, "degrees", positive=True)
        if bound + eps >= 90.0:
            raise ConfigError("guidance.projection_epsilon_deg", f"bound + epsilon must stay below 90 degrees "
                                                                 f"({bound:g} + {eps:g})")
        object.__setattr__(self, "projection_bound_deg", bound)
        object.__setattr__(self, "projection_epsilon_deg", eps)

    @property
    def delta_h(self) -> float:
        """Horizontal look-ahead distance, m."""
        assert self.look_ahead_h is not None  # resolved in __post_init__
        return self.look_ahead_h

    @property
    def delta_v(self) -> float:
        """Vertical look-ahead distance, m."""
        assert self.look_ahead_v is not None
        return self.look_ahead_v

    @property
    def bound(self) -> float:
        """Projection bound ``M``, rad."""
        return math.radians(self.projection_bound_deg)

    @property
    def epsilon(self) -> float:
        """Projection band width, rad."""
        return math.radians(self.projection_epsilon_deg)

    @property
    def states(self) -> tuple[str, ...]:
        """Names of the law's estimator states (:data:`LAW_STATES`)."""
        return LAW_STATES[self.law]

    def waypoints(self, points: object) -> Waypoints:
        """The path ``points`` (shape (n, 3), NED, m) with these settings' switch radius and rule."""
        assert self.switching is not None
        return Waypoints(points, self.switch_radius, self.switching)  # type: ignore[arg-type]
