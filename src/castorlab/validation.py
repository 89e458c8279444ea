"""Validation of user input: arrays with allowed ranges, and unknown keys.

Every public entry point checks its arguments with these two functions, so
that a bad value is reported the same way everywhere: the parameter's name,
the offending value and what is allowed.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError

__all__ = ["check_array", "reject_unknown"]

_ALLOWED = {
    "angle": "a finite angle with |value| < pi/2 rad",
    "positive": "a finite length > 0 m",
    "nonnegative": "a finite length >= 0 m",
    "finite": "a finite length in m",
    "any": "a number (inf allowed), not NaN",
    "nonnegative_force": "a finite force >= 0 N",
    "nonnegative_coefficient": "a finite coefficient >= 0",
}


def check_array(name: str, value, check: str = "finite") -> np.ndarray | float:
    """Return ``value`` as a float or read-only float array, or raise naming ``name``.

    Parameters
    ----------
    name : str
        Parameter name for the error message.
    value : array_like
        The value to check.
    check : {'finite', 'positive', 'nonnegative', 'angle', 'any'}
        The allowed range ('any': anything but NaN, infinities included).
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a number or array of numbers, got {value!r}") from None
    bad = np.isnan(array) if check == "any" else ~np.isfinite(array)
    if check == "angle":
        bad |= np.abs(array) >= math.pi / 2
    elif check == "positive":
        bad |= array <= 0
    elif check.startswith("nonnegative"):
        bad |= array < 0
    if np.any(bad):
        offending = float(array[bad].ravel()[0]) if array.ndim else float(array)
        where = "" if array.ndim == 0 else f" (at {int(bad.sum())} of {array.size} entries)"
        allowed = _ALLOWED.get(check, "a finite number")
        raise ParameterError(f"{name} = {offending!r}{where} is not allowed; {name} must be {allowed}")
    if array.ndim == 0:
        return float(array)
    array = array.copy()
    array.flags.writeable = False
    return array


def reject_unknown(table: dict, allowed, source: str, error=ParameterError) -> None:
    """Raise ``error`` naming the first key of ``table`` that is not in ``allowed``."""
    unknown = [k for k in table if k not in allowed]
    if unknown:
        raise error(f"{source}: unknown key {unknown[0]!r}; allowed keys: {', '.join(allowed)}")
