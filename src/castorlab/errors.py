"""Exceptions raised by castorlab.

Every error a user can cause is a :class:`CastorlabError`, and each is also
the built-in exception of its kind, as in python-control: catch
``CastorlabError`` for all of castorlab's errors, or ``ValueError`` /
``TypeError`` / ``ImportError`` as with any Python library.

- :class:`ParameterError` (``ValueError``): a value, key or unit is not allowed.
- :class:`ParameterTypeError` (``TypeError``): an argument has the wrong type.
- :class:`UndefinedStateError` (``ValueError``): a physical state in which the
  quasi-static equilibrium (or the kinematics) has no solution.
- :class:`DataError` (``ValueError``): a data file or manifest is malformed.
- :class:`MissingDependencyError` (``ImportError``): an optional dependency is
  not installed; the message names the extra to install.

The CLI prints the message of any of them as one line and exits with status 2.
"""

from __future__ import annotations

__all__ = [
    "CastorlabError",
    "ParameterError",
    "ParameterTypeError",
    "UndefinedStateError",
    "DataError",
    "MissingDependencyError",
]


class CastorlabError(Exception):
    """Base class of every error castorlab raises on purpose."""


class ParameterError(CastorlabError, ValueError):
    """A parameter, key or unit is invalid; the message names it, its value and what is allowed."""


class ParameterTypeError(CastorlabError, TypeError):
    """An argument has the wrong type; the message names it, what was given and what is expected."""


class UndefinedStateError(CastorlabError, ValueError):
    """The equilibrium (or kinematics) is undefined for some of the requested states.

    Parameters
    ----------
    message : str
        What is undefined and at which values.
    mask : numpy.ndarray of bool, optional
        True where the state is undefined, broadcast to the shape of the request.

    Attributes
    ----------
    mask : numpy.ndarray of bool or None
        As given.
    """

    def __init__(self, message: str, mask=None):
        super().__init__(message)
        self.mask = mask


class DataError(CastorlabError, ValueError):
    """A data file or manifest is malformed; the message names the file, column and row."""


class MissingDependencyError(CastorlabError, ImportError):
    """An optional dependency is missing.

    Parameters
    ----------
    package : str
        The import name that failed (e.g. ``'matplotlib'``).
    extra : str or None
        The castorlab extra that installs it (``pip install "castorlab[extra]"``); None for a
        dependency of castorlab itself (Matplotlib), which a plain ``pip install`` restores.
    needed_for : str
        What the user asked for that needs it.
    """

    def __init__(self, package: str, extra: str | None, needed_for: str):
        how = (
            f"pip install {package} (a dependency of castorlab)"
            if extra is None
            else f'pip install "castorlab[{extra}]" (or pip install {package})'
        )
        super().__init__(f"{needed_for} needs {package}, which is not installed; install it with: {how}", name=package)
        self.extra = extra
