"""Exceptions raised by castorlab.

Every error a user can cause is a :class:`CastorlabError`. Bad input is a
:class:`ParameterError` (a :class:`ValueError`); a physical state in which the
quasi-static equilibrium has no solution is an :class:`UndefinedStateError`.
The CLI prints the message of either as one line and exits with status 2.
"""

from __future__ import annotations

__all__ = ["CastorlabError", "ParameterError", "UndefinedStateError", "DataError"]


class CastorlabError(ValueError):
    """Base class of every error castorlab raises on purpose."""


class ParameterError(CastorlabError):
    """A parameter, key or unit is invalid; the message names it, its value and what is allowed."""


class UndefinedStateError(CastorlabError):
    """The equilibrium (or kinematics) is undefined for some of the requested states.

    Attributes
    ----------
    mask : numpy.ndarray of bool
        True where the state is undefined, broadcast to the shape of the request.
    """

    def __init__(self, message: str, mask=None):
        super().__init__(message)
        self.mask = mask


class DataError(CastorlabError):
    """A data file or manifest is malformed; the message names the file, column and row."""
