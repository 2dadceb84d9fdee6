"""Exceptions that carry a message meant for the user, not a traceback."""

from __future__ import annotations


class AuvtrackError(Exception):
    """Base of every error auvtrack raises on purpose."""


class ConfigError(AuvtrackError, ValueError):
    """A setting is invalid; the message names the key and what is wrong.

    Parameters
    ----------
    key : str
        Dotted name of the setting (``"controller.gain"``), or ``""``.
    message : str
        What is wrong, in words a user understands.
    """

    def __init__(self, key: str, message: str):
        self.key = key
        self.message = message
        super().__init__(f"{key}: {message}" if key else message)


class NotRealizableError(ConfigError):
    """The controlled outputs cannot be steered by the actuated velocities (Sh singular)."""


class SimulationFailed(AuvtrackError):
    """Raised inside the integration to stop it (gimbal lock, singular law)."""


class EvaluationError(ValueError):
    """An expression cannot be evaluated at some time: out of its domain, complex, or overflowing.

    Attributes
    ----------
    key : str
        The setting whose expression failed.
    t : float
        The time, s.
    why : str
        ``cannot be evaluated at t = ...: reason``.
    """

    def __init__(self, key: str, t: float, exc: Exception):
        reason = "its value is complex" if isinstance(exc, TypeError) else str(exc)
        self.key, self.t = key, t
        self.why = f"cannot be evaluated at t = {t:g}: {reason}"
        super().__init__(f"{key}: {self.why}")
