"""The designer's answer in plain words: which way to tilt, and how far.

Every front end (``castorlab design``, the report's first row, the app) says the design through
these functions, so that a sign convention is put into words once. The conventions (spec,
section 2): a positive cant tilts the top of the swivel axis toward the right (-b2), a positive
rake tilts it forward (+b1); the vehicle frame has y to the left, so a caregiver at the right
pushes at negative y.
"""

from __future__ import annotations

import math

from ..errors import ParameterError, ParameterTypeError

__all__ = [
    "number_text",
    "angle_text",
    "side_of",
    "tilt_sentence",
    "ANGLE_NOISE",
    "castor_margin_sentence",
    "chair_margin_sentence",
    "shimmy_verdict",
    "mode_sentences",
    "shimmy_conditions",
]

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
    if "e" in text and 1.0 <= abs(value) < 1e6:  # rounded to the digits, written out: 2188.7 -> "2190"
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
    axis = (
        "the swivel axis"
        if castors == 1
        else "both castors' swivel axes"
        if castors == 2
        else f"all {castors} castors' swivel axes"
    )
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
            if side in words:  # a name that says the side ("rear-left") is not said twice ("the left rear left")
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


# ---------------------------------------------------------------------- the shimmy answer in words
def _lower_first(sentence: str) -> str:
    return sentence[:1].lower() + sentence[1:]


def _upper_first(sentence: str) -> str:
    return sentence[:1].upper() + sentence[1:]


def castor_margin_sentence(margin: str, loads) -> str:
    """The castors' towed margin, saying that it is each castor towed at its load.

    Parameters
    ----------
    margin : str
        :func:`castorlab.castor.shimmy_margin.margin_sentence` of the castors' worst margin.
    loads : sequence of float, N
        Each castor's normal force pushed straight.

    Returns
    -------
    str
        E.g. ``"The castor, towed at its load pushed straight (58.3 N): shimmy-free at every
        speed up to 3 m/s while the tire's relaxation length is under 49.4 mm; with 15 mm it
        needs no swivel damping."``
    """
    loads = [float(f) for f in loads]
    if len(loads) == 1:
        who = f"The castor, towed at its load pushed straight ({number_text(loads[0], 3)} N)"
    else:
        low, high = number_text(min(loads), 3), number_text(max(loads), 3)
        span = f"{low} N each" if low == high else f"{low} to {high} N"
        who = f"Each castor, towed at its load pushed straight ({span}; the worst of them)"
    return f"{who}: {_lower_first(margin)}"


def chair_margin_sentence(margin: str) -> str:
    """The whole chair's margin, saying that it was searched on the chair's linearization.

    Parameters
    ----------
    margin : str
        :meth:`castorlab.vehicle.shimmy_margin.ChairShimmyMargin.sentence`.

    Returns
    -------
    str
        E.g. ``"The whole chair (its linearization): shimmy-free at every speed up to 3 m/s
        while ..."``.
    """
    return f"The whole chair (its linearization): {_lower_first(margin)}"


def _range(speeds) -> str:
    low, high = (float(v) for v in speeds)
    return f"from {low:.3g} to {high:.3g} m/s"


def shimmy_verdict(modes, tire_name: str, relaxation_length, speeds) -> str:
    """Whether the whole chair shimmies on the tire, and where.

    Parameters
    ----------
    modes : sequence of castorlab.vehicle.modes.UnstableMode
        The whole chair's unstable modes on the tire.
    tire_name : str
        The tire's name (empty: a given tire).
    relaxation_length : float, m
        Its relaxation length.
    speeds : (float, float), m/s
        The lowest and highest speed examined.

    Returns
    -------
    str
        E.g. ``"On the solid-castor tire (relaxation length 15 mm) the whole chair does not
        shimmy from 0.05 to 3 m/s."``
    """
    from ..vehicle.modes import describe_mode

    tire = f"On the {tire_name} tire" if tire_name else "On the given tire"
    tire += f" (relaxation length {1000 * float(relaxation_length):.3g} mm)"
    shimmy = [m for m in modes if m.kind == "shimmy"]
    if not shimmy:
        return f"{tire} the whole chair does not shimmy {_range(speeds)}."
    where = "; ".join(describe_mode(m).removeprefix("the castors shimmy ") for m in shimmy)
    return f"{tire} the castors of the whole chair shimmy {where}."


def mode_sentences(modes, held, holding, speeds) -> tuple:
    """Every unstable mode in words, each with what a caregiver who holds the heading changes.

    Parameters
    ----------
    modes : sequence of castorlab.vehicle.modes.UnstableMode
        The whole chair's unstable modes.
    held : sequence of castorlab.vehicle.modes.UnstableMode
        The same with the caregiver holding the heading.
    holding : (float, float)
        That caregiver's heading gain (N m/rad) and heading-rate gain (N m s/rad).
    speeds : (float, float), m/s
        The lowest and highest speed examined.

    Returns
    -------
    tuple of str
        One sentence a mode, e.g. ``"The chair turns away from straight running below 0.5 m/s
        (a divergence, growing at up to 1.7 1/s), unless the caregiver holds the heading (5 N
        m/rad, 2 N m s/rad)."``; one sentence that none grows when there is none.
    """
    from ..vehicle.modes import describe_mode, describe_modes

    if not modes:
        return (f"No mode of the whole chair grows {_range(speeds)}: no shimmy, divergence or slow weave.",)
    gains = f"({holding[0]:g} N m/rad, {holding[1]:g} N m s/rad)"
    said = []
    for mode in modes:
        text = _upper_first(describe_mode(mode))
        if mode.kind != "shimmy":
            # shimmy is said on its own (holding the heading hardly touches the castors' swing)
            left = [m for m in held if m.kind != "shimmy" and m.low <= mode.high and m.high >= mode.low]
            text += (
                f", unless the caregiver holds the heading {gains}"
                if not left
                else f"; a caregiver who holds the heading {gains} leaves: {describe_modes(left)}"
            )
        said.append(text + ".")
    return tuple(said)


def shimmy_conditions(
    tire_name: str, relaxation_length, cornering_coefficient, swivel_inertia, inertia_basis: str, swivel_damping
) -> str:
    """The tire, swivel inertia and damping a shimmy answer is for, in words.

    Parameters
    ----------
    tire_name : str
        The tire's name (empty: a given tire).
    relaxation_length : float, m
    cornering_coefficient : float, 1/rad
        Cornering stiffness per newton of load.
    swivel_inertia : sequence of float, kg m^2
        Each castor's.
    inertia_basis : str
        Where the inertias come from.
    swivel_damping : float, N m s/rad

    Returns
    -------
    str
        E.g. ``"Tire solid-castor (relaxation length 15 mm, cornering stiffness 6 per rad per
        newton of load), swivel inertia 0.0025 kg m^2 (plausible for ...), no swivel damping."``
    """
    inertia = sorted({float(i) for i in swivel_inertia})
    shown = " to ".join(f"{number_text(i, 3)}" for i in (inertia if len(inertia) == 1 else (inertia[0], inertia[-1])))
    damping = (
        "no swivel damping"
        if float(swivel_damping) == 0
        else f"swivel damping {number_text(float(swivel_damping), 3)} N m s/rad"
    )
    return (
        f"Tire {tire_name or '(given)'} (relaxation length {1000 * float(relaxation_length):.3g} mm, cornering "
        f"stiffness {number_text(float(cornering_coefficient), 3)} per rad per newton of load), swivel inertia "
        f"{shown} kg m^2 ({inertia_basis}), {damping}."
    )
