"""Bounds of the physical parameters: one table, one check.

Every mass, inertia and swivel loss castorlab integrates or solves an eigenproblem for has a lower
and an upper bound here (the values are constants of :mod:`castorlab.constants`, documented in
``docs/limits.md``). Below the lower bound a model's time constants fall far below rounding (a chair
of 5e-324 kg hangs the integration; a swivel inertia of 5e-324 kg m^2 makes the Jacobian infinite);
above the upper one its products overflow. Where 0 means "none" (a massless castor, no damping),
0 is allowed and the lower bound applies to the values above it.

>>> check_bounded("mass", 54.0, "vehicle_mass")
54.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .constants import (
    MAX_INERTIA,
    MAX_PROFILE_WEIGHT,
    MAX_SWIVEL_DAMPING,
    MAX_SWIVEL_FRICTION,
    MAX_VEHICLE_MASS,
    MIN_CASTOR_MASS,
    MIN_INERTIA,
    MIN_SWIVEL_LOSS,
    MIN_VEHICLE_MASS,
    MIN_YAW_INERTIA,
)
from .errors import ParameterError
from .validation import check_array

__all__ = ["Bound", "PARAMETER_BOUNDS", "check_bounded"]


@dataclass(frozen=True)
class Bound:
    """The allowed range of one physical parameter.

    Parameters
    ----------
    kind : str
        Unit kind (a key of :data:`castorlab.units.KINDS`).
    lower : float, SI unit of ``kind``
        Smallest allowed value (above 0 where ``zero`` holds).
    upper : float, SI unit of ``kind``
        Largest allowed value.
    zero : bool
        0 is allowed too (it means "none": massless, no damping).
    why : str
        What goes wrong below the lower bound, for the message.
    """

    kind: str
    lower: float
    upper: float
    zero: bool
    why: str


#: parameter -> its bound (the names :func:`check_bounded` takes as ``quantity``)
PARAMETER_BOUNDS = {
    "vehicle_mass": Bound(
        "mass", MIN_VEHICLE_MASS, MAX_VEHICLE_MASS, False, "lighter, the equations of motion lose their digits"
    ),
    "yaw_inertia": Bound(
        "inertia", MIN_YAW_INERTIA, MAX_INERTIA, False, "smaller, the yaw mode is too fast to integrate"
    ),
    "castor_mass": Bound("mass", MIN_CASTOR_MASS, MAX_VEHICLE_MASS, True, "0 is massless"),
    "castor_inertia": Bound("inertia", MIN_INERTIA, MAX_INERTIA, True, "0 is none"),
    "swivel_inertia": Bound(
        "inertia", MIN_INERTIA, MAX_INERTIA, False, "smaller, the swivel mode is too fast to resolve"
    ),
    "swivel_damping": Bound("damping", MIN_SWIVEL_LOSS, MAX_SWIVEL_DAMPING, True, "0 is none"),
    "swivel_friction": Bound("moment", MIN_SWIVEL_LOSS, MAX_SWIVEL_FRICTION, True, "0 is none"),
    "profile_weight": Bound("dimensionless", 0.0, MAX_PROFILE_WEIGHT, True, "0 leaves it out"),
}


def check_bounded(name: str, value, quantity: str, *, zero: bool | None = None):
    """``value`` checked against the bound of ``quantity`` in :data:`PARAMETER_BOUNDS`, or a ParameterError.

    Parameters
    ----------
    name : str
        Parameter name for the message.
    value : array_like, SI units
        The value(s), in the SI unit of the bound's kind.
    quantity : str
        A key of :data:`PARAMETER_BOUNDS`.
    zero : bool, optional
        Allow 0 (default: the bound's own ``zero``); e.g. a swivel inertia of 0 means "the mass
        properties' alone" in a simulation but is refused by an eigenproblem.

    Returns
    -------
    float or numpy.ndarray, SI units
        ``value`` as :func:`castorlab.validation.check_array` returns it.
    """
    from .units import _SI_SYMBOL

    bound = PARAMETER_BOUNDS[quantity]
    zero = bound.zero if zero is None else zero
    checked = check_array(name, value, "nonnegative" if zero else "positive", bound.kind)
    array = np.asarray(checked)
    symbol = _SI_SYMBOL.get(bound.kind, "")
    unit = "" if symbol in ("", "1") else f" {symbol}"
    allowed = f"{'0 or ' if zero and bound.lower > 0 else ''}from {bound.lower:g} to {bound.upper:g}{unit}"
    high = array > bound.upper
    low = (array < bound.lower) & ((array != 0) | (not zero))
    for bad, text in (
        (high, f"beyond the limit of {bound.upper:g}{unit}"),
        (low, f"below the lower bound of {bound.lower:g}{unit}"),
    ):
        if np.any(bad):
            offending = float(array[bad].ravel()[0]) if array.ndim else float(array)
            count = "" if array.ndim == 0 else f" (at {int(bad.sum())} of {array.size} entries)"
            why = "" if bad is high else f"; {bound.why}"
            raise ParameterError(
                f"{name} = {offending:g}{unit}{count} is {text}; {name} must be {allowed} "
                f"(castorlab.constants, docs/limits.md){why}"
            )
    return checked
