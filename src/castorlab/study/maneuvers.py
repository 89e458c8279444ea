"""The maneuvers every front end names the same way, in the same units.

:data:`TABLE` is the table of free moments the report's summary, the app's chair view and the
documentation show: straight, tight turns and 2 % slopes (a slope in percent is its rise per run,
``2 %`` = ``atan(0.02)`` rad, as ``castorlab simulate --grade 2%`` and a profile file's ``"2%"``
read it). :func:`read_slope` reads a slope as typed, :func:`read_profile_source` a use profile
named on the command line or in a request.
"""

from __future__ import annotations

import math

from ..vehicle.maneuver import Maneuver

__all__ = ["SLOPE_PERCENT", "SLOPE", "TURN_RADIUS", "TABLE", "read_slope", "read_profile_source"]

#: percent: the grade and cross slope of the table (2 %, the steepest cross slope of an accessible path)
SLOPE_PERCENT = 2.0
#: rad: that slope as an angle, atan(2/100)
SLOPE = math.atan(SLOPE_PERCENT / 100.0)
#: m: the turn radius of the table's turns (a tight turn in a corridor)
TURN_RADIUS = 2.0

_SLOPE_TEXT = f"{SLOPE_PERCENT:g} %"

#: the table of maneuvers (straight at 0.83 m/s, then turns and slopes), each with its label
TABLE = (
    Maneuver(name="straight"),
    Maneuver(turn_radius=TURN_RADIUS, name=f"turn left, R = {TURN_RADIUS:g} m"),
    Maneuver(turn_radius=-TURN_RADIUS, name=f"turn right, R = {TURN_RADIUS:g} m"),
    Maneuver(grade=SLOPE, name=f"uphill, {_SLOPE_TEXT} grade"),
    Maneuver(grade=-SLOPE, name=f"downhill, {_SLOPE_TEXT} grade"),
    Maneuver(cross_slope=SLOPE, name=f"cross slope {_SLOPE_TEXT}, left side higher"),
    Maneuver(cross_slope=-SLOPE, name=f"cross slope {_SLOPE_TEXT}, right side higher"),
)


def read_slope(value, name: str) -> float:
    """A slope as an angle: ``"2deg"`` as typed, ``"2%"`` (rise per run) as ``atan(0.02)``.

    Parameters
    ----------
    value : str or float
        An angle (rad, or a string with a unit) or a slope in percent (a string ending in ``%``).
    name : str
        What the user calls it (``'--grade'``), for messages.

    Returns
    -------
    float, rad
        The slope's angle.
    """
    from ..units import parse_quantity

    if isinstance(value, str) and value.strip().endswith("%"):
        return math.atan(parse_quantity(value, "dimensionless", name))
    return parse_quantity(value, "angle", name)


def read_profile_source(source) -> tuple:
    """A use profile: ``'default'`` (or None) for the built-in everyday profile, else a profile file.

    Parameters
    ----------
    source : str, path-like or None
        ``'default'``, None or the path of a TOML file with ``[[maneuver]]`` tables.

    Returns
    -------
    tuple of castorlab.vehicle.maneuver.Maneuver
        The profile's maneuvers.
    """
    from ..vehicle.maneuver import DEFAULT_PROFILE, read_profile

    return DEFAULT_PROFILE if source in (None, "default") else read_profile(source)
