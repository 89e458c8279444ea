"""The designer's answer in plain words: one place that says which way to tilt, and how far.

The report's first row, ``castorlab design`` and the app all speak through these functions, so
that a sign convention is put into words once. The conventions (spec, section 2): a positive
cant tilts the top of the swivel axis toward the right (-b2), a positive rake tilts it forward
(+b1); the vehicle frame has y to the left, so a caregiver at the right pushes at negative y.
"""

from __future__ import annotations

import math

from ..errors import ParameterError, ParameterTypeError

__all__ = ["number_text", "angle_text", "side_of", "tilt_sentence", "ANGLE_NOISE", "GLOSSARY", "PER_LOAD", "NO_UNIT"]

#: the unit of a force (or moment) per newton of the castor's load, e.g. F_t/F_n (not "1")
PER_LOAD = "N per newton of load"
#: the unit of a pure number (a p-value, a t statistic)
NO_UNIT = "no unit"

#: rad: an angle below this is printed as zero (far below any manufacturing tolerance)
ANGLE_NOISE = 1e-9


def _finite(name: str, value) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ParameterTypeError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ParameterError(f"{name}: expected a finite number, got {value!r}")
    return value


def number_text(value, digits: int = 3) -> str:
    """A number to ``digits`` significant digits, written out in full up to a million.

    ``format(2190.0, ".3g")`` is ``"2.19e+03"``, which a designer reads poorly next to a unit; this
    gives ``"2190"`` (the same digits, written out), and keeps the exponent only from a million
    on or below 1e-4.

    Parameters
    ----------
    value : float, any unit
        The number (finite), in the unit the text goes with.
    digits : int, optional
        Significant digits (default 3).

    Returns
    -------
    str
        E.g. ``"5.14"``, ``"2190"``, ``"-38.2"``, ``"1.5e+07"``.
    """
    value = float(value)
    if value == 0.0:
        return "0"
    text = f"{value:.{digits}g}"
    if "e" in text and 1.0 <= abs(value) < 1e6:   # rounded to the digits, written out: 2188.7 -> "2190"
        return f"{round(value, digits - 1 - math.floor(math.log10(abs(value)))):.0f}"
    return text


def angle_text(angle, *, digits: int = 3) -> str:
    """An angle in degrees first, then radians, e.g. ``"6.1 deg (0.107 rad)"``.

    Parameters
    ----------
    angle : float, rad
        The angle; its magnitude below :data:`ANGLE_NOISE` prints as 0.
    digits : int, optional
        Significant digits of the degrees (the radians get the same count).

    Returns
    -------
    str
        The angle in both units.
    """
    angle = _finite("angle", angle)
    if not isinstance(digits, int) or isinstance(digits, bool) or not 1 <= digits <= 15:
        raise ParameterError(f"digits: expected an integer from 1 to 15, got {digits!r}")
    if abs(angle) < ANGLE_NOISE:
        return "0 deg (0 rad)"
    return f"{number_text(math.degrees(angle), digits)} deg ({number_text(angle, digits)} rad)"


def side_of(y) -> str:
    """Which side of the vehicle a lateral coordinate is on.

    Parameters
    ----------
    y : float, m
        Lateral coordinate in the vehicle frame (positive to the left).

    Returns
    -------
    str
        ``"left"``, ``"right"`` or ``"middle"`` (within 1 mm of the centre line).
    """
    y = _finite("y", y)
    if abs(y) < 1e-3:
        return "middle"
    return "left" if y > 0 else "right"


def tilt_sentence(cant, rake=0.0, *, handle_y=None, handle_name=None, castors: int = 1) -> str:
    """The design in one sentence: which way and how far to tilt the top of the swivel axis.

    Parameters
    ----------
    cant : float, rad
        Designed cant (positive tilts the top of the swivel axis to the right).
    rake : float, rad, optional
        Designed rake (positive tilts it forward); mentioned only when nonzero.
    handle_y : float, m, optional
        Lateral position of the push handle, to say whether the tilt is toward the caregiver.
    handle_name : str, optional
        Name of the handle (e.g. ``"side-bar"``), used in the sentence as "side bar".
    castors : int, optional
        How many castors get the tilt (default 1: "the swivel axis"; 2: "both castors' swivel
        axes").

    Returns
    -------
    str
        E.g. ``"Tilt the top of the swivel axis 5.14 deg (0.0898 rad) to the right, toward the
        caregiver at the right side bar, to cancel the twist of the push."``
    """
    cant = _finite("cant", cant)
    rake = _finite("rake", rake)
    if handle_name is not None and not isinstance(handle_name, str):
        raise ParameterTypeError(f"handle_name: expected a string, got {handle_name!r}")
    if isinstance(castors, bool) or not isinstance(castors, int) or castors < 1:
        raise ParameterError(f"castors: expected a count of 1 or more, got {castors!r}")
    axis = ("the swivel axis" if castors == 1 else "both castors' swivel axes" if castors == 2
            else f"all {castors} castors' swivel axes")
    tilted = abs(cant) >= ANGLE_NOISE
    raked = abs(rake) >= ANGLE_NOISE
    if not tilted and not raked:
        return f"Keep {axis} vertical: the push does not twist the vehicle."
    parts = []
    if tilted:
        direction = "right" if cant > 0 else "left"
        where = f"{angle_text(abs(cant))} to the {direction}"
        if handle_y is not None:
            side = side_of(handle_y)
            label = f" {handle_name.replace('-', ' ')}" if handle_name else " handle"
            words = handle_name.replace("-", " ").split() if handle_name else []
            if side in words:   # a name that says the side ("rear-left") is not said twice ("the left rear left")
                label = " " + " ".join([w for w in words if w != side] + ["handle"])
            if side == "middle":
                where += f" (the caregiver pushes at the middle{label})"
            else:
                relation = "toward" if side == direction else "away from"
                where += f", {relation} the caregiver at the {side}{label}"
        parts.append(where)
    if raked:
        parts.append(f"{angle_text(abs(rake))} {'forward' if rake > 0 else 'backward'}")
    top = "the top of the swivel axis" if castors == 1 else f"the tops of {axis}"
    return f"Tilt {top} {' and '.join(parts)}, to cancel the twist of the push."


#: every symbol and word of the report that a designer may not know: symbol -> meaning (spec sections 2-3)
GLOSSARY = {
    "cant": "tilt of the swivel axis in the frontal plane; positive tilts its top to the right (seen from behind), "
            "negative to the left",
    "rake": "tilt of the swivel axis in the side view; positive tilts its top forward",
    "swivel": "the angle the fork has turned about the swivel axis; 0 when the wheel trails straight behind the "
              "axis while the chair rolls forward, positive counter-clockwise seen from above",
    "trail": "distance between the swivel axis and the wheel's axle (how far the wheel trails behind the axis)",
    "stem length": "distance along the swivel axis from the mount point D down to the fork arm",
    "D": "the mount point: where the swivel axis meets the chair's frame (top of the castor stem); with a tilted "
         "axis it rises and falls as the fork turns",
    "A": "the center of the castor wheel (its axle)",
    "C": "the contact point of the castor wheel on the ground",
    "w": "unit vector along the swivel axis, pointing up",
    "s": "unit vector along the wheel's axle (spin axis)",
    "l": "unit vector in the wheel's rolling direction, along the ground",
    "t": "unit vector across the rolling direction, along the ground, to the right of l",
    "n": "unit vector normal to the ground, pointing up",
    "b1, b2, b3": "the chair's axes: forward, left, up",
    "F_C": "the force of the ground on the castor wheel at C (F_t t + F_n n + F_l l)",
    "F_n": "normal force: the castor's load on the ground, N",
    "F_t": "lateral force: the sideways force of the ground on the castor wheel, along t, N",
    "F_l": "longitudinal force of the ground on the castor wheel, along l: the rolling resistance, N",
    "F_t/F_n": "lateral force per newton of load on the castor (N per N)",
    "f_r": "rolling-resistance coefficient: rolling-resistance force per newton of load (N per N)",
    "free moment": "the twist the caregiver's hands add about the vertical to keep the chair going straight, N m "
                   "(positive counter-clockwise seen from above); zero is the design goal",
    "push force": "the forward force the caregiver pushes with, N",
    "neutral orientation": "the swivel angle at which D is lowest: the orientation a tilted castor turns to at "
                           "rest, since turning it away lifts the chair",
    "swivel bending moment": "the moment that bends the castor stem in the swivel bearing (the part of the "
                             "bearing's moment across the swivel axis), N m",
    "wheel-bearing axial load": "the force along the wheel's axle on the wheel bearing, N",
    "cosine approximation": "F_t = cant F_n cos(swivel), the simple formula the full model is compared with",
    "grade": "slope along the direction of travel; positive uphill",
    "eigenvalue": "a rate of the motion linearized about straight running; a negative real part means "
                  "disturbances die out (stable), in 1/s",
    "shimmy": "the castor oscillating about its swivel axis while rolling",
}
