"""Parsing of quantities with units, for the CLI and for TOML files.

The API is SI throughout (meters, newtons, radians). At the edges a user may
write ``5.7deg``, ``95mm``, ``1.2kN`` or ranges ``-180:180:45deg``; this module
turns such text into SI floats and rejects units of the wrong kind by name.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .errors import ParameterError

__all__ = ["KINDS", "parse_quantity", "parse_values", "split_unit", "format_quantity"]

#: unit symbol -> factor to SI, for each kind of quantity
KINDS: dict[str, dict[str, float]] = {
    "angle": {"rad": 1.0, "mrad": 1e-3, "deg": math.pi / 180.0, "°": math.pi / 180.0},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "km": 1e3, "in": 0.0254},
    "force": {"N": 1.0, "kN": 1e3, "mN": 1e-3},
    "mass": {"kg": 1.0, "g": 1e-3},
    "speed": {"m/s": 1.0, "km/h": 1 / 3.6},
    "time": {"s": 1.0, "ms": 1e-3, "min": 60.0},
    "frequency": {"Hz": 1.0, "kHz": 1e3},
    "moment": {"Nm": 1.0, "N*m": 1.0, "N.m": 1.0, "N m": 1.0},
    "inertia": {"kg*m^2": 1.0, "kgm2": 1.0},
    "damping": {"N*m*s/rad": 1.0, "Nms/rad": 1.0, "Nms": 1.0},
    "stiffness": {"N/m": 1.0, "kN/m": 1e3, "N/mm": 1e3},
    "dimensionless": {"": 1.0, "%": 1e-2},
}

_SI_SYMBOL = {"angle": "rad", "length": "m", "force": "N", "mass": "kg", "speed": "m/s",
              "time": "s", "frequency": "Hz", "moment": "N m", "inertia": "kg m^2",
              "damping": "N m s/rad", "stiffness": "N/m", "dimensionless": "1"}

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?inf"
#: a unit: starts with a non-digit, may hold single spaces ("N m", as in the CSV headers)
_UNIT = r"[^\d\s:,](?:[^\s:,]| (?=[^\s:,]))*"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*({_UNIT})?\s*$")


def _factor(unit: str, kind: str, name: str, text: str) -> float:
    units = KINDS[kind]
    if unit in units:
        return units[unit]
    if unit == "" and kind != "dimensionless":
        return 1.0  # bare numbers are SI
    allowed = ", ".join(repr(u) for u in units if u) or "no unit"
    raise ParameterError(
        f"{name}: unknown or wrong unit {unit!r} in {text!r}; {name} is {_article(kind)} {kind}, "
        f"allowed units: {allowed} (a bare number is SI, {_SI_SYMBOL[kind]})")


def parse_quantity(text: str | float, kind: str, name: str) -> float:
    """Parse one value such as ``'5.7deg'`` into SI.

    Parameters
    ----------
    text : str or float
        The value; a number is taken as SI already.
    kind : str
        One of :data:`KINDS` (``'angle'``, ``'length'``, ...).
    name : str
        Parameter name used in error messages.

    Returns
    -------
    float
        The value in SI units (radians for angles).
    """
    if isinstance(text, bool):
        raise ParameterError(f"{name}: expected a number, got {text!r}")
    if isinstance(text, (int, float)):
        return float(text)
    match = _QUANTITY.match(str(text))
    if not match:
        raise ParameterError(
            f"{name}: cannot read {text!r} as {_article(kind)} {kind}; write a number with an optional unit, "
            f"e.g. {_example(kind)}")
    value, unit = match.group(1), match.group(2) or ""
    return float(value) * _factor(unit, kind, name, str(text))


def _article(kind: str) -> str:
    return "an" if kind[0] in "aeiou" else "a"


def _example(kind: str) -> str:
    return {"angle": "'0.1', '5.7deg'", "length": "'0.095', '95mm'", "force": "'60', '60N'",
            "speed": "'0.83', '3km/h'"}.get(kind, "'1.0'")


def split_unit(text: str) -> tuple[str, str]:
    """Split a trailing unit off a value or range, e.g. ``'-20:20deg'`` -> ``('-20:20', 'deg')``.

    Parameters
    ----------
    text : str
        A number, a list ``a,b,c`` or a range ``a:b[:c]``, with an optional unit at the end.

    Returns
    -------
    (str, str)
        The numbers as written, and the unit (``''`` if there is none).
    """
    match = re.match(rf"^(.*?\d|.*?inf)\s*((?![.]){_UNIT})?$", text.strip())
    if not match:
        return text, ""
    return match.group(1), match.group(2) or ""


def parse_values(text: str | float, kind: str, name: str) -> np.ndarray | float:
    """Parse a value, a comma list or an inclusive range ``start:stop:step[unit]``.

    A unit written once at the end applies to every number without one, so
    ``-180:180:45deg`` and ``-180deg:180deg:45deg`` are the same nine angles.
    The stop value is included when it falls on the grid.

    Parameters
    ----------
    text : str or float
        A value (``'95mm'``), a comma list (``'0,50,95mm'``) or a range
        (``'-180:180:45deg'``); a number is taken as SI already.
    kind : str
        One of :data:`KINDS` (``'angle'``, ``'length'``, ...).
    name : str
        Parameter name used in error messages.

    Returns
    -------
    float or numpy.ndarray
        A float for a single value, else a 1-D array, in SI units.
    """
    if not isinstance(text, str):
        return parse_quantity(text, kind, name)
    body, unit = split_unit(text)
    if ":" in body:
        parts = body.split(":")
        if len(parts) != 3:
            raise ParameterError(f"{name}: a range is start:stop:step, got {text!r}")
        start, stop, step = (parse_quantity(_with_unit(p, unit), kind, name) for p in parts)
        if not (math.isfinite(start) and math.isfinite(stop) and math.isfinite(step)):
            raise ParameterError(f"{name}: range {text!r} must have finite start, stop and step")
        if step <= 0:
            raise ParameterError(f"{name}: range step must be > 0, got {text!r}")
        if stop < start:
            raise ParameterError(f"{name}: range stop must be >= start, got {text!r}")
        count = math.floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1
        return start + step * np.arange(count)
    if "," in body:
        return np.array([parse_quantity(_with_unit(p, unit), kind, name) for p in body.split(",")])
    return parse_quantity(text, kind, name)


def _with_unit(part: str, unit: str) -> str:
    part = part.strip()
    if not part:
        return part
    _, own = split_unit(part)
    return part if own else part + unit


def format_quantity(value, kind: str) -> str:
    """Format an SI value (scalar or array) for display with its SI unit.

    Parameters
    ----------
    value : float or array_like
        The value in SI units.
    kind : str
        One of :data:`KINDS`; angles are also shown in degrees.

    Returns
    -------
    str
        E.g. ``'0.1 rad (5.73 deg)'``, ``'0.095 m'``, or the range of an array.
    """
    symbol = _SI_SYMBOL[kind]
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        text = f"{float(array):.6g}"
        if kind == "angle" and float(array) != 0.0:
            text += f" rad ({math.degrees(float(array)):.4g} deg)"
            return text
        return text if symbol == "1" else f"{text} {symbol}"
    shown = f"array(shape={array.shape}, {np.nanmin(array):.4g}..{np.nanmax(array):.4g})"
    return shown if symbol == "1" else f"{shown} {symbol}"
