"""Exception types of sim_jackal."""

from __future__ import annotations

__all__ = ['SimConfigError', 'SimJackalError']


class SimJackalError(Exception):
    """Base of every error the simulator raises on purpose."""


class SimConfigError(SimJackalError, ValueError):
    """A vehicle configuration or simulator parameter is invalid; the message names the field."""
