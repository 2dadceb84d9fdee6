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
