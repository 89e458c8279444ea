"""Validation of user input: arrays with allowed ranges, and unknown keys.

Every public entry point checks its arguments with these two functions, so
that a bad value is reported the same way everywhere: the parameter's name,
the offending value and what is allowed.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import ParameterError, ParameterTypeError

__all__ = ["check_array", "reject_unknown"]

_ALLOWED = {
    "angle": "a finite angle with |value| < pi/2 rad",
    "positive": "a finite length > 0 m",
    "nonnegative": "a finite length >= 0 m",
    "finite": "a finite length in m",
    "any": "a number (inf allowed), not NaN",
    "nonnegative_force": "a finite force >= 0 N",
    "nonnegative_coefficient": "a finite coefficient >= 0",
    "positive_stiffness": "a finite stiffness > 0 N/m",
}


def _as_float_array(name: str, value) -> np.ndarray:
    """``value`` as a float array; booleans, complex numbers and non-numbers are type errors."""
    if isinstance(value, (str, bytes)):
        raise ParameterTypeError(f"{name}: expected a number or array of numbers, got the string {value!r}")
    raw = np.asarray(value) if not isinstance(value, np.ndarray) else value
    kind = raw.dtype.kind
    if kind == "b":
        raise ParameterTypeError(f"{name}: expected a number, got the boolean {value!r}")
    if kind == "c":
        raise ParameterTypeError(f"{name}: expected a real number, got the complex value {value!r}")
    if kind not in "iuf":
        items = raw.ravel().tolist() if kind == "O" else None
        if items is None or not all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in items):
            raise ParameterTypeError(f"{name}: expected a number or array of numbers, got {value!r}")
        try:
            raw = raw.astype(float)
        except OverflowError:
            raise ParameterError(f"{name} = {_short(value)} is too large for a float") from None
    try:
        return np.asarray(raw, dtype=float)
    except OverflowError:
        raise ParameterError(f"{name} = {_short(value)} is too large for a float") from None


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:20] + "..." + text[-8:]


def check_array(name: str, value, check: str = "finite") -> np.ndarray | float:
    """Return ``value`` as a float or read-only float array, or raise naming ``name``.

    Parameters
    ----------
    name : str
        Parameter name for the error message.
    value : array_like
        The value to check, in the SI unit of the parameter.
    check : {'finite', 'positive', 'nonnegative', 'angle', 'any', 'nonnegative_force', 'nonnegative_coefficient'}
        The allowed range ('any': anything but NaN, infinities included).

    Returns
    -------
    float or ndarray
        A float for a scalar, else a read-only float copy, in the unit of ``value``.
    """
    array = _as_float_array(name, value)
    bad = np.isnan(array) if check == "any" else ~np.isfinite(array)
    if check == "angle":
        bad |= np.abs(array) >= math.pi / 2
    elif check.startswith("positive"):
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
    """Raise ``error`` naming the first key of ``table`` that is not in ``allowed``.

    Parameters
    ----------
    table : dict
        The keys to check (e.g. a TOML table or keyword arguments).
    allowed : sequence of str
        The allowed keys, in the order the message lists them.
    source : str
        Where the table comes from (a file and table name), for the message.
    error : type, optional
        Exception class raised (default :class:`~castorlab.errors.ParameterError`).
    """
    unknown = [k for k in table if k not in allowed]
    if unknown:
        raise error(f"{source}: unknown key {unknown[0]!r}; allowed keys: {', '.join(allowed)}")
